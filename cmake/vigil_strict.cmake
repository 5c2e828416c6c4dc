# Flags for vigil's own programs (tests, examples, tools, benchmarks), never for users.
add_library(vigil_strict INTERFACE)
if(VIGIL_WARNINGS_AS_ERRORS)
  target_compile_options(vigil_strict INTERFACE -Wall -Wextra -Wpedantic -Werror)
endif()
if(VIGIL_CHECKED)  # the bounds-checked mode of vigil/core/config.hpp, for vigil's own programs
  target_compile_definitions(vigil_strict INTERFACE VIGIL_CHECKED=1)
endif()
if(VIGIL_SANITIZE)
  target_compile_options(vigil_strict INTERFACE -fsanitize=${VIGIL_SANITIZE} -fno-omit-frame-pointer
                                                -fno-sanitize-recover=all)
  target_link_options(vigil_strict INTERFACE -fsanitize=${VIGIL_SANITIZE})
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")  # two known stb 2.27 bugs: see the file
    target_compile_options(vigil_strict INTERFACE "-fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/cmake/sanitizer_ignorelist.txt")
  endif()
endif()

# Where tests and benchmarks find ../shared/data; VIGIL_DATA in the environment overrides it.
# (VIGIL_DATA set at configure time becomes the default too.)
if(DEFINED ENV{VIGIL_DATA} AND NOT "$ENV{VIGIL_DATA}" STREQUAL "")
  get_filename_component(VIGIL_DATA_DEFAULT "$ENV{VIGIL_DATA}" ABSOLUTE)
else()
  get_filename_component(VIGIL_DATA_DEFAULT "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
endif()
target_compile_definitions(vigil_strict INTERFACE VIGIL_DATA_DEFAULT="${VIGIL_DATA_DEFAULT}")

# Peers the tests and benchmarks compare against, when installed.
find_package(OpenCV 4 QUIET COMPONENTS core imgproc imgcodecs objdetect calib3d video ml)
add_library(vigil_peers INTERFACE)
if(OpenCV_FOUND)
  target_link_libraries(vigil_peers INTERFACE ${OpenCV_LIBS})
  target_include_directories(vigil_peers SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(vigil_peers INTERFACE VIGIL_HAVE_OPENCV=1 VIGIL_HAVE_OPENCV_ML=1)
endif()
find_library(VIGIL_FUZZYLITE_LIBRARY NAMES fuzzylite)
find_path(VIGIL_FUZZYLITE_INCLUDE_DIR fl/Headers.h)
if(VIGIL_FUZZYLITE_LIBRARY AND VIGIL_FUZZYLITE_INCLUDE_DIR)
  target_link_libraries(vigil_peers INTERFACE ${VIGIL_FUZZYLITE_LIBRARY})
  target_include_directories(vigil_peers SYSTEM INTERFACE ${VIGIL_FUZZYLITE_INCLUDE_DIR})
  target_compile_definitions(vigil_peers INTERFACE VIGIL_HAVE_FUZZYLITE=1)
endif()
find_package(Threads REQUIRED)

# Everything a vigil program may use: the library, its back ends where found, strict flags.
add_library(vigil_program INTERFACE)
target_link_libraries(vigil_program INTERFACE vigil::vigil vigil_strict Threads::Threads)
if(TARGET vigil::eigen)
  target_link_libraries(vigil_program INTERFACE vigil::eigen)
  target_compile_definitions(vigil_program INTERFACE VIGIL_HAVE_EIGEN=1)
endif()
if(TARGET vigil::io)
  target_link_libraries(vigil_program INTERFACE vigil::io)
  target_compile_definitions(vigil_program INTERFACE VIGIL_HAVE_STB=1)
endif()
