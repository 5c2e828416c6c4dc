# A user's project: vigil found as an installed package or added as a subdirectory.
# VIGIL_CONSUMER_COMPONENTS (find_package only): the components to require, e.g. "io;eigen".
cmake_minimum_required(VERSION 3.23)
project(vigil_consumer LANGUAGES CXX)
if(VIGIL_CONSUMER_MODE STREQUAL "find_package")
  if(VIGIL_CONSUMER_COMPONENTS)
    find_package(vigil 0.1 REQUIRED CONFIG COMPONENTS ${VIGIL_CONSUMER_COMPONENTS})
  else()
    find_package(vigil 0.1 REQUIRED CONFIG)
  endif()
else()
  add_subdirectory("${VIGIL_SOURCE}" vigil)
endif()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE vigil::vigil)
# The same two translation units that call the heavy engines, header-only and with the engines
# compiled once (vigil::compiled, docs/building.md): both must build, link and print the same.
add_executable(engines_header_only engines_a.cpp engines_b.cpp)
target_link_libraries(engines_header_only PRIVATE vigil::vigil)
add_executable(engines_compiled engines_a.cpp engines_b.cpp)
target_link_libraries(engines_compiled PRIVATE vigil::compiled)
