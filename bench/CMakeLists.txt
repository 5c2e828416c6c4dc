# Every bench/*.cpp is one program, built with vigil's strict flags.
file(GLOB programs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(source IN LISTS programs)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(${name} "${source}")
  target_link_libraries(${name} PRIVATE vigil_program vigil_peers)
  # tests/support: synthetic inputs shared with the tests (e.g. pnp_scene.hpp)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../tests/support")
endforeach()
