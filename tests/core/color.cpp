// Tests of vigil/core/color.hpp: hand-computed colours, the book's HSI against an independent
// atan2 form of the same hue, and, where OpenCV is installed, value for value against
// cv::cvtColor on every one of the 2^24 RGB colours and on real images — for every SIMD path.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>
#include <vigil/core/color.hpp>
#include <vigil/core/image.hpp>

#include "test_data.hpp"
#if VIGIL_HAVE_OPENCV
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#endif

using namespace vigil;
using detail::simd_path;

namespace {

constexpr double pi = std::numbers::pi;

/// The paths this machine can run: always the portable one, AVX2 where the CPU has it.
std::vector<simd_path> paths() {
    std::vector<simd_path> p{simd_path::portable};
    if (detail::cpu_has_avx2_fma()) p.push_back(simd_path::avx2);
    else vigil_test::skipped("CPU without AVX2/FMA: only the portable colour path is tested");
    return p;
}

const char* name(simd_path p) { return p == simd_path::portable ? "portable" : "avx2"; }

/// Every 8-bit colour exactly once, 4096 x 4096. In debug builds (ASan) a 4096 x 128 subset:
/// every red and blue value with 8 green values spread over 0..255 (0, 33, 66, ..., 231).
image<rgb8> all_colours(int& rows) {
#ifdef NDEBUG
    rows = 4096;
#else
    rows = 128;
#endif
    const int step = 4096 / rows;  // green values in the subset: step * k + k % step
    image<rgb8> img(4096, rows);
    for (int y = 0; y < rows; ++y)
        for (int x = 0; x < 4096; ++x) {
            const int j = y * 4096 + x;
            const int r = j & 255, b = (j >> 8) & 255, k = j >> 16;
            const int g = step * k + k % step;
            img(x, y) = rgb8{std::uint8_t(r), std::uint8_t(g), std::uint8_t(b)};
        }
    return img;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Hand-computed values.

TEST_CASE("color: grey of primaries by hand") {
    // (9798 * 255 + 2^14) >> 15 = (2498490 + 16384) >> 15 = 2514874 >> 15 = 76 (76.75 -> floor)
    CHECK(int(to_gray(rgb8{255, 0, 0})) == 76);
    // (19235 * 255 + 16384) >> 15 = 4921309 >> 15 = 150
    CHECK(int(to_gray(rgb8{0, 255, 0})) == 150);
    // (3735 * 255 + 16384) >> 15 = 968809 >> 15 = 29
    CHECK(int(to_gray(rgb8{0, 0, 255})) == 29);
    CHECK(int(to_gray(bgr8{255, 0, 0})) == 29);  // bgr8{b, g, r}: pure blue
    // Weights sum to 2^15: a grey stays itself.
    for (int v : {0, 1, 127, 128, 254, 255})
        CHECK(int(to_gray(rgb8{std::uint8_t(v), std::uint8_t(v), std::uint8_t(v)})) == v);
    CHECK(to_gray(rgb32f{1.0f, 0.0f, 0.0f}) == Approx(0.299f));
    CHECK(to_gray(rgb32f{0.5f, 0.5f, 0.5f}) == Approx(0.5f));
}

TEST_CASE("color: to_gray and to_hsv take an owning image or a mutable view (primaries by hand)") {
    image<rgb8> img(3, 1);
    img(0, 0) = {255, 0, 0};
    img(1, 0) = {0, 255, 0};
    img(2, 0) = {0, 0, 255};
    const image<gray8> grey = to_gray(img);  // the weights worked by hand in the test above
    CHECK(int(grey(0, 0)) == 76);
    CHECK(int(grey(1, 0)) == 150);
    CHECK(int(grey(2, 0)) == 29);
    const image<hsv8> hsv = to_hsv(img.view());  // OpenCV's 8-bit hue is degrees / 2
    CHECK(int(hsv(0, 0).h) == 0);
    CHECK(int(hsv(1, 0).h) == 60);
    CHECK(int(hsv(2, 0).h) == 120);
}

TEST_CASE("color: 8-bit HSV of primaries and a few colours by hand") {
    // OpenCV's 8-bit hue is degrees / 2.
    CHECK(to_hsv(rgb8{255, 0, 0}) == hsv8{0, 255, 255});
    CHECK(to_hsv(rgb8{0, 255, 0}) == hsv8{60, 255, 255});
    CHECK(to_hsv(rgb8{0, 0, 255}) == hsv8{120, 255, 255});
    CHECK(to_hsv(bgr8{255, 0, 0}) == hsv8{120, 255, 255});  // blue in B, G, R order
    CHECK(to_hsv(rgb8{255, 255, 0}) == hsv8{30, 255, 255});
    CHECK(to_hsv(rgb8{255, 0, 255}) == hsv8{150, 255, 255});
    // Grey, black and white: hue and saturation 0.
    CHECK(to_hsv(rgb8{128, 128, 128}) == hsv8{0, 0, 128});
    CHECK(to_hsv(rgb8{0, 0, 0}) == hsv8{0, 0, 0});
    CHECK(to_hsv(rgb8{255, 255, 255}) == hsv8{0, 0, 255});
    // Orange (255, 128, 0): diff = 255, sdiv[255] = round(1044480 / 255) = 4096, s = 255;
    // red is max: (g - b) * hdiv[255] = 128 * round(122880 / 255 = 481.88) = 128 * 482 = 61696,
    // (61696 + 2048) >> 12 = 63744 >> 12 = 15 (15.06 exactly: 30 * 128 / 255).
    CHECK(to_hsv(rgb8{255, 128, 0}) == hsv8{15, 255, 255});
    // (100, 50, 200): v = 200, diff = 150, s = (150 * round(1044480/200 = 5222.4) + 2048) >> 12
    //   = (150 * 5222 + 2048) >> 12 = 785348 >> 12 = 191 (191.25 exactly);
    // blue is max: r - g + 4 diff = 50 + 600 = 650; hdiv[150] = round(819.2) = 819;
    //   (650 * 819 + 2048) >> 12 = 534398 >> 12 = 130 (exact hue 260 degrees / 2 = 130).
    CHECK(to_hsv(rgb8{100, 50, 200}) == hsv8{130, 191, 200});
    // A negative hue wraps: (200, 50, 100): red max, g - b = -50, diff = 150:
    //   (-50 * 819 + 2048) >> 12 = -38902 >> 12 = -10 (floor of -9.5), + 180 = 170.
    CHECK(to_hsv(rgb8{200, 50, 100}) == hsv8{170, 191, 200});
}

TEST_CASE("color: OpenCV's reciprocal tables, and no quotient is half-way") {
    // OpenCV: sdiv[i] = cvRound((255 << 12) / (1. * i)), hdiv[i] = cvRound((180 << 12) / (6. * i)).
    CHECK(detail::hsv_table.sdiv[0] == 0);
    CHECK(detail::hsv_table.hdiv[0] == 0);
    for (int i = 1; i < 256; ++i) {
        const double s = (255 << 12) / (1.0 * i), h = (180 << 12) / (6.0 * i);
        INFO(i);
        CHECK(detail::hsv_table.sdiv[std::size_t(i)] == std::lrint(s));
        CHECK(detail::hsv_table.hdiv[std::size_t(i)] == std::lrint(h));
        CHECK(std::fabs(s - std::floor(s) - 0.5) > 1e-9);
        CHECK(std::fabs(h - std::floor(h) - 0.5) > 1e-9);
    }
}

TEST_CASE("color: float HSV by hand") {
    const auto red = to_hsv(rgb32f{1, 0, 0});
    CHECK(red.h == Approx(0.0f));
    CHECK(red.s == Approx(1.0f));
    CHECK(red.v == 1.0f);
    CHECK(to_hsv(rgb32f{0, 1, 0}).h == Approx(120.0f));
    CHECK(to_hsv(rgb32f{0, 0, 1}).h == Approx(240.0f));
    CHECK(to_hsv(bgr32f{1, 0, 0}).h == Approx(240.0f));
    // (1, 0, 0.5): red max, h = (0 - 0.5) * 60 / 1 + 360 = 330.
    CHECK(to_hsv(rgb32f{1, 0, 0.5f}).h == Approx(330.0f));
    // (0.2, 0.4, 0.4): green ties blue, green wins (OpenCV's order): h = (0.4 - 0.2) * 60 / 0.2 + 120 = 180;
    // s = 0.2 / 0.4 = 0.5.
    const auto c = to_hsv(rgb32f{0.2f, 0.4f, 0.4f});
    CHECK(c.h == Approx(180.0f));
    CHECK(c.s == Approx(0.5f));
    const auto grey = to_hsv(rgb32f{0.3f, 0.3f, 0.3f});
    CHECK(grey.h == 0.0f);
    CHECK(grey.s == 0.0f);
    // A NaN channel gives a NaN hue (documented; no exception in a per-pixel function).
    const float nan = std::numeric_limits<float>::quiet_NaN();
    CHECK(std::isnan(to_hsv(rgb32f{nan, 0.5f, 0.2f}).h));
    CHECK(std::isnan(to_hsv(rgb32f{0.5f, nan, 0.2f}).h));
    CHECK(std::isnan(to_hsv(rgb32f{0.5f, 0.2f, nan}).h));
}

// ---------------------------------------------------------------------------------------------
// The book's HSI (Eq. 3.7-3.10).

TEST_CASE("color: book HSI of primaries and secondaries by hand") {
    // Red (255, 0, 0): I = 85, S = 1 - 0 = 1, cos = (255 + 255) / (2 sqrt(255^2)) = 1, theta = 0.
    auto p = to_hsi(rgb8{255, 0, 0});
    CHECK(p.h == Approx(0.0).margin(1e-6));
    CHECK(p.s == Approx(1.0));
    CHECK(p.i == Approx(85.0));
    // Green (0, 255, 0): cos = (-255 + 0) / (2 * 255) = -1/2, theta = 2 pi / 3, B <= G.
    p = to_hsi(rgb8{0, 255, 0});
    CHECK(p.h == Approx(2 * pi / 3));
    CHECK(p.s == Approx(1.0));
    // Blue (0, 0, 255): cos = (0 - 255) / (2 sqrt(0 + 255^2)) = -1/2, B > G: 2 pi - 2 pi / 3.
    p = to_hsi(rgb8{0, 0, 255});
    CHECK(p.h == Approx(4 * pi / 3));
    CHECK(to_hsi(bgr8{255, 0, 0}).h == Approx(4 * pi / 3));
    // Yellow (255, 255, 0): cos = (0 + 255) / (2 * 255) = 1/2 -> pi / 3; I = 170.
    p = to_hsi(rgb8{255, 255, 0});
    CHECK(p.h == Approx(pi / 3));
    CHECK(p.i == Approx(170.0));
    // Cyan (0, 255, 255): cos = -510 / 510 = -1 -> pi. Magenta (255, 0, 255): 1/2, B > G -> 5 pi / 3.
    CHECK(to_hsi(rgb8{0, 255, 255}).h == Approx(pi));
    CHECK(to_hsi(rgb8{255, 0, 255}).h == Approx(5 * pi / 3));
    // (200, 100, 50): I = 350 / 3; S = 1 - 150 / 350 = 4/7;
    // cos = 250 / (2 sqrt(100^2 + 150 * 50)) = 250 / (2 sqrt(17500)) = 0.9449112,
    // theta = acos(0.9449112) = 0.3334731 rad.
    p = to_hsi(rgb8{200, 100, 50});
    CHECK(p.i == Approx(350.0 / 3));
    CHECK(p.s == Approx(4.0 / 7));
    CHECK(p.h == Approx(0.3334731).epsilon(1e-6));
    // book_hsv is the same function.
    CHECK(book_hsv(rgb8{200, 100, 50}) == p);
}

TEST_CASE("color: book HSI of grey and black (documented conventions)") {
    for (int v : {0, 1, 100, 255}) {
        const auto p = to_hsi(rgb8{std::uint8_t(v), std::uint8_t(v), std::uint8_t(v)});
        INFO(v);
        CHECK(p.h == 0.0f);  // undefined hue -> 0
        CHECK(p.s == 0.0f);  // 1 - 3v / 3v = 0; black (0 / 0) -> 0 as well
        CHECK(p.i == Approx(v));
    }
    const float nan = std::numeric_limits<float>::quiet_NaN();
    CHECK(std::isnan(to_hsi(rgb32f{nan, 0.0f, 0.0f}).h));
}

TEST_CASE("color: book HSI hue equals the atan2 form of the same angle on random colours") {
    // Independent truth: the HSI hue is the angle of the chromaticity vector,
    // atan2(sqrt(3) (G - B), 2R - G - B) (Gonzalez & Woods), mapped to [0, 2 pi).
    std::mt19937 rng(11);
    for (int k = 0; k < 20000; ++k) {
        const rgb8 c{std::uint8_t(rng() & 255), std::uint8_t(rng() & 255), std::uint8_t(rng() & 255)};
        if (c.r == c.g && c.g == c.b) continue;
        double expected = std::atan2(std::sqrt(3.0) * (c.g - c.b), 2.0 * c.r - c.g - c.b);
        if (expected < 0) expected += 2 * pi;
        const auto p = to_hsi(c);
        INFO(c);
        // Where the angle is ~2 pi a float may round to the other end of the circle.
        const double d = std::fabs(p.h - expected);
        REQUIRE(std::min(d, 2 * pi - d) < 2e-6);
        REQUIRE(p.h >= 0.0f);
        REQUIRE(p.h < float(2 * pi));
        const double total = double(c.r) + c.g + c.b;
        REQUIRE(p.s == Approx(1.0 - 3.0 * std::min({c.r, c.g, c.b}) / total).margin(1e-6));
    }
}

TEST_CASE("color: image conversions, views and bad input") {
    image<rgb8> img(5, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) img(x, y) = rgb8{std::uint8_t(40 * x), std::uint8_t(80 * y), std::uint8_t(10)};
    image<hsv8> hsv(5, 3);
    to_hsv(img.cview(), hsv.view());
    image<hsi32f> hsi(5, 3);
    to_hsi(img.cview(), hsi.view());
    image<gray8> grey(5, 3);
    to_gray(img.cview(), grey.view());
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            CHECK(hsv(x, y) == to_hsv(img(x, y)));
            CHECK(hsi(x, y) == to_hsi(img(x, y)));
            CHECK(grey(x, y) == to_gray(img(x, y)));
        }
    // The owning forms.
    const auto g2 = to_gray(img.cview());
    CHECK(g2(4, 2) == grey(4, 2));
    // Sizes must match.
    image<hsv8> wrong(4, 3);
    CHECK_THROWS_WITH(to_hsv(img.cview(), wrong.view()), Catch::Contains("sizes differ, 5x3 and 4x3"));
    image<gray8> wrong_grey(5, 4);
    CHECK_THROWS_AS(to_gray(img.cview(), wrong_grey.view()), vigil::error);
    image<hsi32f> wrong_hsi(1, 1);
    CHECK_THROWS_AS(to_hsi(img.cview(), wrong_hsi.view()), vigil::error);
    // Empty converts to empty: nothing to do, no exception.
    CHECK_NOTHROW(to_hsv(image_view<const rgb8>(), image_view<hsv8>()));
    CHECK_NOTHROW(to_gray(image_view<const bgr8>(), image_view<gray8>()));
}

TEST_CASE("color: the SIMD paths equal the portable path on every colour, in every layout") {
    int rows = 0;
    const auto all = all_colours(rows);
    const image_view<const bgr8> as_bgr(reinterpret_cast<const bgr8*>(all.data()), all.width(), all.height());
    image<hsv8> ref(4096, rows), out(4096, rows);
    image<gray8> gref(4096, rows), gout(4096, rows);
    for (simd_path p : paths()) {
        if (p == simd_path::portable) continue;
        INFO(name(p));
        for (int order = 0; order < 2; ++order) {
            if (order == 0) {
                detail::to_hsv8(all.cview(), ref.view(), simd_path::portable);
                detail::to_hsv8(all.cview(), out.view(), p);
                detail::to_gray8(all.cview(), gref.view(), simd_path::portable);
                detail::to_gray8(all.cview(), gout.view(), p);
            } else {
                detail::to_hsv8(as_bgr, ref.view(), simd_path::portable);
                detail::to_hsv8(as_bgr, out.view(), p);
                detail::to_gray8(as_bgr, gref.view(), simd_path::portable);
                detail::to_gray8(as_bgr, gout.view(), p);
            }
            long bad = 0, bad_grey = 0;
            for (int y = 0; y < rows; ++y) {
                const hsv8 *a = ref.cview().row_ptr(y), *b = out.cview().row_ptr(y);
                const gray8 *ga = gref.cview().row_ptr(y), *gb = gout.cview().row_ptr(y);
                for (int x = 0; x < 4096; ++x) bad += !(a[x] == b[x]), bad_grey += ga[x] != gb[x];
            }
            INFO("order " << order);
            CHECK(bad == 0);
            CHECK(bad_grey == 0);
        }
    }
    // Strided views with widths that leave every tail length 0..31 after the 32-pixel blocks.
    for (simd_path p : paths())
        for (int w = 1; w <= 70; w += 3) {
            const auto part = sub(all.cview(), {7, 3, w, 5});
            image<hsv8> a(w, 5);
            image<gray8> ga(w, 5);
            detail::to_hsv8(part, a.view(), p);
            detail::to_gray8(part, ga.view(), p);
            long bad = 0;
            for (int y = 0; y < 5; ++y)
                for (int x = 0; x < w; ++x) bad += !(a(x, y) == to_hsv(part(x, y))) || ga(x, y) != to_gray(part(x, y));
            INFO(name(p) << " width " << w);
            REQUIRE(bad == 0);
        }
}

#if VIGIL_HAVE_OPENCV

namespace {
template <class P>
cv::Mat mat_of(const image<P>& img, int type) {
    return cv::Mat(img.height(), img.width(), type, const_cast<P*>(img.data()), std::size_t(img.stride_bytes()));
}
}  // namespace

TEST_CASE("color: 8-bit HSV and grey identical to cv::cvtColor on every RGB colour") {
    int rows = 0;
    const auto all = all_colours(rows);
    const cv::Mat src = mat_of(all, CV_8UC3);
    const image_view<const bgr8> as_bgr(reinterpret_cast<const bgr8*>(all.data()), all.width(), all.height());
    for (int order = 0; order < 2; ++order) {
        cv::Mat cv_hsv, cv_grey;
        cv::cvtColor(src, cv_hsv, order == 0 ? cv::COLOR_RGB2HSV : cv::COLOR_BGR2HSV);
        cv::cvtColor(src, cv_grey, order == 0 ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
        for (simd_path p : paths()) {
            image<hsv8> hsv(4096, rows);
            image<gray8> grey(4096, rows);
            if (order == 0) {
                detail::to_hsv8(all.cview(), hsv.view(), p);
                detail::to_gray8(all.cview(), grey.view(), p);
            } else {
                detail::to_hsv8(as_bgr, hsv.view(), p);
                detail::to_gray8(as_bgr, grey.view(), p);
            }
            long bad = 0, bad_grey = 0;
            for (int y = 0; y < rows; ++y) {
                const auto* c = cv_hsv.ptr<std::uint8_t>(y);
                const auto* g = cv_grey.ptr<std::uint8_t>(y);
                const hsv8* o = hsv.cview().row_ptr(y);
                const gray8* og = grey.cview().row_ptr(y);
                for (int x = 0; x < 4096; ++x) {
                    bad += o[x].h != c[3 * x] || o[x].s != c[3 * x + 1] || o[x].v != c[3 * x + 2];
                    bad_grey += og[x] != g[x];
                }
            }
            INFO(name(p) << (order == 0 ? " RGB" : " BGR") << ", " << 4096L * rows << " colours");
            CHECK(bad == 0);
            CHECK(bad_grey == 0);
        }
    }
}

TEST_CASE("color: identical to cv::cvtColor on real images (8-bit), close on float") {
#ifdef NDEBUG
    const auto files = {"udacity_highway_rear/test1.jpg", "udacity_highway_rear/test4.jpg",
                        "kitti_object_sample/image_2/000000.png", "kitti_object_sample/image_2/000003.png",
                        "dlib_dashcam_cars/mmod_cars_test_image.jpg"};
#else
    const auto files = {"kitti_object_sample/image_2/000000.png"};  // one frame in debug/ASan builds
#endif
    for (const char* file : files) {
        const auto path = vigil_test::data_file(file);
        if (!path) continue;
        const cv::Mat bgr = cv::imread(path->string(), cv::IMREAD_COLOR);
        REQUIRE(!bgr.empty());
        // An odd-sized, strided window: rows are not contiguous and tails are non-trivial.
        const cv::Mat roi = bgr(cv::Rect(3, 1, bgr.cols - 8, bgr.rows - 3));
        const image_view<const bgr8> view(roi.ptr<bgr8>(), roi.cols, roi.rows, byte_stride(roi.step));
        cv::Mat rgb_m;
        cv::cvtColor(roi, rgb_m, cv::COLOR_BGR2RGB);
        const image_view<const rgb8> rgb(rgb_m.ptr<rgb8>(), rgb_m.cols, rgb_m.rows, byte_stride(rgb_m.step));
        cv::Mat cv_hsv, cv_grey;
        cv::cvtColor(roi, cv_hsv, cv::COLOR_BGR2HSV);
        cv::cvtColor(roi, cv_grey, cv::COLOR_BGR2GRAY);
        for (simd_path p : paths()) {
            image<hsv8> from_bgr(roi.cols, roi.rows), from_rgb(roi.cols, roi.rows);
            image<gray8> grey(roi.cols, roi.rows);
            detail::to_hsv8(view, from_bgr.view(), p);
            detail::to_hsv8(rgb, from_rgb.view(), p);
            detail::to_gray8(view, grey.view(), p);
            long bad = 0;
            for (int y = 0; y < roi.rows; ++y)
                for (int x = 0; x < roi.cols; ++x) {
                    const auto c = cv_hsv.at<cv::Vec3b>(y, x);
                    const hsv8 o = from_bgr(x, y);
                    bad += o.h != c[0] || o.s != c[1] || o.v != c[2] || !(from_rgb(x, y) == o) ||
                           grey(x, y) != cv_grey.at<std::uint8_t>(y, x);
                }
            INFO(file << " " << name(p));
            CHECK(bad == 0);
        }
        // Float (0..1, OpenCV's 32F convention): equal to float rounding. OpenCV's vector code
        // fuses multiply-adds, so allow a few ulps of 360 degrees and of 1.
        cv::Mat f;
        roi.convertTo(f, CV_32FC3, 1.0 / 255);
        cv::Mat cv_fhsv, cv_fgrey;
        cv::cvtColor(f, cv_fhsv, cv::COLOR_BGR2HSV);
        cv::cvtColor(f, cv_fgrey, cv::COLOR_BGR2GRAY);
        const image_view<const bgr32f> fv(f.ptr<bgr32f>(), f.cols, f.rows, byte_stride(f.step));
        image<hsv32f> fh(f.cols, f.rows);
        image<gray32f> fg(f.cols, f.rows);
        to_hsv(fv, fh.view());
        to_gray(fv, fg.view());
        double worst_h = 0, worst_s = 0, worst_v = 0, worst_g = 0;
        for (int y = 0; y < f.rows; ++y)
            for (int x = 0; x < f.cols; ++x) {
                const auto c = cv_fhsv.at<cv::Vec3f>(y, x);
                double dh = std::fabs(fh(x, y).h - c[0]);
                dh = std::min(dh, 360.0 - dh);  // 359.99997 vs 0 is the same hue
                worst_h = std::max(worst_h, dh);
                worst_s = std::max(worst_s, double(std::fabs(fh(x, y).s - c[1])));
                worst_v = std::max(worst_v, double(std::fabs(fh(x, y).v - c[2])));
                worst_g = std::max(worst_g, double(std::fabs(fg(x, y) - cv_fgrey.at<float>(y, x))));
            }
        INFO(file << ": worst |dh| " << worst_h << " |ds| " << worst_s << " |dv| " << worst_v << " |dgrey| " << worst_g);
        CHECK(worst_h < 1e-4);
        CHECK(worst_s < 1e-6);
        CHECK(worst_v == 0.0);
        CHECK(worst_g < 1e-6);
    }
}

#else
TEST_CASE("color: identical to cv::cvtColor") { vigil_test::skipped("OpenCV not installed"); }
#endif
