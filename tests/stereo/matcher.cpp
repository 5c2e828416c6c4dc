// Tests of census_sgm_matcher (vigil/stereo/matcher.hpp): random-dot stereograms whose disparity
// is known exactly, frame after frame through one object (results never depend on the previous
// frame), and a counting global operator new that must see no allocation after the first frame of
// a size. The replacement operators below count for the whole vigil_test_stereo program; they
// forward to malloc / aligned_alloc and free, which is all they change.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <utility>
#include <vector>
#include <vigil/core/image.hpp>
#include <vigil/stereo/matcher.hpp>

#include "test_images.hpp"

namespace {
std::atomic<long> allocations{0};

void* counted(std::size_t size, std::size_t alignment) {
    allocations.fetch_add(1, std::memory_order_relaxed);
    if (size == 0) size = 1;
    void* p = nullptr;
    if (alignment <= alignof(std::max_align_t)) p = std::malloc(size);
    else if (posix_memalign(&p, alignment, size) != 0) p = nullptr;
    return p;
}
void* counted_or_throw(std::size_t size, std::size_t alignment) {
    void* p = counted(size, alignment);
    if (!p) throw std::bad_alloc();
    return p;
}
}  // namespace

void* operator new(std::size_t n) { return counted_or_throw(n, 0); }
void* operator new[](std::size_t n) { return counted_or_throw(n, 0); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_or_throw(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_or_throw(n, static_cast<std::size_t>(a)); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted(n, 0); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted(n, 0); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
    return counted(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
    return counted(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

using namespace vigil;

namespace {

// A random-dot stereogram with constant disparity d: right(x', y) = left(x' + d, y) where that
// exists, random elsewhere, so every left pixel x >= d has the true disparity d.
image<gray8> shifted(const image<gray8>& left, int d, unsigned seed) {
    image<gray8> right = vigil_test::random_image(left.width(), left.height(), seed);
    for (int y = 0; y < left.height(); ++y)
        for (int x = 0; x + d < left.width(); ++x) right(x, y) = left(x + d, y);
    return right;
}

// Share of the pixels x in [d + margin, w - margin), y in [margin, h - margin) whose disparity is
// exactly d (the truth of the stereogram).
double exact_share(image_view<const float> disparity, int d, int margin) {
    int good = 0, all = 0;
    for (int y = margin; y < disparity.height() - margin; ++y)
        for (int x = d + margin; x < disparity.width() - margin; ++x) {
            ++all;
            const float v = disparity(x, y);
            good += is_valid_disparity(v) && v == static_cast<float>(d);
        }
    return static_cast<double>(good) / all;
}

}  // namespace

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
        const long before = allocations.load();
        (void)matcher.match(left2, right2, {0, 16});
        const double second = exact_share(matcher.disparity(), 5, 4);
        image<float> out(w, h);  // allocates: outside the counted span
        const long before_into = allocations.load();
        matcher.match(left1, right1, {0, 16}, out.view());
        const long after = allocations.load();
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
    const long before = allocations.load();
    matcher.match(small, small_right, {0, 16}, out.view());  // into the caller's map: no allocation
    const long after = allocations.load();
    CHECK(after == before);
    CHECK_THROWS_AS(matcher.match(small, large, {0, 16}), vigil::error);  // sizes differ
}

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
