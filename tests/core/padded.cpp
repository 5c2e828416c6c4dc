// Byte strides: every kernel of core/ that takes a view, on padded interleaved buffers (rows padded
// as cameras and cv::Mat hand them out, the padding poisoned) against the same kernel on a
// contiguous copy, on every SIMD path; and, where OpenCV is installed, cv::cvtColor and
// cv::integral on a cv::Mat with the same padded step.
#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>
#include <vigil/core/color.hpp>
#include <vigil/core/draw.hpp>
#include <vigil/core/image.hpp>
#include <vigil/core/integral.hpp>
#include <vigil/core/resize.hpp>
#include <vigil/core/statistics.hpp>

#include "padded_buffer.hpp"
#include "test_data.hpp"
#if VIGIL_HAVE_OPENCV
#include <opencv2/imgproc.hpp>
#endif

using namespace vigil;
using detail::simd_path;
using vigil_test::check_padded;
using vigil_test::check_same_output;
using vigil_test::padded_copy;
using vigil_test::poisoned_buffer;
using vigil_test::random_buffer;
using vigil_test::random_byte;

namespace {

// Sizes whose rows cannot be contiguous-by-accident: rgb8 101 wide has 303-byte rows padded to
// 304 (not a whole number of pixels), gray8 37 wide 37-byte rows padded to 40.
constexpr int colour_width = 101, grey_width = 37, rows = 9;

std::vector<simd_path> paths() {
    std::vector<simd_path> p{simd_path::portable};
    if (detail::cpu_has_avx2()) p.push_back(simd_path::avx2);
    if (detail::cpu_has_avx512()) p.push_back(simd_path::avx512);
    return p;
}

template <class P>
poisoned_buffer<P> random_colour8(int w, int h, unsigned seed) {
    return random_buffer<P>(w, h, seed, [](std::mt19937& r) { return P{random_byte(r), random_byte(r), random_byte(r)}; });
}
template <class P>
poisoned_buffer<P> random_colour32f(int w, int h, unsigned seed) {
    return random_buffer<P>(w, h, seed, [](std::mt19937& r) {
        std::uniform_real_distribution<float> d(0.f, 1.f);
        const float a = d(r), b = d(r), c = d(r);
        return P{a, b, c};
    });
}
poisoned_buffer<gray8> random_grey(int w, int h, unsigned seed) { return random_buffer<gray8>(w, h, seed, random_byte); }

}  // namespace

TEST_CASE("padded rows: image(view) and image(w, h, row_alignment) copy pixels, not padding", "[padded]") {
    const auto src = random_colour8<rgb8>(colour_width, rows, 1);
    const auto padded = padded_copy(src.cview());
    const image<rgb8> owned(padded.cview());
    CHECK(vigil_test::same_pixels(owned.cview(), src.cview()));
    image<rgb8> aligned(colour_width, rows, row_alignment(4));
    copy(padded.cview(), aligned.view());
    CHECK(vigil_test::same_pixels(aligned.cview(), src.cview()));
}

TEST_CASE("padded rows: to_gray, 8-bit on every SIMD path, and float", "[padded]") {
    const auto rgb = random_colour8<rgb8>(colour_width, rows, 2);
    const auto bgr = random_colour8<bgr8>(colour_width, rows, 3);
    for (simd_path p : paths()) {
        INFO("path " << int(p));
        check_padded<gray8>(rgb.cview(), colour_width, rows, [p](auto in, auto out) { detail::to_gray8(in, out, p); });
        check_padded<gray8>(bgr.cview(), colour_width, rows, [p](auto in, auto out) { detail::to_gray8(in, out, p); });
    }
    const auto run = [](auto in, auto out) { to_gray(in, out); };
    check_padded<gray32f>(random_colour32f<rgb32f>(colour_width, rows, 4).cview(), colour_width, rows, run);
    check_padded<gray32f>(random_colour32f<bgr32f>(colour_width, rows, 5).cview(), colour_width, rows, run);
    // The owning form.
    const auto padded = padded_copy(rgb.cview());
    const image<gray8> owned = to_gray(padded.cview());
    image<gray8> expected(colour_width, rows);
    to_gray(rgb.cview(), expected.view());
    CHECK(vigil_test::same_pixels(owned.cview(), expected.cview()));
}

