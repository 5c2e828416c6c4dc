// Tests of census_sgm_matcher (vigil/stereo/matcher.hpp): its map equals census_cost_volume +
// semi_global_matching for every comparison, path set and kernel. Frame after frame on
// random-dot stereograms and without allocation after the first frame: tests/allocation/stereo.cpp.
#include <catch2/catch.hpp>

#include <cmath>
#include <utility>
#include <vector>
#include <vigil/core/image.hpp>
#include <vigil/stereo/matcher.hpp>

#include "stereogram.hpp"
#include "test_images.hpp"

using namespace vigil;
using vigil_test::exact_share;
using vigil_test::shifted;

TEST_CASE("census_sgm_matcher: the map of census_cost_volume + semi_global_matching, for every kernel") {
    // The matcher computes the census costs row by row instead of as a volume; the map must be
    // that of the two free functions (whose costs and recurrence are checked against their
    // definitions in costs.cpp and matching.cpp), for every comparison, path set and kernel.
    const image<gray8> left = vigil_test::random_image(53, 19, 51), right = shifted(left, 6, 52);
    std::vector<std::pair<detail::census_kernel, detail::sgm_kernel>> kernels{
        {detail::census_kernel::portable, detail::sgm_kernel::portable}};
    if (detail::stereo_simd) kernels.push_back({detail::census_kernel::sse2, detail::sgm_kernel::sse2});
    if (detail::stereo_simd && detail::cpu_has_avx2())
        kernels.push_back({detail::census_kernel::avx2, detail::sgm_kernel::avx2});
    for (const auto comparison :
         {census_comparison::binary, census_comparison::ternary_hamming, census_comparison::ternary_eq_3_24})
        for (const int paths : {0, 1, 2, 8}) {
            const census_options co{3, 2, census_reference::centre, comparison};
            sgm_options o;
            o.paths = paths;
            const disparity_range range{2, 21};
            const image<float> expected = semi_global_matching(census_cost_volume(left, right, range, co), o);
            census_sgm_matcher matcher(co, o);
            for (const auto& kernel : kernels) {
                image<float> d(53, 19);
                matcher.match(left, right, range, d.view(), kernel.first, kernel.second);
                for (int y = 0; y < 19; ++y)
                    for (int x = 0; x < 53; ++x) {
                        const float a = d(x, y), b = expected(x, y);
                        INFO("comparison " << int(comparison) << " paths " << paths << " kernel "
                                           << int(kernel.second) << " at (" << x << ", " << y << ")");
                        REQUIRE(((std::isnan(a) && std::isnan(b)) || a == b));
                    }
            }
        }
}
