// Tests of vigil/core/resize.hpp: hand-computed cases, and pixel for pixel against cv::resize
// (INTER_LINEAR and INTER_LINEAR_EXACT) on random images of many sizes and on real images, for
// every kernel set (portable loops, SSE2, AVX2 where the CPU has it).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>
#include <vigil/core/image.hpp>
#include <vigil/core/resize.hpp>

#include "test_data.hpp"
#include "test_images.hpp"
#if VIGIL_HAVE_OPENCV
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#endif

using namespace vigil;

namespace {

using vigil_test::random_image;
using detail::resize_kernel;

/// Every kernel set this build and CPU run (the skips are reported once).
const std::vector<resize_kernel>& kernels() {
    static const std::vector<resize_kernel> k = [] {
        std::vector<resize_kernel> v{resize_kernel::portable};
        if (VIGIL_SIMD_X86) v.push_back(resize_kernel::sse2);
        else vigil_test::skipped("vector resize kernels not compiled in (VIGIL_NO_SIMD or not x86-64): only the portable loops are tested");
        if (VIGIL_SIMD_X86 && detail::cpu_has_avx2()) v.push_back(resize_kernel::avx2);
        else if (VIGIL_SIMD_X86) vigil_test::skipped("CPU without AVX2: the AVX2 resize kernels are not tested");
        return v;
    }();
    return k;
}

const char* name(resize_kernel k) {
    return k == resize_kernel::portable ? "portable" : k == resize_kernel::sse2 ? "sse2" : "avx2";
}

}  // namespace

TEST_CASE("resize: 2x2 to 1x1 is the rounded box average") {
    // (10 + 20 + 30 + 41 + 2) >> 2 = 103 >> 2 = 25 in both modes (exact 2:1 path).
    const gray8 px[] = {10, 20, 30, 41};
    image_view<const gray8> src(px, 2, 2);
    for (resize_kernel k : kernels()) {
        image<gray8> a(1, 1), b(1, 1);
        detail::resize_linear(src, a.view(), k);
        detail::resize_linear_exact(src, b.view(), k);
        INFO(name(k));
        CHECK(int(a(0, 0)) == 25);
        CHECK(int(b(0, 0)) == 25);
    }
}

TEST_CASE("resize: 3x1 to 2x1 by hand") {
    // scale 1.5: dx=0 -> x = 0.25 between px 0 and 1; dx=1 -> x = 1.75 between px 1 and 2.
    // EXACT: w1 = round(0.25*256) = 64, w0 = 192; h = 192*0 + 64*100 = 6400; (6400*256 + 2^15) >> 16
    //        = (1638400 + 32768) >> 16 = 25. dx=1: w1 = 192, w0 = 64: h = 64*100 + 192*200 = 44800
    //        -> (44800*256 + 32768) >> 16 = 175.
    // LINEAR: alpha = (1536, 512): 512*100 = 51200; vertical b0 = 2048, b1 = 0:
    //        ((2048 * (51200 >> 4)) >> 16 + 2) >> 2 = ((2048*3200)>>16 + 2)>>2 = (100 + 2) >> 2 = 25.
    //        dx=1: 512*100 + 1536*200 = 358400 -> (2048*22400)>>16 = 700 -> (702)>>2 = 175.
    const gray8 px[] = {0, 100, 200};
    image_view<const gray8> src(px, 3, 1);
    for (resize_kernel k : kernels()) {
        image<gray8> a(2, 1), b(2, 1);
        detail::resize_linear(src, a.view(), k);
        detail::resize_linear_exact(src, b.view(), k);
        INFO(name(k));
        CHECK(int(b(0, 0)) == 25);
        CHECK(int(b(1, 0)) == 175);
        CHECK(int(a(0, 0)) == 25);
        CHECK(int(a(1, 0)) == 175);
    }
}