TEST_CASE("padded rows: to_hsv, 8-bit on every SIMD path, and float", "[padded]") {
    const auto rgb = random_colour8<rgb8>(colour_width, rows, 6);
    const auto bgr = random_colour8<bgr8>(colour_width, rows, 7);
    for (simd_path p : paths()) {
        INFO("path " << int(p));
        check_padded<hsv8>(rgb.cview(), colour_width, rows, [p](auto in, auto out) { detail::to_hsv8(in, out, p); });
        check_padded<hsv8>(bgr.cview(), colour_width, rows, [p](auto in, auto out) { detail::to_hsv8(in, out, p); });
    }
    const auto run = [](auto in, auto out) { to_hsv(in, out); };
    check_padded<hsv32f>(random_colour32f<rgb32f>(colour_width, rows, 8).cview(), colour_width, rows, run);
    check_padded<hsv32f>(random_colour32f<bgr32f>(colour_width, rows, 9).cview(), colour_width, rows, run);
    const auto padded = padded_copy(bgr.cview());
    const image<hsv8> owned = to_hsv(padded.cview());
    image<hsv8> expected(colour_width, rows);
    to_hsv(bgr.cview(), expected.view());
    CHECK(vigil_test::same_pixels(owned.cview(), expected.cview()));
}

TEST_CASE("padded rows: to_hsi and book_hsv", "[padded]") {
    const auto run = [](auto in, auto out) { to_hsi(in, out); };
    check_padded<hsi32f>(random_colour8<rgb8>(colour_width, rows, 10).cview(), colour_width, rows, run);
    check_padded<hsi32f>(random_colour8<bgr8>(colour_width, rows, 11).cview(), colour_width, rows, run);
    check_padded<hsi32f>(random_colour32f<rgb32f>(colour_width, rows, 12).cview(), colour_width, rows, run);
    check_padded<hsi32f>(random_colour32f<bgr32f>(colour_width, rows, 13).cview(), colour_width, rows, run);
    check_padded<hsi32f>(random_colour8<rgb8>(colour_width, rows, 14).cview(), colour_width, rows,
                         [](auto in, auto out) { book_hsv(in, out); });
}

TEST_CASE("padded rows: integral (sum, squared sum, tilted) on every SIMD path", "[padded]") {
    for (int w : {grey_width, colour_width}) {
        const auto src = random_grey(w, rows, 15);
        for (simd_path p : paths()) {
            INFO("width " << w << ", path " << int(p));
            check_padded<std::int32_t>(src.cview(), w + 1, rows + 1,
                                       [p](auto in, auto out) { detail::integral_sum(in, out, p); });
            check_padded<std::int32_t>(src.cview(), w + 1, rows + 1,
                                       [p](auto in, auto out) { detail::tilted_integral(in, out, p); });
            // Two outputs at once: both padded against both contiguous.
            const auto padded = padded_copy(src.cview());
            auto sum = poisoned_buffer<std::int32_t>::padded(w + 1, rows + 1);
            auto sq = poisoned_buffer<double>::padded(w + 1, rows + 1);
            auto sum_c = poisoned_buffer<std::int32_t>::contiguous(w + 1, rows + 1);
            auto sq_c = poisoned_buffer<double>::contiguous(w + 1, rows + 1);
            detail::integral_sum_sqsum(padded.cview(), sum.view(), sq.view(), p);
            detail::integral_sum_sqsum(src.cview(), sum_c.view(), sq_c.view(), p);
            check_same_output(sum, sum_c);
            check_same_output(sq, sq_c);
        }
        // Other accumulators and sources take the portable loops: int16 source, int64 and float sums.
        const auto wide = random_buffer<std::int16_t>(w, rows, 16, [](std::mt19937& r) {
            return static_cast<std::int16_t>(static_cast<int>(r() % 65536) - 32768);
        });
        check_padded<std::int64_t>(wide.cview(), w + 1, rows + 1, [](auto in, auto out) { integral(in, out); });
        check_padded<float>(src.cview(), w + 1, rows + 1, [](auto in, auto out) { integral(in, out); });
    }
}

TEST_CASE("padded rows: rect_sum, tilted_rect_sum and integral_image read padded integrals", "[padded]") {
    const auto src = random_grey(grey_width, rows, 17);
    const int w = grey_width + 1, h = rows + 1;
    auto sum = poisoned_buffer<std::int32_t>::padded(w, h), tilted = poisoned_buffer<std::int32_t>::padded(w, h);
    auto sum_c = poisoned_buffer<std::int32_t>::contiguous(w, h), tilted_c = poisoned_buffer<std::int32_t>::contiguous(w, h);
    integral(src.cview(), sum.view());
    tilted_integral(src.cview(), tilted.view());
    integral(src.cview(), sum_c.view());
    tilted_integral(src.cview(), tilted_c.view());
    const integral_image<> from_padded(padded_copy(src.cview()).cview());
    long bad = 0, compared = 0;
    for (int y = 0; y < rows; ++y)
        for (int x = 0; x < grey_width; ++x)
            for (int rh = 1; y + rh <= rows; rh += 3)
                for (int rw = 1; x + rw <= grey_width; rw += 4) {
                    const rect<int> r{x, y, rw, rh};
                    long direct = 0;  // the definition, Eq. 3.4
                    for (int v = y; v < y + rh; ++v)
                        for (int u = x; u < x + rw; ++u) direct += src.cview()(u, v);
                    bad += rect_sum(sum.cview(), r) != direct || from_padded.sum(r) != direct;
                    // A tilted rectangle that fits: top corner (x, y), extents rw down-right and rh down-left.
                    const rect<int> t{x, y, rw % 5, rh % 4};
                    if (t.x - t.height >= 0 && t.x + t.width < w && t.y + t.width + t.height < h)
                        bad += tilted_rect_sum(tilted.cview(), t) != tilted_rect_sum(tilted_c.cview(), t);
                    ++compared;
                }
    INFO(compared << " rectangles");
    CHECK(bad == 0);
}

