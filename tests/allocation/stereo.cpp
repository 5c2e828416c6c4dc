// census_sgm_matcher frame after frame on random-dot stereograms (known disparities; results
// never depend on the previous frame), allocating nothing after the first frame of a size
// (counting_new.hpp counts).
#include <catch2/catch.hpp>

#include <vigil/core/image.hpp>
#include <vigil/stereo/matcher.hpp>

#include "../stereo/stereogram.hpp"
#include "counting_new.hpp"

using namespace vigil;
using vigil_test::exact_share;
using vigil_test::shifted;

TEST_CASE("census_sgm_matcher: frame after frame, known disparities, no allocation after the first frame") {
    const int w = 96, h = 40;
    const image<gray8> left1 = vigil_test::random_image(w, h, 21), left2 = vigil_test::random_image(w, h, 22);
    const image<gray8> right1 = shifted(left1, 9, 31), right2 = shifted(left2, 5, 32);
    for (const int paths : {8, 4, 1}) {
        sgm_options o;
        o.paths = paths;
        o.subpixel = false;  // the stereogram's disparities are integers
        census_sgm_matcher matcher(census_options{}, o);
        (void)matcher.match(left1, right1, {0, 16});  // the first frame of this size allocates
        const double first = exact_share(matcher.disparity(), 9, 4);
        const std::size_t before = vigil_test::allocations();
        (void)matcher.match(left2, right2, {0, 16});
        const double second = exact_share(matcher.disparity(), 5, 4);
        image<float> out(w, h);  // allocates: outside the counted span
        const std::size_t before_into = vigil_test::allocations();
        matcher.match(left1, right1, {0, 16}, out.view());
        const std::size_t after = vigil_test::allocations();
        INFO("paths " << paths);
        CHECK(before_into - before == 1);  // the image above, nothing else
        CHECK(after == before_into);
        CHECK(first > 0.99);
        CHECK(second > 0.99);
        CHECK(exact_share(out.cview(), 9, 4) == first);  // the third call equals the first
    }
}

TEST_CASE("census_sgm_matcher: a larger frame grows the buffers, a smaller one reuses them") {
    const image<gray8> small = vigil_test::random_image(64, 24, 41), large = vigil_test::random_image(120, 50, 42);
    const image<gray8> small_right = shifted(small, 7, 43), large_right = shifted(large, 11, 44);
    sgm_options o;
    o.subpixel = false;
    census_sgm_matcher matcher(census_options{}, o);
    (void)matcher.match(large, large_right, {0, 32});
    CHECK(exact_share(matcher.disparity(), 11, 4) > 0.99);
    (void)matcher.match(small, small_right, {0, 16});  // a new map size: the map is reallocated
    CHECK(matcher.disparity().width() == 64);
    CHECK(exact_share(matcher.disparity(), 7, 4) > 0.99);
    image<float> out(64, 24);
    const std::size_t before = vigil_test::allocations();
    matcher.match(small, small_right, {0, 16}, out.view());  // into the caller's map: no allocation
    const std::size_t after = vigil_test::allocations();
    CHECK(after == before);
    CHECK_THROWS_AS(matcher.match(small, large, {0, 16}), vigil::error);  // sizes differ
}