TEST_CASE("resize: 2x1 to 5x1 by hand, borders replicate") {
    // scale 0.4: x = 0.4 * (dx + 0.5) - 0.5 = -0.3, 0.1, 0.5, 0.9, 1.3 for dx = 0..4.
    // EXACT: dx=0 left of the first centre -> 40; dx=4 right of the last -> 240;
    //   dx=1: w1 = round(0.1*256) = round(25.6) = 26, w0 = 230: h = 230*40 + 26*240 = 15440,
    //         vertical (one row, copied): (15440 + 128) >> 8 = 60 (15568 / 256 = 60.8);
    //   dx=2: w1 = 128: h = 128*280 = 35840 -> (35968) >> 8 = 140;
    //   dx=3: w1 = round(230.4) = 230, w0 = 26: h = 1040 + 55200 = 56240 -> 56368 >> 8 = 220.
    // LINEAR: float fx for dx=1: 0.1f -> alpha = (round(1843.2), round(204.8)) = (1843, 205):
    //   S = 1843*40 + 205*240 = 73720 + 49200 = 122920; b0 = 2048 (one source row):
    //   ((2048 * (122920 >> 4)) >> 16) = (2048 * 7682) >> 16 = 240 (15732736 / 65536 = 240.06),
    //   (240 + 2) >> 2 = 60. dx=2: alpha (1024, 1024): S = 286720, >> 4 = 17920,
    //   2048*17920 >> 16 = 560 -> 562 >> 2 = 140. dx=3: fx = float(0.9) -> (round(204.8), round(1843.2))
    //   = (205, 1843): S = 8200 + 442320 = 450520 >> 4 = 28157 -> 2048*28157 >> 16 = 879 ->
    //   881 >> 2 = 220. dx=0 -> 40 (2048*40*2048 >> 4 >> 16 = 160, 162 >> 2 = 40), dx=4 -> 240.
    const gray8 px[] = {40, 240};
    image_view<const gray8> src(px, 2, 1);
    for (resize_kernel k : kernels()) {
        image<gray8> a(5, 1), b(5, 1);
        detail::resize_linear(src, a.view(), k);
        detail::resize_linear_exact(src, b.view(), k);
        INFO(name(k));
        const int expected[] = {40, 60, 140, 220, 240};
        for (int x = 0; x < 5; ++x) {
            CHECK(int(a(x, 0)) == expected[x]);
            CHECK(int(b(x, 0)) == expected[x]);
        }
    }
}

TEST_CASE("resize: same size copies, empty views throw") {
    const auto img = random_image(7, 5, 1);
    image<gray8> out(7, 5);
    resize_linear_exact(img.view(), out.view());
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 7; ++x) REQUIRE(out(x, y) == img(x, y));
    image<gray8> none;
    CHECK_THROWS_AS(resize_linear(none.view(), out.view()), vigil::error);
    CHECK_THROWS_AS(resize_linear_exact(img.view(), none.view()), vigil::error);
    for (resize_kernel k : kernels()) {
        CHECK_THROWS_AS(detail::resize_linear(img.view(), none.view(), k), vigil::error);
        CHECK_THROWS_AS(detail::resize_linear_exact(none.view(), out.view(), k), vigil::error);
    }
    // A kernel set the build or the CPU lacks is an error when forced (only checkable there).
    if (!VIGIL_SIMD_X86) CHECK_THROWS_AS(detail::resize_linear(img.view(), out.view(), resize_kernel::sse2), vigil::error);
    if (!VIGIL_SIMD_X86 || !detail::cpu_has_avx2())
        CHECK_THROWS_AS(detail::resize_linear_exact(img.view(), out.view(), resize_kernel::avx2), vigil::error);
}

TEST_CASE("resize: the shuffle plan of the AVX2 horizontal pass picks the right pairs") {
    // Offsets of a 320 -> 267 column map (about 1.2:1): every block of 8 spans at most
    // 8 * 1.2 + 1 < 15 bytes, so all blocks but those whose 16-byte load would pass the row end
    // (base + 16 > 320) shuffle; at 3:1 a block spans about 23 bytes and every block gathers.
    for (const auto& [dw, shuffled_expected] : {std::pair{267, true}, std::pair{107, false}}) {
        detail::resize_columns c;
        const int padded = detail::resize_padded(dw);
        c.offset.assign(static_cast<std::size_t>(padded), 0);
        for (int dx = 0; dx < dw; ++dx)
            c.offset[static_cast<std::size_t>(dx)] = std::min(318, static_cast<int>(std::floor((dx + 0.5) * 320.0 / dw - 0.5)));
        c.plan(320);
        int shuffled = 0, wrong = 0;
        for (int b = 0; b < padded / 8; ++b) {
            const int base = c.block_base[static_cast<std::size_t>(b)];
            if (base < 0) continue;
            ++shuffled;
            wrong += base + 16 > 320;
            for (int j = 0; j < 8; ++j) {
                const int o = c.offset[static_cast<std::size_t>(8 * b + j)];
                wrong += base + c.block_mask[static_cast<std::size_t>(16 * b + 2 * j)] != o;
                wrong += base + c.block_mask[static_cast<std::size_t>(16 * b + 2 * j + 1)] != o + 1;
            }
        }
        INFO(dw << " columns: " << shuffled << " of " << padded / 8 << " blocks shuffled");
        CHECK(wrong == 0);
        if (shuffled_expected) CHECK(shuffled >= padded / 8 - 3);
        else CHECK(shuffled == 0);
    }
}

