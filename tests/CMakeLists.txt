# vigil's tests: Catch2 v2 (Debian's catch2), one executable per layer, registered with CTest.
find_package(Catch2 2 REQUIRED)

add_library(vigil_catch_main OBJECT support/catch_main.cpp)
target_link_libraries(vigil_catch_main PUBLIC Catch2::Catch2 vigil_program)

# Every folder tests/<layer>/ mirrors include/vigil/<layer>/ (tests/interop: vigil/interop/, whose
# OpenCV bridge is tested where OpenCV is found): its *.cpp files form one test
# program vigil_test_<layer>. New test files are picked up without editing this file.
# tests/allocation is not a layer but a program of its own in the same way: its global operator
# new counts allocations (counting_new.hpp), for the "no allocation per frame" tests.
file(GLOB VIGIL_TEST_LAYERS LIST_DIRECTORIES true RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/*")
set(VIGIL_NOT_LAYERS static header consumer support compile_fail fuzz noexcept)
foreach(layer IN LISTS VIGIL_TEST_LAYERS)
  if(NOT IS_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/${layer}" OR layer IN_LIST VIGIL_NOT_LAYERS)
    continue()
  endif()
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp")
  if(NOT sources)
    continue()
  endif()
  add_executable(vigil_test_${layer} ${sources})
  target_link_libraries(vigil_test_${layer} PRIVATE vigil_catch_main vigil_program vigil_peers)
  target_include_directories(vigil_test_${layer} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/support")
  add_test(NAME ${layer} COMMAND vigil_test_${layer})
  set_tests_properties(${layer} PROPERTIES TIMEOUT 1800)
endforeach()

# tests/static: files of static_assert only. Building them is the test.
file(GLOB VIGIL_STATIC_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/static/*.cpp")
if(VIGIL_STATIC_TESTS)
  add_library(vigil_static_tests OBJECT ${VIGIL_STATIC_TESTS})
  target_link_libraries(vigil_static_tests PRIVATE vigil_program)
endif()

# tests/header: one translation unit per public header, generated, so each header is proven
# to compile on its own. Headers that need Eigen or stb are built when those are found.
set(VIGIL_HEADER_TUS "")
foreach(header IN LISTS VIGIL_HEADERS)
  file(RELATIVE_PATH rel "${PROJECT_SOURCE_DIR}/include" "${header}")
  if(rel MATCHES "/detail/")
    continue()
  endif()
  file(READ "${header}" text)
  if((text MATCHES "#include <Eigen/" AND NOT TARGET vigil::eigen) OR
     (text MATCHES "#include <stb_image" AND NOT TARGET vigil::io) OR
     (text MATCHES "#include <opencv2/" AND NOT OpenCV_FOUND))
    continue()
  endif()
  string(MAKE_C_IDENTIFIER "${rel}" id)
  set(tu "${CMAKE_CURRENT_BINARY_DIR}/header/${id}.cpp")
  set(content "// generated: ${rel} compiles on its own\n#include <${rel}>\n#include <${rel}>\n")
  if(EXISTS "${tu}")
    file(READ "${tu}" old)
  else()
    set(old "")
  endif()
  if(NOT old STREQUAL content)
    file(WRITE "${tu}" "${content}")
  endif()
  list(APPEND VIGIL_HEADER_TUS "${tu}")
endforeach()
# VIGIL_HEADER_TESTS_WITH_EXCEPTIONS=OFF builds only the no-exceptions set below: scripts/test's
# clang stage does (the g++ stage builds both), to keep CI within its budget.
option(VIGIL_HEADER_TESTS_WITH_EXCEPTIONS "Also compile every public header alone with exceptions on" ON)
if(VIGIL_HEADER_TESTS_WITH_EXCEPTIONS)
  add_library(vigil_header_tests OBJECT ${VIGIL_HEADER_TUS})
  target_link_libraries(vigil_header_tests PRIVATE vigil_program vigil_peers)  # peers: interop/opencv.hpp
endif()
# The same translation units for an embedded code base: every public header compiles on its own
# with exceptions and RTTI off (vigil/core/error.hpp's no-exceptions mode).
add_library(vigil_header_tests_noexcept OBJECT ${VIGIL_HEADER_TUS})
target_link_libraries(vigil_header_tests_noexcept PRIVATE vigil_program vigil_peers)
target_compile_options(vigil_header_tests_noexcept PRIVATE -fno-exceptions -fno-rtti)

# tests/noexcept: programs built with -fno-exceptions -fno-rtti, as embedded code bases build, one
# per file: tests/noexcept/<name>.cpp is vigil_test_noexcept_<name>, CTest noexcept_<name>. They
# exercise the try_ forms of a layer (and the failure handler) in that mode. Catch2 v2 needs
# exceptions, so they check with tests/noexcept/check.hpp and return non-zero when a check fails.
# A new file is picked up without editing this one.
file(GLOB VIGIL_NOEXCEPT_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/noexcept/*.cpp")
foreach(source IN LISTS VIGIL_NOEXCEPT_TESTS)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(vigil_test_noexcept_${name} "${source}")
  target_link_libraries(vigil_test_noexcept_${name} PRIVATE vigil_program)
  target_compile_options(vigil_test_noexcept_${name} PRIVATE -fno-exceptions -fno-rtti)
  add_test(NAME noexcept_${name} COMMAND vigil_test_noexcept_${name})
endforeach()

# Compile-fail tests: each file in tests/compile_fail/ must NOT compile (a misuse the type system
# rejects). CTest builds it and expects the build to fail.
file(GLOB VIGIL_COMPILE_FAIL CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/*.cpp")
foreach(source IN LISTS VIGIL_COMPILE_FAIL)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(vigil_compile_fail_${name} EXCLUDE_FROM_ALL "${source}")
  target_link_libraries(vigil_compile_fail_${name} PRIVATE vigil_program)
  add_test(NAME compile_fail_${name}
           COMMAND ${CMAKE_COMMAND} --build "${CMAKE_BINARY_DIR}" --target vigil_compile_fail_${name})
  # A line "// expect-error: REGEX" in the file pins the reason: the compiler's output must match
  # it, so a test cannot pass by failing for another reason (a typo, a missing include).
  file(STRINGS "${source}" expected REGEX "^// expect-error: ")
  if(expected)
    string(REGEX REPLACE "^// expect-error: " "" expected "${expected}")
    set_tests_properties(compile_fail_${name} PROPERTIES PASS_REGULAR_EXPRESSION "${expected}")
  else()
    set_tests_properties(compile_fail_${name} PROPERTIES WILL_FAIL TRUE)
  endif()
endforeach()

# tests/consumer: a tiny project that uses vigil by find_package (after a real install) and by
# add_subdirectory.
add_test(NAME consumer_find_package
         COMMAND ${CMAKE_COMMAND} -DVIGIL_SOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_fp
                 -DMODE=find_package -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
# find_package(vigil COMPONENTS ...): present components configure, a missing one fails at once
# naming its Debian package (Eigen hidden from the consumer), an unknown one fails naming the valid.
if(TARGET vigil::eigen AND TARGET vigil::io)
  add_test(NAME consumer_components
           COMMAND ${CMAKE_COMMAND} -DVIGIL_SOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_co
                   -DMODE=find_package -DCXX=${CMAKE_CXX_COMPILER} "-DCOMPONENTS=io;eigen"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
endif()
add_test(NAME consumer_component_missing
         COMMAND ${CMAKE_COMMAND} -DVIGIL_SOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_cm
                 -DMODE=find_package -DCXX=${CMAKE_CXX_COMPILER} -DCOMPONENTS=eigen
                 -DCONSUMER_ARGS=-DCMAKE_DISABLE_FIND_PACKAGE_Eigen3=ON "-DEXPECT_FAILURE=libeigen3-dev"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
add_test(NAME consumer_component_unknown
         COMMAND ${CMAKE_COMMAND} -DVIGIL_SOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_cu
                 -DMODE=find_package -DCXX=${CMAKE_CXX_COMPILER} -DCOMPONENTS=opencv
                 "-DEXPECT_FAILURE=no component 'opencv'"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
add_test(NAME consumer_add_subdirectory
         COMMAND ${CMAKE_COMMAND} -DVIGIL_SOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_as
                 -DMODE=add_subdirectory -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)

# tests/fuzz: libFuzzer targets, one per parser. Every build replays each target over its corpus
# (tests/fuzz/corpus/<target>/, small seeds and every crash input ever found) and over the real
# files named in tests/fuzz/<target>.data (folders under VIGIL_DATA): CTest test fuzz_<target>.
# With -DVIGIL_FUZZ=ON (clang) each is also built as a real fuzzer fuzz_<target>; scripts/fuzz runs them.
file(GLOB VIGIL_FUZZ_TARGETS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/*.cpp")
list(FILTER VIGIL_FUZZ_TARGETS EXCLUDE REGEX "replay_main[.]cpp$")
foreach(source IN LISTS VIGIL_FUZZ_TARGETS)
  get_filename_component(name "${source}" NAME_WE)
  set(inputs "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${name}")
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/${name}.data")
    file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/${name}.data" folders)
    foreach(folder IN LISTS folders)
      list(APPEND inputs "${VIGIL_DATA_DEFAULT}/${folder}")
    endforeach()
  endif()
  add_executable(vigil_fuzz_replay_${name} "${source}" fuzz/replay_main.cpp)
  target_link_libraries(vigil_fuzz_replay_${name} PRIVATE vigil_program)
  add_test(NAME fuzz_${name} COMMAND vigil_fuzz_replay_${name} ${inputs})
  if(VIGIL_FUZZ)
    add_executable(fuzz_${name} "${source}")
    target_link_libraries(fuzz_${name} PRIVATE vigil_program)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
                           "-fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/cmake/sanitizer_ignorelist.txt")
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  endif()
endforeach()

# --- haar (issue 3): a cascade compiled into vigil_test_haar by tools/cascade_to_header (and vigil_test_allocation) ----------
# At build time the tool turns OpenCV's frontal face cascade into generated/vigil_test_cascade.hpp;
# tests/haar/compiled_in.cpp includes it (VIGIL_HAVE_COMPILED_CASCADE) and checks that it equals
# the loaded XML and detects the same. Skipped (the test prints SKIPPED) without tools or the XML.
if(TARGET vigil_test_haar AND VIGIL_TOOLS)
  find_file(VIGIL_FRONTALFACE_XML haarcascade_frontalface_default.xml
            PATHS "${VIGIL_DATA_DEFAULT}/opencv_cascades/haarcascades" /usr/share/opencv4/haarcascades NO_DEFAULT_PATH)
  if(VIGIL_FRONTALFACE_XML)
    set(vigil_cascade_header "${CMAKE_CURRENT_BINARY_DIR}/generated/vigil_test_cascade.hpp")
    add_custom_command(OUTPUT "${vigil_cascade_header}"
                       COMMAND cascade_to_header "${VIGIL_FRONTALFACE_XML}" "${vigil_cascade_header}" frontalface_default
                       DEPENDS cascade_to_header "${VIGIL_FRONTALFACE_XML}" VERBATIM)
    add_custom_target(vigil_test_cascade_header DEPENDS "${vigil_cascade_header}")
    # tests/allocation/haar.cpp: the same view, built without a heap
    foreach(program vigil_test_haar vigil_test_allocation)
      add_dependencies(${program} vigil_test_cascade_header)
      target_include_directories(${program} PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
      target_compile_definitions(${program} PRIVATE VIGIL_HAVE_COMPILED_CASCADE=1
                                                    VIGIL_COMPILED_CASCADE_XML="${VIGIL_FRONTALFACE_XML}")
    endforeach()
  endif()
endif()
