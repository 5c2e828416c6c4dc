// Tests of semi-global matching and scanline DP (Sect. 3.7): against a naive implementation of
// Hirschmueller's recurrence (min over all previous disparities, every path walked on its own),
// against exhaustive minimisation of a scanline energy, and on random-dot stereograms whose
// disparity is known exactly.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>
#include <vigil/core/image.hpp>
#include <vigil/stereo/census.hpp>
#include <vigil/stereo/scanline_dp.hpp>
#include <vigil/stereo/sgm.hpp>

#include "test_images.hpp"

using namespace vigil;

namespace {

using vigil_test::random_image;

// A random-dot stereogram: right(x', y) = left(x' + d(y), y) where that exists, random elsewhere,
// so left pixel x has the true disparity d(y).
template <class F>
image<gray8> right_view(const image<gray8>& left, F disparity_of_row, unsigned seed) {
    image<gray8> right = random_image(left.width(), left.height(), seed);
    for (int y = 0; y < left.height(); ++y)
        for (int x = 0; x + disparity_of_row(y) < left.width(); ++x) right(x, y) = left(x + disparity_of_row(y), y);
    return right;
}

cost_volume random_volume(int w, int h, disparity_range range, unsigned seed, int max_cost = 64) {
    cost_volume v(w, h, range, static_cast<std::uint8_t>(max_cost));
    std::mt19937 rng(seed);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int i = 0; i < range.count; ++i) v.costs(x, y)[i] = static_cast<std::uint8_t>(rng() % static_cast<unsigned>(max_cost));
    return v;
}

// Hirschmueller's Eq. 13 literally: L_r(p, d) = C(p, d) + min_k (L_r(p - r, k) + V(d, k)) - min_k L_r(p - r, k),
// one direction at a time, summed over the directions, 32-bit, no SIMD, no shared buffers.
std::vector<long> naive_sums(const cost_volume& v, int paths, const smoothness& s) {
    const int w = v.width(), h = v.height(), n = v.range().count;
    std::vector<long> sums(static_cast<std::size_t>(w * h * n), 0);
    std::vector<std::pair<int, int>> dirs;  // (dx, dy): previous pixel is (x - dx, y - dy)
    if (paths >= 1) dirs.push_back({1, 0});
    if (paths >= 2) dirs.push_back({-1, 0});
    if (paths >= 4) dirs.insert(dirs.end(), {{0, 1}, {0, -1}});
    if (paths >= 8) dirs.insert(dirs.end(), {{1, 1}, {-1, 1}, {1, -1}, {-1, -1}});
    for (const auto& [dx, dy] : dirs) {
        std::vector<long> l(static_cast<std::size_t>(w * h * n), 0);
        const auto idx = [&](int x, int y, int i) { return static_cast<std::size_t>((y * w + x) * n + i); };
        for (int yy = 0; yy < h; ++yy)
            for (int xx = 0; xx < w; ++xx) {
                const int y = dy >= 0 ? yy : h - 1 - yy, x = dx >= 0 ? xx : w - 1 - xx;
                const int px = x - dx, py = y - dy;
                const bool has = px >= 0 && px < w && py >= 0 && py < h;
                long min_prev = 0;
                if (has) {
                    min_prev = std::numeric_limits<long>::max();
                    for (int k = 0; k < n; ++k) min_prev = std::min(min_prev, l[idx(px, py, k)]);
                }
                for (int i = 0; i < n; ++i) {
                    long best = 0;
                    if (has) {
                        best = std::numeric_limits<long>::max();
                        for (int k = 0; k < n; ++k) best = std::min(best, l[idx(px, py, k)] + s.penalty(i - k));
                    }
                    l[idx(x, y, i)] = v.costs(x, y)[i] + best - min_prev;
                }
            }
        for (std::size_t k = 0; k < sums.size(); ++k) sums[k] += l[k];
    }
    if (paths == 0)
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int i = 0; i < n; ++i) sums[static_cast<std::size_t>((y * w + x) * n + i)] = v.costs(x, y)[i];
    return sums;
}

bool same(float a, float b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

}  // namespace

