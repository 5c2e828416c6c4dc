// Tests of the data costs (Eq. 3.22-3.24): SSD and census values computed by hand on tiny images,
// and every entry of the cost volumes against a brute-force evaluation of the definitions.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>
#include <vigil/core/image.hpp>
#include <vigil/stereo/census.hpp>
#include <vigil/stereo/ssd.hpp>

using namespace vigil;

namespace {

image<gray8> from_rows(int w, int h, std::initializer_list<int> values) {
    image<gray8> img(w, h);
    auto it = values.begin();
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) img(x, y) = static_cast<gray8>(*it++);
    return img;
}

image<gray8> random_image(int w, int h, unsigned seed, int levels = 256) {
    image<gray8> img(w, h);
    std::mt19937 rng(seed);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) img(x, y) = static_cast<gray8>(rng() % static_cast<unsigned>(levels));
    return img;
}

int clamped(const image<gray8>& img, int x, int y) {
    return img(std::clamp(x, 0, img.width() - 1), std::clamp(y, 0, img.height() - 1));
}

// Eq. 3.24 written out position by position, for the brute-force comparison.
int brute_census(const image<gray8>& a, int xa, const image<gray8>& b, int xb, int y, const census_options& o) {
    const int n = (2 * o.radius_x + 1) * (2 * o.radius_y + 1);
    const auto reference = [&](const image<gray8>& img, int x) {
        if (o.reference == census_reference::centre) return static_cast<double>(img(x, y));
        double s = 0;
        for (int j = -o.radius_y; j <= o.radius_y; ++j)
            for (int i = -o.radius_x; i <= o.radius_x; ++i) s += clamped(img, x + i, y + j);
        return s / n;
    };
    const double ra = reference(a, xa), rb = reference(b, xb);
    int cost = 0;
    for (int j = -o.radius_y; j <= o.radius_y; ++j)
        for (int i = -o.radius_x; i <= o.radius_x; ++i) {
            if (o.reference == census_reference::centre && i == 0 && j == 0) continue;
            const double va = clamped(a, xa + i, y + j), vb = clamped(b, xb + i, y + j);
            const int sa = va < ra ? -1 : va > ra ? 1 : 0, sb = vb < rb ? -1 : vb > rb ? 1 : 0;
            switch (o.comparison) {
                case census_comparison::binary: cost += (sa < 0) != (sb < 0); break;
                case census_comparison::ternary_hamming: cost += sa != sb; break;
                case census_comparison::ternary_eq_3_24: cost += !((sa < 0 && sb < 0) || (sa > 0 && sb > 0)); break;
            }
        }
    return cost;
}

}  // namespace

TEST_CASE("ssd: Eq. 3.22 by hand") {
    const auto left = from_rows(5, 3, {1, 2, 3, 4, 5, 2, 4, 6, 8, 10, 0, 0, 0, 0, 0});
    const auto right = from_rows(5, 3, {1, 1, 1, 1, 1, 3, 3, 3, 3, 3, 1, 2, 3, 4, 5});
    // Left window columns 2..4 and right window columns 1..3 (pixel (3, 1), d = 1, k = 1):
    //   row 0: 3 4 5 - 1 1 1 = 2 3 4   -> 4 + 9 + 16 = 29
    //   row 1: 6 8 10 - 3 3 3 = 3 5 7  -> 9 + 25 + 49 = 83
    //   row 2: 0 0 0 - 2 3 4           -> 4 + 9 + 16 = 29,   total 141
    CHECK(ssd(left, right, 3, 1, 1, 1) == 141);
    // k = 0: (8 - 3)^2 = 25.
    CHECK(ssd(left, right, 3, 1, 1, 0) == 25);
    // As an 8-bit cost with scale 1: 141 / 9 = 15 (integer division).
    const cost_volume v = ssd_cost_volume(left, right, {0, 2}, {1, 1});
    CHECK(v.at(3, 1, 1) == 15);
    // x - d < 0 has no match: the largest cost.
    CHECK(v.at(0, 1, 1) == 255);
    // Border replication: pixel (0, 0), d = 0, k = 1: left window rows (0, 0, 1) cols (0, 0, 1):
    //   left  1 1 2 / 1 1 2 / 2 2 4,  right 1 1 1 / 1 1 1 / 3 3 3
    //   diffs 0 0 1 / 0 0 1 / -1 -1 1 -> 5
    CHECK(ssd(left, right, 0, 0, 0, 1) == 5);
}