TEST_CASE("padded rows: resize_linear and resize_linear_exact on every kernel set", "[padded]") {
    using detail::resize_kernel;
    std::vector<resize_kernel> kernels{resize_kernel::portable};
    if (VIGIL_SIMD_X86) kernels.push_back(resize_kernel::sse2);
    if (VIGIL_SIMD_X86 && detail::cpu_has_avx2()) kernels.push_back(resize_kernel::avx2);
    const auto src = random_grey(colour_width, 40, 18);
    // Down, the exact 2:1 box path, the same-size copy, and up.
    for (const extent<int> to : {extent<int>{grey_width, 17}, extent<int>{50, 20}, extent<int>{101, 40}, extent<int>{150, 61}})
        for (resize_kernel k : kernels) {
            INFO(to.width << "x" << to.height << ", kernel " << int(k));
            check_padded<gray8>(src.cview(), to.width, to.height, [k](auto in, auto out) { detail::resize_linear(in, out, k); });
            check_padded<gray8>(src.cview(), to.width, to.height,
                                [k](auto in, auto out) { detail::resize_linear_exact(in, out, k); });
        }
}

TEST_CASE("padded rows: histogram and mode", "[padded]") {
    const auto src = random_grey(grey_width, rows, 19);
    const auto padded = padded_copy(src.cview());
    CHECK(histogram(padded.cview()) == histogram(src.cview()));
    CHECK(histogram(padded.cview(), {3, 2, 20, 5}) == histogram(src.cview(), {3, 2, 20, 5}));
    CHECK(mode(padded.cview()) == mode(src.cview()));
}

TEST_CASE("padded rows: statistics, mean, variance, standard_deviation", "[padded]") {
    const auto grey = random_grey(grey_width, rows, 20);
    const auto flt = random_buffer<float>(grey_width, rows, 21, [](std::mt19937& r) { return std::uniform_real_distribution<float>(-5.f, 5.f)(r); });
    const auto i16 = random_buffer<std::int16_t>(grey_width, rows, 22, [](std::mt19937& r) { return static_cast<std::int16_t>(r() % 2001); });
    const auto same = [](const auto& contiguous) {
        const auto padded = padded_copy(contiguous.cview());
        const mean_variance a = statistics(padded.cview()), b = statistics(contiguous.cview());
        CHECK(a.mean == b.mean);  // same pixels, same order: the same doubles
        CHECK(a.variance == b.variance);
        CHECK(mean(padded.cview()) == b.mean);
        CHECK(variance(padded.cview()) == b.variance);
        CHECK(standard_deviation(padded.cview()) == b.standard_deviation());
        CHECK(statistics(padded.cview(), {5, 1, 11, 7}).variance == statistics(contiguous.cview(), {5, 1, 11, 7}).variance);
    };
    same(grey);
    same(flt);
    same(i16);
}

TEST_CASE("padded rows: hybrid_intensity (Eq. 5.1)", "[padded]") {
    const auto src = random_grey(grey_width, rows, 23);
    const auto padded = padded_copy(src.cview());
    CHECK(hybrid_intensity(padded.cview()) == hybrid_intensity(src.cview()));
    const rect<int> cheek{1, 1, 10, 4}, forehead{20, 3, 15, 6};
    CHECK(hybrid_intensity(padded.cview(), cheek, forehead) == hybrid_intensity(src.cview(), cheek, forehead));
}