#if VIGIL_HAVE_OPENCV
namespace {

/// Tally of the comparisons one test case made: outputs (kernel x mode x size) and how many of
/// them were identical to cv::resize byte for byte.
struct tally {
    int compared = 0, identical = 0;
    void print(const char* what) const {
        std::printf("resize %s: %d/%d outputs identical to cv::resize\n", what, identical, compared);
    }
};

int count_differences(image_view<const gray8> ours, const cv::Mat& theirs) {
    int bad = 0;
    for (int y = 0; y < ours.height(); ++y)
        for (int x = 0; x < ours.width(); ++x) bad += ours(x, y) != theirs.at<std::uint8_t>(y, x);
    return bad;
}

/// Resizes `src` to dw x dh with cv::resize (both modes) and with every vigil kernel set; the
/// destinations are sub-views of larger images too (row padding, unaligned start).
void compare_both(image_view<const gray8> src, int dw, int dh, tally& t) {
    cv::Mat s(src.height(), src.width(), CV_8U, const_cast<gray8*>(src.data()),
              static_cast<std::size_t>(src.stride_bytes()));
    cv::Mat linear, exact;
    cv::resize(s, linear, cv::Size(dw, dh), 0, 0, cv::INTER_LINEAR);
    cv::resize(s, exact, cv::Size(dw, dh), 0, 0, cv::INTER_LINEAR_EXACT);
    for (resize_kernel k : kernels()) {
        image<gray8> a(dw, dh), b(dw + 5, dh + 1);
        const auto bv = sub(b.view(), {3, 1, dw, dh});  // padded, unaligned destination
        detail::resize_linear(src, a.view(), k);
        detail::resize_linear_exact(src, bv, k);
        const int da = count_differences(a.cview(), linear), db = count_differences(bv, exact);
        INFO(src.width() << "x" << src.height() << " (stride " << src.stride_bytes() << " bytes) -> " << dw << "x" << dh
                         << ", kernel " << name(k) << ": " << da << " / " << db << " pixels differ");
        CHECK(da == 0);
        CHECK(db == 0);
        t.compared += 2;
        t.identical += (da == 0) + (db == 0);
    }
}

void compare_both(const image<gray8>& src, int dw, int dh, tally& t) { compare_both(src.cview(), dw, dh, t); }

}  // namespace

TEST_CASE("resize: identical to cv::resize on random images, down and up") {
    tally t;
    std::mt19937 rng(7);
    for (int trial = 0; trial < 150; ++trial) {
        const int sw = 1 + static_cast<int>(rng() % 90), sh = 1 + static_cast<int>(rng() % 70);
        const int dw = 1 + static_cast<int>(rng() % 90), dh = 1 + static_cast<int>(rng() % 70);
        compare_both(random_image(sw, sh, static_cast<unsigned>(trial)), dw, dh, t);
    }
    // The exact 2:1 reduction, and the cascade pyramid's sizes for VGA at scale factor 1.1.
    compare_both(random_image(64, 48, 99), 32, 24, t);
    const auto vga = random_image(640, 480, 5);
    double factor = 1;
    for (int i = 0; i < 12; ++i, factor *= 1.1) {
        const float f = static_cast<float>(factor);
        compare_both(vga, static_cast<int>(std::lround(640 / f)), static_cast<int>(std::lround(480 / f)), t);
    }
    t.print("random sizes");
    CHECK(t.identical == t.compared);
}

