cmake_minimum_required(VERSION 3.23)  # FILE_SET HEADERS
project(vigil VERSION 0.1.0 DESCRIPTION "Vision-based driver assistance, header-only C++20"
        HOMEPAGE_URL "https://example.invalid/vigil" LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(VIGIL_TESTS "Build vigil's tests" ${PROJECT_IS_TOP_LEVEL})
option(VIGIL_EXAMPLES "Build vigil's examples" ${PROJECT_IS_TOP_LEVEL})
option(VIGIL_TOOLS "Build vigil's command-line tools" ${PROJECT_IS_TOP_LEVEL})
option(VIGIL_BENCH "Build the benchmarks against OpenCV / fuzzylite" OFF)
option(VIGIL_WARNINGS_AS_ERRORS "-Wall -Wextra -Wpedantic -Werror for tests, examples, tools" ${PROJECT_IS_TOP_LEVEL})
option(VIGIL_CHECKED "Build vigil's own programs with VIGIL_CHECKED=1 (bounds-checked views)" OFF)
option(VIGIL_FUZZ "Also build the libFuzzer targets of tests/fuzz (clang)" OFF)
set(VIGIL_SANITIZE "" CACHE STRING "Sanitizers for tests/examples, e.g. address,undefined")

# The library: every header under include/vigil, one INTERFACE target that needs nothing.
file(GLOB_RECURSE VIGIL_HEADERS CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/include/vigil/*.hpp")
add_library(vigil INTERFACE)
add_library(vigil::vigil ALIAS vigil)
target_compile_features(vigil INTERFACE cxx_std_20)
target_sources(vigil INTERFACE FILE_SET HEADERS BASE_DIRS "${PROJECT_SOURCE_DIR}/include" FILES ${VIGIL_HEADERS})

# Optional back ends, as separate targets so that nobody gets a dependency they did not ask for:
#   vigil::eigen  the headers that use Eigen (learn/gmm.hpp)
#   vigil::io     vigil/io/image_file.hpp, which compiles stb_image into the including program
# find_package(vigil COMPONENTS eigen io) requires them (cmake/vigilConfig.cmake.in).
include(cmake/vigil_backends.cmake)
#   vigil::compiled  the heavy engines compiled once (docs/building.md), built only when linked
set(VIGIL_COMPILED_SOURCE "${PROJECT_SOURCE_DIR}/src/vigil_compiled.cpp")
include(cmake/vigil_compiled.cmake)

install(TARGETS vigil EXPORT vigilTargets FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(VIGIL_CMAKE_DIR "${CMAKE_INSTALL_DATADIR}/cmake/vigil")  # arch-independent: header-only
install(EXPORT vigilTargets NAMESPACE vigil:: DESTINATION ${VIGIL_CMAKE_DIR})
export(EXPORT vigilTargets NAMESPACE vigil:: FILE "${PROJECT_BINARY_DIR}/vigilTargets.cmake")
configure_package_config_file(cmake/vigilConfig.cmake.in "${PROJECT_BINARY_DIR}/vigilConfig.cmake"
                              INSTALL_DESTINATION ${VIGIL_CMAKE_DIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/vigilConfigVersion.cmake"
                                 COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES "${PROJECT_BINARY_DIR}/vigilConfig.cmake" "${PROJECT_BINARY_DIR}/vigilConfigVersion.cmake"
              cmake/vigil_backends.cmake cmake/vigil_compiled.cmake src/vigil_compiled.cpp
        DESTINATION ${VIGIL_CMAKE_DIR})
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/vigil)

if(VIGIL_TESTS OR VIGIL_EXAMPLES OR VIGIL_BENCH OR VIGIL_TOOLS)
  include(cmake/vigil_strict.cmake)
endif()
if(VIGIL_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VIGIL_EXAMPLES)
  add_subdirectory(examples)
endif()
if(VIGIL_TOOLS)
  add_subdirectory(tools)
endif()
if(VIGIL_BENCH)
  add_subdirectory(bench)
endif()
