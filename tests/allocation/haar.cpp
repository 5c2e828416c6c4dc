// A cascade in ROM needs no heap: the cascade_view a program builds over the constexpr tables of
// tools/cascade_to_header (tests/haar/rom_cascade.hpp) allocates nothing (counting_new.hpp counts);
// its owning copy equals the XML it was generated from. That the view detects what OpenCV
// detects: tests/haar/compiled_in.cpp.
#include <catch2/catch.hpp>

#include <vigil/haar.hpp>

#include "counting_new.hpp"
#include "test_data.hpp"
#if VIGIL_HAVE_COMPILED_CASCADE
#include "../haar/rom_cascade.hpp"

using vigil_test::view_of_tables;

TEST_CASE("compiled-in cascade: the view over ROM tables is built without a heap") {
    const std::size_t before = vigil_test::allocations();
    const vigil::cascade_view rom = view_of_tables();
    CHECK(vigil_test::allocations() == before);
    CHECK(rom.feature_count() == 2913);
    const std::size_t before_copy = vigil_test::allocations();
    const vigil::cascade copy = vigil::cascade_from_tables(rom);  // the owning copy allocates: the counter counts
    CHECK(vigil_test::allocations() > before_copy);
    CHECK(copy == vigil::load_cascade(VIGIL_COMPILED_CASCADE_XML));  // the tables are the XML's
}
#else
TEST_CASE("compiled-in cascade: the view over ROM tables is built without a heap") {
    vigil_test::skipped("no compiled-in cascade (tools off or opencv-data missing)");
}
#endif
