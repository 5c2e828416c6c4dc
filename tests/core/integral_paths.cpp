// The SIMD kernels of vigil/core/integral.hpp (AVX2, AVX-512) against the definitions summed
// pixel by pixel, against the portable loops and, where OpenCV is installed, against
// cv::integral: every path must give the same values, for every width, alignment and value range,
// with int32/double accumulators and with the uint32 (mod 2^32) ones of the cascade detector.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstdlib>
#include <random>
#include <vector>
#include <vigil/core/image.hpp>
#include <vigil/core/integral.hpp>

#include "test_data.hpp"
#if VIGIL_HAVE_OPENCV
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#endif

using namespace vigil;
using detail::simd_path;

namespace {

std::vector<simd_path> paths() {
    std::vector<simd_path> p{simd_path::portable};
    if (detail::cpu_has_avx2()) p.push_back(simd_path::avx2);
    else vigil_test::skipped("CPU without AVX2: the AVX2 integral kernel is not tested");
    if (detail::cpu_has_avx512()) p.push_back(simd_path::avx512);
    else vigil_test::skipped("CPU without AVX-512F: the AVX-512 integral kernel is not tested");
    return p;
}
const char* name(simd_path p) {
    return p == simd_path::portable ? "portable" : p == simd_path::avx2 ? "avx2" : "avx512";
}

image<gray8> random_image(int w, int h, unsigned seed, int lo = 0, int hi = 255) {
    image<gray8> img(w, h);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> d(lo, hi);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) img(x, y) = static_cast<gray8>(d(rng));
    return img;
}

}  // namespace

TEST_CASE("integral paths: every entry equals the brute-force sums, all widths and offsets") {
    // Widths 1..70 cover every tail after the 16-pixel blocks; sub-views starting at columns
    // 0..3 of a wider image move the outputs' alignment relative to the source.
    const auto big = random_image(90, 9, 5);
    const auto bright = random_image(90, 9, 6, 250, 255);  // near the packed-lane limits
    for (const auto* source : {&big, &bright})
        for (int w = 1; w <= 70; ++w)
            for (int offset : {0, 3}) {
                const auto img = sub(source->cview(), {offset, 1, w, 7});
                for (simd_path p : paths()) {
                    image<std::int32_t> sum(w + 1, 8), sum_only(w + 1, 8);
                    image<double> sq(w + 1, 8);
                    detail::integral_sum_sqsum(img, sum.view(), sq.view(), p);
                    detail::integral_sum(img, sum_only.view(), p);
                    long bad = 0;  // counted, one assertion per configuration (fast under ASan)
                    for (int Y = 0; Y <= 7; ++Y) {
                        std::int64_t s = 0, q = 0;
                        for (int X = 0; X <= w; ++X) {
                            if (X > 0)
                                for (int y = 0; y < Y; ++y) s += img(X - 1, y), q += img(X - 1, y) * img(X - 1, y);
                            bad += sum(X, Y) != s || sum_only(X, Y) != s || sq(X, Y) != double(q);
                        }
                    }
                    INFO(name(p) << " width " << w << " offset " << offset);
                    REQUIRE(bad == 0);
                }
            }
}

TEST_CASE("integral paths: tilted sums equal the brute-force definition (Eq. 3.6), all widths") {
    // T(X, Y) = sum of I(x, y) over y < Y, |x - X + 1| <= Y - 1 - y (also for X = 0).
    const auto big = random_image(50, 9, 8);
    for (int w = 1; w <= 40; ++w) {
        const auto img = sub(big.cview(), {1, 0, w, 9});
        for (simd_path p : paths()) {
            image<std::int32_t> t(w + 1, 10);
            detail::tilted_integral(img, t.view(), p);
            long bad = 0;
            for (int Y = 0; Y <= 9; ++Y)
                for (int X = 0; X <= w; ++X) {
                    std::int64_t expected = 0;
                    for (int y = 0; y < Y; ++y)
                        for (int x = 0; x < w; ++x)
                            if (std::abs(x - X + 1) <= Y - 1 - y) expected += img(x, y);
                    bad += t(X, Y) != expected;
                }
            INFO(name(p) << " width " << w);
            REQUIRE(bad == 0);
        }
    }
}

TEST_CASE("integral paths: all-255 rows of the widest width the int32 row prefix allows") {
    // 33025 * 255^2 = 2,147,450,625 < 2^31: the largest row sum of squares the kernels keep in
    // int32; the exact totals are computed here in int64.
    const int w = detail::integral_avx2_max_width;
    image<gray8> img(w, 2, 255);
    for (simd_path p : paths()) {
        image<std::int32_t> sum(w + 1, 3);
        image<double> sq(w + 1, 3);
        detail::integral_sum_sqsum(img.cview(), sum.view(), sq.view(), p);
        INFO(name(p));
        CHECK(sum(w, 1) == std::int64_t{255} * w);
        CHECK(sum(w, 2) == std::int64_t{2} * 255 * w);
        CHECK(sq(w, 1) == double(std::int64_t{65025} * w));
        CHECK(sq(w, 2) == double(std::int64_t{2} * 65025 * w));
        CHECK(sq(12345, 2) == double(std::int64_t{2} * 65025 * 12345));
    }
    // One pixel wider: the kernels are not used (the portable loop keeps int64), same values.
    image<gray8> wider(w + 1, 1, 255);
    image<std::int32_t> sum(w + 2, 2);
    image<double> sq(w + 2, 2);
    for (simd_path p : paths()) {
        detail::integral_sum_sqsum(wider.cview(), sum.view(), sq.view(), p);
        CHECK(sq(w + 1, 1) == double(std::int64_t{65025} * (w + 1)));
    }
}

