// Compile-time checks of the core layer: nothing here runs; compiling is the test.
#include <array>
#include <cstdint>
#include <vigil/core/geometry.hpp>
#include <vigil/core/image_view.hpp>
#include <vigil/core/integral.hpp>
#include <vigil/core/pixel.hpp>
#include <vigil/core/statistics.hpp>

namespace {
using namespace vigil;

// The integral image of a constexpr 4x4 image (by hand: entry (X, Y) sums x < X, y < Y).
//  1  2  3  4
//  5  6  7  8
//  9 10 11 12
// 13 14 15 16
constexpr std::array<std::int32_t, 25> integral_of_4x4() {
    std::array<std::uint8_t, 16> px{};
    for (int i = 0; i < 16; ++i) px[std::size_t(i)] = std::uint8_t(i + 1);
    std::array<std::int32_t, 25> out{};
    image_view<const std::uint8_t> src(px.data(), 4, 4);
    image_view<std::int32_t> sum(out.data(), 5, 5);
    for (int y = 0; y < 4; ++y) {
        std::int32_t run = 0;
        for (int x = 0; x < 4; ++x) sum(x + 1, y + 1) = sum(x + 1, y) + (run += src(x, y));
    }
    return out;
}
constexpr auto ii = integral_of_4x4();
static_assert(ii[5 * 4 + 4] == 136);  // 1 + ... + 16
static_assert(ii[5 * 2 + 2] == 1 + 2 + 5 + 6);
// Eq. 3.5 on it: the centre 2x2 block 6 + 7 + 10 + 11 = 34.
static_assert(rect_sum(image_view<const std::int32_t>(ii.data(), 5, 5), rect<int>{1, 1, 2, 2}) == 34);

// Byte strides in constant expressions: rows a whole number of pixels apart. A 3x2 grey image
// in rows of 4 bytes (the 4th is padding, 99), and 16-bit pixels in rows of 8 bytes.
constexpr int padded_sum() {
    std::array<std::uint8_t, 8> px{1, 2, 3, 99, 4, 5, 6, 99};
    const image_view<const std::uint8_t> v(px.data(), 3, 2, byte_stride(4));
    std::array<std::int32_t, 12> out{};
    const image_view<std::int32_t> sum(out.data(), 4, 3);
    for (int y = 0; y < 2; ++y) {
        std::int32_t run = 0;
        for (int x = 0; x < 3; ++x) sum(x + 1, y + 1) = sum(x + 1, y) + (run += v(x, y));
    }
    return rect_sum(image_view<const std::int32_t>(sum), rect<int>{0, 0, 3, 2});
}
static_assert(padded_sum() == 21);
constexpr int padded_rows_16bit() {
    std::array<std::int16_t, 8> px{1, 2, -1, -1, 3, 4, -1, -1};
    const image_view<const std::int16_t> v(px.data(), 2, 2, byte_stride(8));
    const auto s = sub(v, rect<int>{1, 0, 1, 2});
    return v(1, 1) * 10 + s(0, 0) + static_cast<int>(v.stride_bytes()) * 100 + (v.contiguous() ? 1000 : 0);
}
static_assert(padded_rows_16bit() == 40 + 2 + 800);
// rgb8 rows of 6 bytes (two whole pixels): in a constant expression too.
constexpr bool rgb_rows() {
    std::array<rgb8, 4> px{rgb8{1, 2, 3}, rgb8{4, 5, 6}, rgb8{7, 8, 9}, rgb8{10, 11, 12}};
    const image_view<const rgb8> v(px.data(), 1, 2, byte_stride(6));
    return v(0, 1) == rgb8{7, 8, 9};
}
static_assert(rgb_rows());

constexpr double hybrid_of_constant() {
    std::array<std::uint8_t, 4> px{50, 50, 50, 50};
    return hybrid_intensity(image_view<const std::uint8_t>(px.data(), 2, 2));
}
static_assert(hybrid_of_constant() > 49.999 && hybrid_of_constant() < 50.001);

static_assert(intersection(rect<int>{0, 0, 4, 4}, rect<int>{2, 2, 4, 4}) == rect<int>{2, 2, 2, 2});
static_assert(overlap_ratio(rect<int>{0, 0, 10, 10}, rect<int>{0, 0, 10, 8}) == 0.8);
}  // namespace