TEST_CASE("sgm: equals the naive recurrence for every path set and smoothness model") {
    const disparity_range range{1, 11};  // 11: a partial SIMD block
    const cost_volume v = random_volume(13, 9, range, 11);
    for (const auto model : {smoothness_model::sgm, smoothness_model::potts, smoothness_model::truncated_linear})
        for (const int paths : {0, 1, 2, 4, 8}) {
            const smoothness s{model, 6, model == smoothness_model::truncated_linear ? 40 : 30};
            sgm_options o;
            o.paths = paths;
            o.smooth = s;
            o.left_right_max_difference = -1;
            o.subpixel = true;
            const image<float> d = semi_global_matching(v, o);
            const std::vector<long> sums = naive_sums(v, paths, s);
            const int n = range.count;
            for (int y = 0; y < v.height(); ++y)
                for (int x = 0; x < v.width(); ++x) {
                    const long* s0 = &sums[static_cast<std::size_t>((y * v.width() + x) * n)];
                    int best = 0;
                    for (int i = 1; i < n; ++i)
                        if (s0[i] < s0[best]) best = i;
                    float expected = static_cast<float>(range.min_disparity + best);
                    if (best > 0 && best + 1 < n) {
                        const long den = s0[best - 1] - 2 * s0[best] + s0[best + 1];
                        if (den > 0)
                            expected += std::clamp(static_cast<float>(s0[best - 1] - s0[best + 1]) / static_cast<float>(2 * den),
                                                   -0.5f, 0.5f);
                    }
                    if (x - (range.min_disparity + best) < 0) expected = invalid_disparity;
                    INFO("model " << int(model) << " paths " << paths << " at (" << x << ", " << y << ")");
                    REQUIRE(same(d(x, y), expected));
                }
        }
}

TEST_CASE("sgm: SIMD and scalar kernels give identical maps") {
    // The portable kernel is the one checked against the naive recurrence above; the SSE2 and
    // AVX2 kernels (where compiled in and run by this CPU) must give the same map, bit for bit.
    std::vector<detail::sgm_kernel> kernels;
    if (detail::stereo_simd) kernels.push_back(detail::sgm_kernel::sse2);
    if (detail::stereo_simd && detail::cpu_has_avx2()) kernels.push_back(detail::sgm_kernel::avx2);
    for (const int count : {5, 8, 16, 23, 40})
        for (const auto model : {smoothness_model::sgm, smoothness_model::potts, smoothness_model::truncated_linear})
            for (const int paths : {0, 1, 2, 4, 8}) {
                const cost_volume v = random_volume(37, 11, {0, count}, static_cast<unsigned>(count), 200);
                sgm_options o;
                o.paths = paths;
                o.smooth = {model, 9, 150};
                o.uniqueness_ratio = 5;
                sgm_workspace wa;
                image<float> a(37, 11);
                detail::semi_global_matching_impl(v, o, wa, a.view(), detail::sgm_kernel::portable);
                for (const auto kernel : kernels) {
                    sgm_workspace wb;
                    image<float> b(37, 11), c(37, 11);
                    detail::semi_global_matching_impl(v, o, wb, b.view(), kernel);
                    // A reused workspace (holding the previous call's buffers) gives the same map again.
                    detail::semi_global_matching_impl(v, o, wa, c.view(), kernel);
                    for (int y = 0; y < 11; ++y)
                        for (int x = 0; x < 37; ++x) {
                            INFO("kernel " << int(kernel) << " count " << count << " model " << int(model) << " paths "
                                           << paths << " at (" << x << ", " << y << ")");
                            REQUIRE(same(a(x, y), b(x, y)));
                            REQUIRE(same(a(x, y), c(x, y)));
                        }
                }
            }
}

TEST_CASE("sgm: random-dot stereogram with constant disparity is recovered exactly") {
    const int w = 96, h = 40, true_d = 9;
    const image<gray8> left = random_image(w, h, 21);
    const image<gray8> right = right_view(left, [](int) { return 9; }, 22);
    const census_options census{};  // 9 x 7 census
    const cost_volume v = census_cost_volume(left, right, {0, 24}, census);
    for (const int paths : {4, 8}) {
        sgm_options o;
        o.paths = paths;
        o.subpixel = false;
        const image<float> d = semi_global_matching(v, o);
        int wrong = 0;
        for (int y = 0; y < h; ++y)
            for (int x = true_d + census.radius_x; x < w - census.radius_x; ++x) wrong += !(d(x, y) == true_d);
        CHECK(wrong == 0);
        // Near the left border only disparities d <= x have a right partner: others are invalid.
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < true_d; ++x) CHECK((std::isnan(d(x, y)) || d(x, y) <= x));
    }
    // With sub-pixel refinement the error stays below half a pixel.
    const image<float> ds = semi_global_matching(v);
    double worst = 0;
    for (int y = 0; y < h; ++y)
        for (int x = true_d + census.radius_x; x < w - census.radius_x; ++x)
            worst = std::max(worst, std::fabs(double(ds(x, y)) - true_d));
    CHECK(worst <= 0.5);
}