TEST_CASE("ssd: cost volume equals the definition everywhere") {
    const auto left = random_image(23, 9, 1), right = random_image(23, 9, 2);
    const disparity_range range{2, 7};
    for (const ssd_options o : {ssd_options{0, 1}, ssd_options{2, 4}, ssd_options{3, 2}}) {
        const cost_volume v = ssd_cost_volume(left, right, range, o);
        const int n = (2 * o.radius + 1) * (2 * o.radius + 1);
        for (int y = 0; y < 9; ++y)
            for (int x = 0; x < 23; ++x)
                for (int d = range.min_disparity; d <= range.max_disparity(); ++d) {
                    const int expected =
                        x - d < 0 ? 255 : static_cast<int>(std::min<std::int64_t>(255, ssd(left, right, x, y, d, o.radius) / (n * o.scale)));
                    REQUIRE(v.at(x, y, d) == expected);
                }
    }
}

TEST_CASE("census: Eq. 3.24 by hand, centre reference") {
    // Left window        Right window      signs against the centre (row-major, centre skipped)
    //   5 1 9              4 4 4           left:  0 - + - + 0 - +
    //   3 5 7              1 4 9           right: 0 0 0 - + 0 - 0
    //   5 2 8              4 0 4
    const auto left = from_rows(3, 3, {5, 1, 9, 3, 5, 7, 5, 2, 8});
    const auto right = from_rows(3, 3, {4, 4, 4, 1, 4, 9, 4, 0, 4});
    census_options o{1, 1, census_reference::centre, census_comparison::binary};
    const census_image c = census_transform(left, o);
    // less bits 1, 3, 6 -> 0b01001010; greater bits 2, 4, 7 -> 0b10010100.
    CHECK(c.less(1, 1) == 0x4Au);
    CHECK(c.greater(1, 1) == 0x94u);
    // binary: "less" bits differ only at position 1 -> 1.
    CHECK(census_cost_volume(left, right, {0, 1}, o).at(1, 1, 0) == 1);
    // ternary Hamming: signs differ at positions 1, 2, 7 -> 3.
    o.comparison = census_comparison::ternary_hamming;
    CHECK(census_cost_volume(left, right, {0, 1}, o).at(1, 1, 0) == 3);
    // Eq. 3.24: both below at 3 and 6, both above at 4: 3 agreements of 8 -> 5.
    o.comparison = census_comparison::ternary_eq_3_24;
    CHECK(census_cost_volume(left, right, {0, 1}, o).at(1, 1, 0) == 5);
}

TEST_CASE("census: Eq. 3.23-3.24 by hand, mean reference (MCEN)") {
    // Left mean 45 / 9 = 5, right mean 34 / 9 = 3.78; signs over all 9 positions:
    //   left:  0 - + - 0 + 0 - +      right: + + + - + + + - +
    const auto left = from_rows(3, 3, {5, 1, 9, 3, 5, 7, 5, 2, 8});
    const auto right = from_rows(3, 3, {4, 4, 4, 1, 4, 9, 4, 0, 4});
    census_options o{1, 1, census_reference::mean, census_comparison::binary};
    // binary: below-mean bits differ at position 1 only -> 1.
    CHECK(census_cost_volume(left, right, {0, 1}, o).at(1, 1, 0) == 1);
    // ternary Hamming: differ at 0, 1, 4, 6 -> 4.
    o.comparison = census_comparison::ternary_hamming;
    CHECK(census_cost_volume(left, right, {0, 1}, o).at(1, 1, 0) == 4);
    // Eq. 3.24: agreements at 2, 3, 5, 7, 8 -> 9 - 5 = 4.
    o.comparison = census_comparison::ternary_eq_3_24;
    CHECK(census_cost_volume(left, right, {0, 1}, o).at(1, 1, 0) == 4);
}

TEST_CASE("census: cost volume equals the definition everywhere") {
    // Few grey levels make ties frequent, so the three comparisons really differ. Width 57: the
    // AVX2 signatures do 32 pixels, SSE2 the next 16, the scalar code the last 9.
    const auto left = random_image(57, 7, 3, 4), right = random_image(57, 7, 4, 4);
    const disparity_range range{1, 21};  // 21: not a multiple of the SIMD width
    for (const auto reference : {census_reference::centre, census_reference::mean})
        for (const auto comparison :
             {census_comparison::binary, census_comparison::ternary_hamming, census_comparison::ternary_eq_3_24})
            for (const auto& [rx, ry] : {std::pair{1, 1}, std::pair{4, 3}, std::pair{4, 1}}) {
                const census_options o{rx, ry, reference, comparison};
                std::vector<cost_volume> volumes;
                volumes.push_back(census_cost_volume(left, right, range, o));  // the kernel this CPU runs
                std::vector<detail::census_kernel> kernels{detail::census_kernel::portable};
                if (detail::stereo_simd) kernels.push_back(detail::census_kernel::sse2);
                if (detail::stereo_simd && detail::cpu_has_avx2()) kernels.push_back(detail::census_kernel::avx2);
                for (const auto kernel : kernels) {
                    // Into a volume holding other values: every entry, padding included, is written.
                    cost_volume v(57, 7, range, 77);
                    v.reshape_for_overwrite(57, 7, range, static_cast<std::uint8_t>(o.bits()));
                    detail::census_volume_buffers ws;
                    detail::census_cost_volume_impl(left, right, o, v, ws, kernel);
                    volumes.push_back(std::move(v));
                }
                for (const cost_volume& v : volumes) {
                    CHECK(v.invalid_cost() == o.bits());
                    for (int y = 0; y < 7; ++y)
                        for (int x = 0; x < 57; ++x) {
                            for (int d = range.min_disparity; d <= range.max_disparity(); ++d) {
                                const int expected = x - d < 0 ? o.bits() : brute_census(left, x, right, x - d, y, o);
                                REQUIRE(v.at(x, y, d) == expected);
                            }
                            for (int i = range.count; i < v.padded_count(); ++i) REQUIRE(int(v.costs(x, y)[i]) == o.bits());
                        }
                }
            }
}

