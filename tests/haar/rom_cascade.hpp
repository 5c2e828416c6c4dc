// The cascade compiled into the test programs by tools/cascade_to_header (generated at build time,
// tests/CMakeLists.txt; VIGIL_HAVE_COMPILED_CASCADE), for tests/haar/compiled_in.cpp and
// tests/allocation/haar.cpp.
#pragma once

#if VIGIL_HAVE_COMPILED_CASCADE
#include <vigil/haar/cascade.hpp>

#include "vigil_test_cascade.hpp"

namespace vigil_test {

namespace compiled = vigil_cascades::frontalface_default;

/// The view a program builds at run time from tables in ROM (not a constant the compiler folds).
[[gnu::noinline]] inline vigil::cascade_view view_of_tables() {
    return {compiled::kind,  compiled::window, compiled::categories, compiled::stages,        compiled::trees,
            compiled::nodes, compiled::leaves, compiled::subsets,    compiled::haar_features, compiled::lbp_features};
}

}  // namespace vigil_test
#endif