TEST_CASE("padded rows: plot, fill_rect, draw_rect, draw_line, draw_text, draw_label stay inside the pixels", "[padded]") {
    // Shapes that cross every edge: clipping must stop at the row's last pixel, not at the stride.
    const auto scene = [](auto in, auto out) {
        using P = std::remove_cv_t<typename decltype(out)::element_type>;
        const P ink = in(0, 0), paper = in(1, 0);
        copy(in, out);
        plot(out, out.width() - 1, 0, ink);
        plot(out, out.width(), 1, ink);  // outside: nothing
        fill_rect(out, {out.width() - 3, -2, 10, 4}, ink);
        draw_rect(out, {-1, 2, out.width() + 2, 5}, paper, 2);
        draw_line(out, {-4, 0}, {out.width() + 4, out.height() - 1}, ink);
        draw_text(out, {out.width() - 8, 1}, "42", paper);
        draw_label(out, {out.width() - 12, out.height() - 6}, "A", ink, paper);
    };
    check_padded<rgb8>(random_colour8<rgb8>(colour_width, rows, 24).cview(), colour_width, rows, scene);
    check_padded<gray8>(random_grey(grey_width, rows, 25).cview(), grey_width, rows, scene);
    check_padded<float>(random_buffer<float>(grey_width, rows, 26, [](std::mt19937& r) { return float(r() % 100); }).cview(),
                        grey_width, rows, scene);
}

#if VIGIL_HAVE_OPENCV
TEST_CASE("padded rows: to_hsv and to_gray equal cv::cvtColor on a cv::Mat with a 304-byte step", "[padded]") {
    const auto src = random_colour8<rgb8>(colour_width, rows, 27);
    const auto padded = padded_copy(src.cview());
    const image_view<const rgb8> in = padded.cview();
    REQUIRE(in.stride_bytes() == 304);
    const cv::Mat mat(rows, colour_width, CV_8UC3, const_cast<rgb8*>(in.data()), static_cast<std::size_t>(in.stride_bytes()));
    cv::Mat cv_hsv, cv_grey;
    cv::cvtColor(mat, cv_hsv, cv::COLOR_RGB2HSV);
    cv::cvtColor(mat, cv_grey, cv::COLOR_RGB2GRAY);
    for (simd_path p : paths()) {
        auto hsv = poisoned_buffer<hsv8>::padded(colour_width, rows);
        auto grey = poisoned_buffer<gray8>::padded(colour_width, rows);
        detail::to_hsv8(in, hsv.view(), p);
        detail::to_gray8(in, grey.view(), p);
        long bad = 0;
        for (int y = 0; y < rows; ++y)
            for (int x = 0; x < colour_width; ++x) {
                const auto c = cv_hsv.at<cv::Vec3b>(y, x);
                const hsv8 o = hsv.cview()(x, y);
                bad += o.h != c[0] || o.s != c[1] || o.v != c[2] || grey.cview()(x, y) != cv_grey.at<std::uint8_t>(y, x);
            }
        INFO("path " << int(p));
        CHECK(bad == 0);
        CHECK(hsv.padding_intact());
        CHECK(grey.padding_intact());
    }
}

TEST_CASE("padded rows: integral equals cv::integral on a cv::Mat with a 40-byte step", "[padded]") {
    const auto src = random_grey(grey_width, rows, 28);
    const auto padded = padded_copy(src.cview());
    const image_view<const gray8> in = padded.cview();
    REQUIRE(in.stride_bytes() == 40);
    const cv::Mat mat(rows, grey_width, CV_8U, const_cast<gray8*>(in.data()), static_cast<std::size_t>(in.stride_bytes()));
    cv::Mat cs, cq, ct;
    cv::integral(mat, cs, cq, ct, CV_32S, CV_64F);
    for (simd_path p : paths()) {
        auto sum = poisoned_buffer<std::int32_t>::padded(grey_width + 1, rows + 1);
        auto sq = poisoned_buffer<double>::padded(grey_width + 1, rows + 1);
        auto tilted = poisoned_buffer<std::int32_t>::padded(grey_width + 1, rows + 1);
        detail::integral_sum_sqsum(in, sum.view(), sq.view(), p);
        detail::tilted_integral(in, tilted.view(), p);
        long bad = 0;
        for (int y = 0; y <= rows; ++y)
            for (int x = 0; x <= grey_width; ++x)
                bad += sum.cview()(x, y) != cs.at<int>(y, x) || sq.cview()(x, y) != cq.at<double>(y, x) ||
                       tilted.cview()(x, y) != ct.at<int>(y, x);
        INFO("path " << int(p));
        CHECK(bad == 0);
        CHECK(sum.padding_intact());
        CHECK(sq.padding_intact());
        CHECK(tilted.padding_intact());
    }
}
#else
TEST_CASE("padded rows: to_hsv and to_gray equal cv::cvtColor on a cv::Mat with a 304-byte step", "[padded]") {
    vigil_test::skipped("OpenCV not installed");
}
TEST_CASE("padded rows: integral equals cv::integral on a cv::Mat with a 40-byte step", "[padded]") {
    vigil_test::skipped("OpenCV not installed");
}
#endif