TEST_CASE("resize: identical to cv::resize for narrow widths, 1-pixel rows and columns") {
    // Widths 1..17 on both sides of the 8- and 16-column vector blocks, heights 1..5.
    tally t;
    const auto img = random_image(40, 30, 11);
    for (int sw = 1; sw <= 17; ++sw)
        for (int dw = 1; dw <= 17; ++dw) {
            const auto src = sub(img.cview(), {1, 2, sw, 7});
            compare_both(src, dw, 5, t);
            compare_both(src, dw, 1, t);
        }
    for (int n : {1, 2, 3, 16, 17, 33}) {
        compare_both(sub(img.cview(), {0, 0, n, 1}), 37, 1, t);   // one row, upscaled
        compare_both(sub(img.cview(), {0, 0, n, 1}), 37, 4, t);   // one row to four
        compare_both(sub(img.cview(), {0, 0, 1, std::min(n, 30)}), 1, 23, t);  // one column
        compare_both(sub(img.cview(), {0, 0, 1, std::min(n, 30)}), 19, 9, t);
        compare_both(sub(img.cview(), {0, 0, std::min(n, 40), 30}), 1, 1, t);  // to one pixel
    }
    t.print("narrow");
    CHECK(t.identical == t.compared);
}

TEST_CASE("resize: identical to cv::resize for the usual factors, non-uniform scales and sub-views") {
    tally t;
    const auto big = random_image(333, 257, 21);
    const int sizes[][2] = {{97, 61}, {120, 90}, {320, 240}, {97, 240}, {320, 61}};
    for (const auto& [w, h] : sizes) {
        const auto src = sub(big.cview(), {5, 3, w, h});  // rows padded to 333, odd start
        for (double f : {1.1, 1.2, 1.25, 1.5, 2.0, 3.0}) {
            const int dw = std::max(1, static_cast<int>(std::lround(w / f)));
            const int dh = std::max(1, static_cast<int>(std::lround(h / f)));
            compare_both(src, dw, dh, t);                                          // down
            compare_both(src, static_cast<int>(std::lround(w * f)), static_cast<int>(std::lround(h * f)), t);  // up
            compare_both(src, dw, static_cast<int>(std::lround(h * f)), t);        // x down, y up
            compare_both(src, static_cast<int>(std::lround(w * f)), dh, t);        // x up, y down
        }
        compare_both(src, w / 2, h / 2, t);  // the 2:1 box path where w, h are even
        compare_both(src, w, h, t);          // same size: a copy
        compare_both(src, w, h / 3 + 1, t);  // rows only
        compare_both(src, w / 3 + 1, h, t);  // columns only
    }
    t.print("factors and sub-views");
    CHECK(t.identical == t.compared);
}

TEST_CASE("resize: identical to cv::resize on real photos") {
    const auto path = vigil_test::data_file("dlib_faces_landmarks");
    if (!path) return;
    std::vector<cv::Mat> greys;
    for (const auto& entry : std::filesystem::directory_iterator(*path)) {
        const auto ext = entry.path().extension();
        if (ext == ".jpg" || ext == ".png") {
            cv::Mat grey = cv::imread(entry.path().string(), cv::IMREAD_GRAYSCALE);
            if (!grey.empty()) greys.push_back(grey);
            if (greys.size() == 3) break;
        }
    }
    REQUIRE_FALSE(greys.empty());
    tally t;
    for (const cv::Mat& grey : greys) {
        image<gray8> src(grey.cols, grey.rows);
        for (int y = 0; y < grey.rows; ++y)
            for (int x = 0; x < grey.cols; ++x) src(x, y) = grey.at<std::uint8_t>(y, x);
        compare_both(src, grey.cols * 10 / 13, grey.rows * 10 / 13, t);
        compare_both(src, grey.cols * 2 / 5 + 1, grey.rows / 3, t);
        compare_both(src, grey.cols + 17, grey.rows + 3, t);
        compare_both(src, grey.cols * 2, grey.rows * 3 / 2, t);
        compare_both(sub(src.cview(), {7, 5, grey.cols - 20, grey.rows - 11}), grey.cols / 3, grey.rows / 3, t);
    }
    t.print("real photos");
    CHECK(t.identical == t.compared);
}
#else
TEST_CASE("resize: OpenCV comparison") { vigil_test::skipped("OpenCV not installed"); }
#endif
