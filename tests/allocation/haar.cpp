// A cascade in ROM needs no heap: the cascade_view a program builds over the constexpr tables of
// tools/cascade_to_header (generated at build time, tests/CMakeLists.txt) allocates nothing, and
// detecting with it allocates only what detect itself needs (counting_new.hpp counts). That the
// view equals the loaded XML and detects what OpenCV detects: tests/haar/compiled_in.cpp.
#include <catch2/catch.hpp>

#include <vigil/haar.hpp>

#include "counting_new.hpp"
#include "test_data.hpp"
#if VIGIL_HAVE_COMPILED_CASCADE
#include "vigil_test_cascade.hpp"

namespace {
namespace compiled = vigil_cascades::frontalface_default;

/// The view a program builds at run time from tables in ROM (not a constant the compiler folds).
[[gnu::noinline]] vigil::cascade_view view_of_tables() {
    return {compiled::kind,  compiled::window, compiled::categories, compiled::stages,        compiled::trees,
            compiled::nodes, compiled::leaves, compiled::subsets,    compiled::haar_features, compiled::lbp_features};
}
}  // namespace

TEST_CASE("compiled-in cascade: the view over ROM tables is built without a heap") {
    const std::size_t before = vigil_test::allocations();
    const vigil::cascade_view rom = view_of_tables();
    CHECK(vigil_test::allocations() == before);
    CHECK(rom.feature_count() == 2913);
    const std::size_t before_copy = vigil_test::allocations();
    const vigil::cascade copy = vigil::cascade_from_tables(rom);  // the owning copy allocates: the counter counts
    CHECK(vigil_test::allocations() > before_copy);
    CHECK(copy == vigil::cascade_from_tables(compiled::view));
}
#else
TEST_CASE("compiled-in cascade: the view over ROM tables is built without a heap") {
    vigil_test::skipped("no compiled-in cascade (tools off or opencv-data missing)");
}
#endif
