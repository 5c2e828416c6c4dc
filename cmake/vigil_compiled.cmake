# vigil::compiled (docs/building.md): the optional compiled-once build of vigil's heavy engines
# (EPnP, cascade detection), a static library made from one source file in the user's own build.
# Whoever links it gets VIGIL_SEPARATE_COMPILATION=1: their translation units see declarations
# only and skip compiling the engines. Built only when something links it. VIGIL_COMPILED_SOURCE
# names the source (the checkout's src/ or the installed copy).
if(NOT TARGET vigil::compiled)
  find_package(Threads REQUIRED)  # detect() may use std::thread
  add_library(vigil_compiled STATIC EXCLUDE_FROM_ALL "${VIGIL_COMPILED_SOURCE}")
  add_library(vigil::compiled ALIAS vigil_compiled)
  target_link_libraries(vigil_compiled PUBLIC vigil::vigil Threads::Threads)
  target_compile_definitions(vigil_compiled PUBLIC VIGIL_SEPARATE_COMPILATION=1)
endif()
