// vigil::compiled (docs/building.md): the heavy engines compiled once. Built with
// VIGIL_SEPARATE_COMPILATION=1, as is every translation unit that links it, whose headers then only
// declare these functions; here they are defined, once, with external linkage.
#if !VIGIL_SEPARATE_COMPILATION
#error "src/vigil_compiled.cpp is built with VIGIL_SEPARATE_COMPILATION=1 (the vigil::compiled target)"
#endif
#define VIGIL_COMPILING_ENGINES

#include "vigil/geometry/epnp.hpp"
#include "vigil/haar/detect.hpp"