TEST_CASE("census: the SIMD kernel equals the scalar one") {
    std::mt19937_64 rng(5);
    std::vector<std::uint64_t> rl(70), rg(70);
    for (auto& v : rl) v = rng();
    for (auto& v : rg) v = rng();
    for (auto& v : rg) v &= ~rl[static_cast<std::size_t>(&v - rg.data())];  // less and greater disjoint
    for (const auto comparison :
         {census_comparison::binary, census_comparison::ternary_hamming, census_comparison::ternary_eq_3_24}) {
        std::uint8_t a[80] = {}, b[80] = {};
        const std::uint64_t la = rng(), ga = rng() & ~la;
        detail::census_costs<true>(la, ga, rl.data(), rg.data(), a, 67, comparison, 64);
        detail::census_costs<false>(la, ga, rl.data(), rg.data(), b, 67, comparison, 64);
        for (int i = 0; i < 67; ++i) REQUIRE(int(a[i]) == int(b[i]));
        if (detail::stereo_simd && detail::cpu_has_avx2()) {
            std::uint8_t c[80] = {};
            detail::census_costs_with(detail::census_kernel::avx2, la, ga, rl.data(), rg.data(), c, 67, comparison, 64);
            for (int i = 0; i < 67; ++i) REQUIRE(int(c[i]) == int(b[i]));
        }
        // And the scalar one is the definition: popcount of 64-bit words by bits.
        int bits = 0;
        for (int k = 0; k < 64; ++k) bits += ((la ^ rl[0]) >> k) & 1;
        if (comparison == census_comparison::binary) CHECK(int(b[0]) == bits);
    }
}

TEST_CASE("costs: bad input") {
    const image<gray8> a(20, 10), b(21, 10), empty;
    CHECK_THROWS_AS(census_cost_volume(a, b, {0, 4}), vigil::error);          // sizes differ
    CHECK_THROWS_AS(census_cost_volume(a, a, {0, 21}), vigil::error);         // range wider than the image
    CHECK_THROWS_AS(census_cost_volume(a, a, {15, 6}), vigil::error);         // min + count > width
    CHECK_THROWS_AS(census_cost_volume(a, a, {0, 0}), vigil::error);          // no disparities
    CHECK_THROWS_AS(census_cost_volume(a, a, {-1, 4}), vigil::error);         // negative minimum
    CHECK_THROWS_AS(census_cost_volume(empty, empty, {0, 1}), vigil::error);  // empty images
    CHECK_THROWS_AS(census_cost_volume(a, a, {0, 4}, {4, 4}), vigil::error);  // 81 positions > 64
    CHECK_THROWS_AS(census_transform(empty), vigil::error);
    CHECK_THROWS_AS(ssd_cost_volume(a, b, {0, 4}), vigil::error);
    CHECK_THROWS_AS(ssd_cost_volume(a, a, {0, 30}), vigil::error);
    CHECK_THROWS_AS(ssd_cost_volume(empty, empty, {0, 1}), vigil::error);
    CHECK_THROWS_AS(ssd_cost_volume(a, a, {0, 4}, {11, 1}), vigil::error);
    CHECK_THROWS_AS(ssd(a, a, 2, 2, 3, 1), vigil::error);  // x - d < 0
    CHECK_THROWS_AS(cost_volume(0, 5, {0, 4}), vigil::error);
    try {
        (void)census_cost_volume(a, b, {0, 4});
    } catch (const vigil::error& e) {
        CHECK(std::string(e.what()).find("20x10") != std::string::npos);
        CHECK(std::string(e.what()).find("21x10") != std::string::npos);
    }
}