TEST_CASE("sgm: random-dot stereogram of a slanted plane (disparity 3 + y / 8)") {
    const int w = 96, h = 64;
    const auto plane = [](int y) { return 3 + y / 8; };
    const image<gray8> left = random_image(w, h, 31);
    const image<gray8> right = right_view(left, plane, 32);
    // The book's 9 x 3 mean-normalised census (Fig. 3.6): windows one row high above and below.
    const census_options mcen{4, 1, census_reference::mean, census_comparison::ternary_hamming};
    const cost_volume v = census_cost_volume(left, right, {0, 16}, mcen);
    sgm_options o;
    o.subpixel = false;
    o.smooth = {smoothness_model::sgm, 4, 40};
    const image<float> d = semi_global_matching(v, o);
    int wrong = 0, checked = 0;
    for (int y = 0; y < h; ++y) {
        if (y % 8 == 0 || y % 8 == 7) continue;  // windows straddle two disparities
        for (int x = plane(y) + mcen.radius_x; x < w - mcen.radius_x; ++x, ++checked) wrong += !(d(x, y) == plane(y));
    }
    CHECK(checked > 3800);  // 48 rows x 81 or so columns
    CHECK(wrong == 0);
}

TEST_CASE("scanline_dp: equals exhaustive minimisation of the row energy") {
    // W = 5 pixels, 4 disparities: 4^5 = 1024 labellings of one row.
    const disparity_range range{0, 4};
    cost_volume v = random_volume(5, 3, range, 41, 30);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x)
            for (int i = x + 1; i < 4; ++i) v.costs(x, y)[i] = 255;
    for (const auto model : {smoothness_model::sgm, smoothness_model::potts, smoothness_model::truncated_linear}) {
        const smoothness s{model, 4, 11};
        const image<float> d = scanline_dp(v, s);
        for (int y = 0; y < 3; ++y) {
            long best = std::numeric_limits<long>::max();
            for (int code = 0; code < 1024; ++code) {
                long e = 0;
                int prev = -1;
                for (int x = 0, c = code; x < 5; ++x, c /= 4) {
                    e += v.costs(x, y)[c % 4];
                    if (prev >= 0) e += s.penalty(c % 4 - prev);
                    prev = c % 4;
                }
                best = std::min(best, e);
            }
            // Energy of the DP's labelling (all labels valid: x - d < 0 costs 255, never optimal).
            long e = 0;
            int prev = -1;
            for (int x = 0; x < 5; ++x) {
                REQUIRE_FALSE(std::isnan(d(x, y)));
                const int label = static_cast<int>(d(x, y));
                e += v.costs(x, y)[label];
                if (prev >= 0) e += s.penalty(label - prev);
                prev = label;
            }
            INFO("model " << int(model) << " row " << y);
            CHECK(e == best);
        }
    }
}

TEST_CASE("scanline_dp: random-dot stereogram with constant disparity") {
    const int w = 80, h = 12, true_d = 6;
    const image<gray8> left = random_image(w, h, 51);
    const image<gray8> right = right_view(left, [](int) { return 6; }, 52);
    const cost_volume v = census_cost_volume(left, right, {0, 16});
    const image<float> d = scanline_dp(v, {smoothness_model::sgm, 10, 120});
    int wrong = 0;
    for (int y = 0; y < h; ++y)
        for (int x = true_d + 4; x < w - 4; ++x) wrong += !(d(x, y) == true_d);
    CHECK(wrong == 0);
}

TEST_CASE("matching: bad input") {
    const cost_volume v = random_volume(8, 4, {0, 4}, 1);
    sgm_options o;
    o.paths = 3;
    CHECK_THROWS_AS(semi_global_matching(v, o), vigil::error);
    o.paths = 8;
    o.smooth.p2 = max_sgm_penalty + 1;
    CHECK_THROWS_AS(semi_global_matching(v, o), vigil::error);
    o.smooth = {smoothness_model::sgm, -1, 10};
    CHECK_THROWS_AS(semi_global_matching(v, o), vigil::error);
    o.smooth = {};
    o.uniqueness_ratio = 100;
    CHECK_THROWS_AS(semi_global_matching(v, o), vigil::error);
    CHECK_THROWS_AS(semi_global_matching(cost_volume{}), vigil::error);
    CHECK_THROWS_AS(scanline_dp(cost_volume{}), vigil::error);
    CHECK_THROWS_AS(scanline_dp(v, {smoothness_model::sgm, 1, max_sgm_penalty + 1}), vigil::error);
}