TEST_CASE("integral paths: uint32 sums count mod 2^32, every path, all widths and offsets") {
    // The planes of vigil::detect: OpenCV's cascade detector keeps its squared integral in CV_32S
    // and lets it wrap; window differences taken mod 2^32 stay exact. Truth: int64 brute force.
    const auto big = random_image(50, 9, 9, 200, 255);
    for (int w = 1; w <= 40; ++w)
        for (int offset : {0, 3}) {
            const auto img = sub(big.cview(), {offset, 1, w, 7});
            for (simd_path p : paths()) {
                image<std::uint32_t> sum(w + 1, 8), sum_only(w + 1, 8), sq(w + 1, 8), tilted(w + 1, 8);
                detail::integral_sum_sqsum(img, sum.view(), sq.view(), p);
                detail::integral_sum(img, sum_only.view(), p);
                detail::tilted_integral(img, tilted.view(), p);
                long bad = 0;
                for (int Y = 0; Y <= 7; ++Y)
                    for (int X = 0; X <= w; ++X) {
                        std::int64_t s = 0, q = 0, t = 0;
                        for (int y = 0; y < Y; ++y)
                            for (int x = 0; x < w; ++x) {
                                if (x < X) s += img(x, y), q += img(x, y) * img(x, y);
                                if (std::abs(x - X + 1) <= Y - 1 - y) t += img(x, y);
                            }
                        bad += sum(X, Y) != std::uint32_t(s) || sum_only(X, Y) != std::uint32_t(s) ||
                               sq(X, Y) != std::uint32_t(q) || tilted(X, Y) != std::uint32_t(t);
                    }
                INFO(name(p) << " width " << w << " offset " << offset);
                REQUIRE(bad == 0);
            }
        }
    // 300 x 300 pixels of 255: the squared sum passes 2^32 (90000 * 65025 = 5.85e9) and wraps,
    // no error; a 200 x 200 window's squared sum (2.6e9 < 2^32), taken mod 2^32, is still exact.
    const image<gray8> white(300, 300, 255);
    for (simd_path p : paths()) {
        image<std::uint32_t> sum(301, 301), sq(301, 301);
        detail::integral_sum_sqsum(white.cview(), sum.view(), sq.view(), p);
        INFO(name(p));
        CHECK(sq(300, 300) == std::uint32_t(std::int64_t{65025} * 90000 % (std::int64_t{1} << 32)));
        CHECK(rect_sum(sq.cview(), {100, 100, 200, 200}) == std::uint32_t{65025} * 40000);
        CHECK(sum(300, 300) == 255u * 90000);
    }
}

#if VIGIL_HAVE_OPENCV
TEST_CASE("integral paths: identical to cv::integral on real images") {
#ifdef NDEBUG
    const auto files = {"udacity_highway_rear/test1.jpg", "kitti_object_sample/image_2/000001.png"};
#else
    const auto files = {"kitti_object_sample/image_2/000001.png"};  // one frame in debug/ASan builds
#endif
    for (const char* file : files) {
        const auto path = vigil_test::data_file(file);
        if (!path) continue;
        const cv::Mat grey = cv::imread(path->string(), cv::IMREAD_GRAYSCALE);
        REQUIRE(!grey.empty());
        cv::Mat cs, cq, ct, cq32;
        cv::integral(grey, cs, cq, ct, CV_32S, CV_64F);
        cv::integral(grey, cs, cq32, CV_32S, CV_32S);  // the cascade detector's planes (its squares wrap)
        const image_view<const gray8> v(grey.ptr<gray8>(), grey.cols, grey.rows, byte_stride(grey.step));
        for (simd_path p : paths()) {
            image<std::int32_t> s(grey.cols + 1, grey.rows + 1), s_only(grey.cols + 1, grey.rows + 1);
            image<std::int32_t> t(grey.cols + 1, grey.rows + 1);
            image<double> q(grey.cols + 1, grey.rows + 1);
            detail::integral_sum_sqsum(v, s.view(), q.view(), p);
            detail::integral_sum(v, s_only.view(), p);
            detail::tilted_integral(v, t.view(), p);
            image<std::uint32_t> s32(grey.cols + 1, grey.rows + 1), q32(grey.cols + 1, grey.rows + 1);
            image<std::uint32_t> t32(grey.cols + 1, grey.rows + 1);
            detail::integral_sum_sqsum(v, s32.view(), q32.view(), p);
            detail::tilted_integral(v, t32.view(), p);
            long bad = 0;
            for (int y = 0; y <= grey.rows; ++y)
                for (int x = 0; x <= grey.cols; ++x)
                    bad += s(x, y) != cs.at<int>(y, x) || s_only(x, y) != cs.at<int>(y, x) ||
                           q(x, y) != cq.at<double>(y, x) || t(x, y) != ct.at<int>(y, x) ||
                           s32(x, y) != std::uint32_t(cs.at<int>(y, x)) || q32(x, y) != std::uint32_t(cq32.at<int>(y, x)) ||
                           t32(x, y) != std::uint32_t(ct.at<int>(y, x));
            INFO(file << " " << name(p));
            CHECK(bad == 0);
        }
    }
}
#else
TEST_CASE("integral paths: identical to cv::integral on real images") { vigil_test::skipped("OpenCV not installed"); }
#endif
