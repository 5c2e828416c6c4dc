// Colour conversions: RGB/BGR to grey and to HSV with the values of cv::cvtColor (OpenCV 4.6),
// and the book's own HSI conversion of Sect. 3.3, Eq. 3.7-3.10.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <iosfwd>  // operator<< below are templates: whoever has a stream has <ostream>
#include <type_traits>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/image.hpp"
#include "vigil/core/image_view.hpp"
#include "vigil/core/pixel.hpp"

// The 8-bit conversions have an AVX2 path selected at run time (vigil/core/detail/simd.hpp); it
// gives exactly the values of the portable path, which is the reference.
#include "vigil/core/detail/simd.hpp"

namespace vigil::inline VIGIL_ABI {

// ---------------------------------------------------------------------------------------------
// Pixel types of this header.

/// Float colour in R, G, B memory order; any scale (OpenCV's 32F convention is 0..1).
struct rgb32f {
    float r{}, g{}, b{};
    friend constexpr bool operator==(const rgb32f&, const rgb32f&) = default;
};
/// Float colour in B, G, R memory order.
struct bgr32f {
    float b{}, g{}, r{};
    friend constexpr bool operator==(const bgr32f&, const bgr32f&) = default;
};
/// OpenCV's 8-bit HSV (COLOR_RGB2HSV): h in [0, 180) in units of 2 degrees, s and v in 0..255.
struct hsv8 {
    std::uint8_t h{}, s{}, v{};
    friend constexpr bool operator==(const hsv8&, const hsv8&) = default;
};
/// OpenCV's float HSV: h in degrees [0, 360), s in [0, 1], v = max(R, G, B) on the input's scale.
struct hsv32f {
    float h{}, s{}, v{};
    friend constexpr bool operator==(const hsv32f&, const hsv32f&) = default;
};
/// The book's HSI (Eq. 3.7-3.10): h in radians [0, 2 pi), s in [0, 1], i = (R+G+B)/3 on the
/// input's scale (0..Gmax).
struct hsi32f {
    float h{}, s{}, i{};
    friend constexpr bool operator==(const hsi32f&, const hsi32f&) = default;
};

static_assert(sizeof(rgb32f) == 12 && sizeof(bgr32f) == 12 && sizeof(hsv8) == 3 && sizeof(hsv32f) == 12 &&
                  sizeof(hsi32f) == 12,
              "colour pixels must be packed triplets");

template <class Char, class Traits>
std::basic_ostream<Char, Traits>& operator<<(std::basic_ostream<Char, Traits>& os, const hsv8& p) {
    return os << "hsv(" << int(p.h) << ", " << int(p.s) << ", " << int(p.v) << ')';
}
template <class Char, class Traits>
std::basic_ostream<Char, Traits>& operator<<(std::basic_ostream<Char, Traits>& os, const hsv32f& p) {
    return os << "hsv(" << p.h << ", " << p.s << ", " << p.v << ')';
}
template <class Char, class Traits>
std::basic_ostream<Char, Traits>& operator<<(std::basic_ostream<Char, Traits>& os, const hsi32f& p) {
    return os << "hsi(" << p.h << ", " << p.s << ", " << p.i << ')';
}
template <class Char, class Traits>
std::basic_ostream<Char, Traits>& operator<<(std::basic_ostream<Char, Traits>& os, const rgb32f& p) {
    return os << "rgb(" << p.r << ", " << p.g << ", " << p.b << ')';
}
template <class Char, class Traits>
std::basic_ostream<Char, Traits>& operator<<(std::basic_ostream<Char, Traits>& os, const bgr32f& p) {
    return os << "bgr(" << p.b << ", " << p.g << ", " << p.r << ')';
}

// ---------------------------------------------------------------------------------------------
// Constants (OpenCV's, named so that a caller can see and reuse them).

/// Grey = 0.299 R + 0.587 G + 0.114 B (ITU-R BT.601), as OpenCV's float path uses it.
inline constexpr float gray_weight_r = 0.299f;
inline constexpr float gray_weight_g = 0.587f;
inline constexpr float gray_weight_b = 0.114f;
/// The same weights in 15-bit fixed point (OpenCV 4's RY15, GY15, BY15; they sum to 2^15):
/// grey8 = (9798 R + 19235 G + 3735 B + 2^14) >> 15.
inline constexpr int gray_shift = 15;
inline constexpr int gray_fixed_r = 9798;
inline constexpr int gray_fixed_g = 19235;
inline constexpr int gray_fixed_b = 3735;
static_assert(gray_fixed_r + gray_fixed_g + gray_fixed_b == 1 << gray_shift);

namespace detail {

/// OpenCV's fixed-point HSV: 12 fractional bits and two reciprocal tables,
///   sdiv[v] = round(255 * 2^12 / v),  hdiv[d] = round(180 * 2^12 / (6 d)),  entry 0 = 0.
/// Neither quotient is ever exactly half-way (checked in the tests), so integer rounding
/// (2 n + q) / (2 q) reproduces OpenCV's cvRound of the double quotient.
inline constexpr int hsv_shift = 12;
struct hsv_tables {
    std::array<std::int32_t, 256> sdiv{};
    std::array<std::int32_t, 256> hdiv{};
};
constexpr hsv_tables make_hsv_tables() {
    hsv_tables t{};
    for (std::int64_t i = 1; i < 256; ++i) {
        const std::int64_t sn = std::int64_t{255} << hsv_shift, hn = std::int64_t{180} << hsv_shift;
        t.sdiv[static_cast<std::size_t>(i)] = static_cast<std::int32_t>((2 * sn + i) / (2 * i));
        t.hdiv[static_cast<std::size_t>(i)] = static_cast<std::int32_t>((2 * hn + 6 * i) / (12 * i));
    }
    return t;
}
inline constexpr hsv_tables hsv_table = make_hsv_tables();

/// OpenCV's RGB2HSV_b for one pixel (the reference every faster path must equal).
constexpr hsv8 hsv_of(int r, int g, int b) noexcept {
    const int v = std::max(r, std::max(g, b));
    const int vmin = std::min(r, std::min(g, b));
    const int diff = v - vmin;
    const int s = (diff * hsv_table.sdiv[static_cast<std::size_t>(v)] + (1 << (hsv_shift - 1))) >> hsv_shift;
    // Hue before the division by diff, in sixths of the circle times diff:
    // red is the maximum -> g - b; green -> b - r + 2 diff; blue -> r - g + 4 diff.
    const int numerator = v == r ? g - b : v == g ? b - r + 2 * diff : r - g + 4 * diff;
    // >> of a negative value is an arithmetic shift (floor) in C++20, as in OpenCV.
    int h = (numerator * hsv_table.hdiv[static_cast<std::size_t>(diff)] + (1 << (hsv_shift - 1))) >> hsv_shift;
    if (h < 0) h += 180;
    return {static_cast<std::uint8_t>(h), static_cast<std::uint8_t>(s), static_cast<std::uint8_t>(v)};
}

constexpr gray8 gray_of(int r, int g, int b) noexcept {
    return static_cast<gray8>((r * gray_fixed_r + g * gray_fixed_g + b * gray_fixed_b + (1 << (gray_shift - 1))) >>
                              gray_shift);
}

/// OpenCV's RGB2HSV_f scalar formula (its vector path differs by float rounding only).
inline hsv32f hsv_of(float r, float g, float b) noexcept {
    float v = r, vmin = r;
    if (v < g) v = g;
    if (v < b) v = b;
    if (vmin > g) vmin = g;
    if (vmin > b) vmin = b;
    const float diff = v - vmin;
    const float s = diff / (std::fabs(v) + std::numeric_limits<float>::epsilon());
    const float k = 60.0f / (diff + std::numeric_limits<float>::epsilon());
    float h;
    if (v == r) h = (g - b) * k;
    else if (v == g) h = (b - r) * k + 120.0f;
    else h = (r - g) * k + 240.0f;
    if (h < 0) h += 360.0f;
    return {h, s, v};
}

/// The book's Eq. 3.7-3.10 in double precision, rounded to float at the end.
inline hsi32f hsi_of(double r, double g, double b) noexcept {
    const double total = r + g + b;
    const double intensity = total / 3.0;                                             // Eq. 3.7
    const double smallest = std::min(r, std::min(g, b));
    const double s = total > 0 ? 1.0 - 3.0 * smallest / total : 0.0;                  // Eq. 3.10
    const double rg = r - g, rb = r - b, gb = g - b;
    const double denominator = 2.0 * std::sqrt(rg * rg + rb * gb);
    double h = std::numeric_limits<double>::quiet_NaN();                              // NaN input
    if (denominator > 0) {
        // Rounding can push the cosine a hair outside [-1, 1]; clamp before arccos (Eq. 3.9).
        const double c = std::clamp((rg + rb) / denominator, -1.0, 1.0);
        const double theta = std::acos(c);
        h = b <= g ? theta : 2.0 * std::numbers::pi - theta;                          // Eq. 3.8
    } else if (denominator == 0) {
        h = 0.0;  // R = G = B (grey, black, white): hue undefined, reported as 0
    }
    auto hf = static_cast<float>(h);
    if (hf >= static_cast<float>(2.0 * std::numbers::pi)) hf = 0.0f;  // keep [0, 2 pi) after rounding
    return {hf, static_cast<float>(s), static_cast<float>(intensity)};
}

template <class P>
constexpr bool is_bgr = std::is_same_v<P, bgr8> || std::is_same_v<P, bgr32f>;

}  // namespace detail

// ---------------------------------------------------------------------------------------------
// One pixel.

/// cv::cvtColor(COLOR_RGB2GRAY) / (COLOR_BGR2GRAY) of one 8-bit pixel, bit-exact.
[[nodiscard]] constexpr gray8 to_gray(rgb8 p) noexcept { return detail::gray_of(p.r, p.g, p.b); }
[[nodiscard]] constexpr gray8 to_gray(bgr8 p) noexcept { return detail::gray_of(p.r, p.g, p.b); }
/// Float grey, 0.299 R + 0.587 G + 0.114 B summed in memory order as OpenCV's scalar code does.
[[nodiscard]] constexpr gray32f to_gray(rgb32f p) noexcept {
    return p.r * gray_weight_r + p.g * gray_weight_g + p.b * gray_weight_b;
}
[[nodiscard]] constexpr gray32f to_gray(bgr32f p) noexcept {
    return p.b * gray_weight_b + p.g * gray_weight_g + p.r * gray_weight_r;
}

/// cv::cvtColor(COLOR_RGB2HSV) / (COLOR_BGR2HSV) of one 8-bit pixel, bit-exact: H in [0, 180).
/// Grey pixels (R = G = B) get h = 0 and s = 0, as in OpenCV.
[[nodiscard]] constexpr hsv8 to_hsv(rgb8 p) noexcept { return detail::hsv_of(int{p.r}, int{p.g}, int{p.b}); }
[[nodiscard]] constexpr hsv8 to_hsv(bgr8 p) noexcept { return detail::hsv_of(int{p.r}, int{p.g}, int{p.b}); }
/// OpenCV's float HSV: H in degrees [0, 360), S in [0, 1], V = max(R, G, B). Grey pixels get
/// h = 0, s = 0. A NaN channel gives a NaN hue (no exception: this is a per-pixel function).
[[nodiscard]] inline hsv32f to_hsv(rgb32f p) noexcept { return detail::hsv_of(p.r, p.g, p.b); }
[[nodiscard]] inline hsv32f to_hsv(bgr32f p) noexcept { return detail::hsv_of(p.r, p.g, p.b); }

/// The book's conversion, Sect. 3.3, Eq. 3.7-3.10 (the HSI model):
///   I = (R + G + B) / 3,   S = 1 - 3 min(R, G, B) / (R + G + B),
///   theta = arccos( ((R-G) + (R-B)) / (2 sqrt((R-G)^2 + (R-B)(G-B))) ) in [0, pi],
///   H = theta if B <= G, else 2 pi - theta   (radians, [0, 2 pi)).
/// Undefined cases, our choice: grey pixels (R = G = B, the hue's denominator is 0) get H = 0;
/// black (R + G + B = 0) gets S = 0 as well. A NaN channel gives a NaN hue.
[[nodiscard]] inline hsi32f to_hsi(rgb8 p) noexcept { return detail::hsi_of(p.r, p.g, p.b); }
[[nodiscard]] inline hsi32f to_hsi(bgr8 p) noexcept { return detail::hsi_of(p.r, p.g, p.b); }
[[nodiscard]] inline hsi32f to_hsi(rgb32f p) noexcept { return detail::hsi_of(p.r, p.g, p.b); }
[[nodiscard]] inline hsi32f to_hsi(bgr32f p) noexcept { return detail::hsi_of(p.r, p.g, p.b); }
/// The book calls its HSI "HSV" (Sect. 3.3); book_hsv is the same function under that name.
[[nodiscard]] inline hsi32f book_hsv(rgb8 p) noexcept { return to_hsi(p); }
[[nodiscard]] inline hsi32f book_hsv(bgr8 p) noexcept { return to_hsi(p); }

// ---------------------------------------------------------------------------------------------
// Row kernels: the portable reference and the AVX2 path.

namespace detail {

using color_path = simd_path;

template <bool Bgr>
inline void hsv8_row_portable(const std::uint8_t* src, std::uint8_t* dst, std::ptrdiff_t n) noexcept {
    for (std::ptrdiff_t i = 0; i < n; ++i, src += 3, dst += 3) {
        const int c0 = src[0], c1 = src[1], c2 = src[2];
        const hsv8 p = Bgr ? hsv_of(c2, c1, c0) : hsv_of(c0, c1, c2);
        dst[0] = p.h, dst[1] = p.s, dst[2] = p.v;
    }
}

template <bool Bgr>
inline void gray8_row_portable(const std::uint8_t* src, std::uint8_t* dst, std::ptrdiff_t n) noexcept {
    for (std::ptrdiff_t i = 0; i < n; ++i, src += 3)
        dst[i] = Bgr ? gray_of(src[2], src[1], src[0]) : gray_of(src[0], src[1], src[2]);
}

#if VIGIL_SIMD_X86

// pshufb masks for 16 packed RGB triplets (48 bytes in three 16-byte blocks), per 128-bit lane.
struct shuffle_masks {
    // split[c][j]: bytes of channel c found in block j, placed at their pixel index.
    std::array<std::array<std::array<std::int8_t, 16>, 3>, 3> split{};
    // merge[j][c]: the pixels of channel c that belong in output block j.
    std::array<std::array<std::array<std::int8_t, 16>, 3>, 3> merge{};
};
constexpr shuffle_masks make_shuffle_masks() {
    shuffle_masks m{};
    for (int c = 0; c < 3; ++c)
        for (int j = 0; j < 3; ++j)
            for (int e = 0; e < 16; ++e) {
                const int at = 3 * e + c - 16 * j;  // byte of pixel e, channel c, inside block j
                m.split[c][j][e] = static_cast<std::int8_t>(at >= 0 && at < 16 ? at : -128);
                const int k = 16 * j + e;  // output byte k holds pixel k / 3, channel k % 3
                m.merge[j][c][e] = static_cast<std::int8_t>(k % 3 == c ? k / 3 : -128);
            }
    return m;
}
inline constexpr shuffle_masks shuffle_mask = make_shuffle_masks();

[[VIGIL_TARGET_AVX2_FMA, gnu::always_inline]] inline __m256i avx2_mask(const std::array<std::int8_t, 16>& m) noexcept {
    return _mm256_broadcastsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(m.data())));
}
/// Bytes [p, p+16) in the low lane and [p+48, p+64) in the high lane: 16 pixels per lane.
[[VIGIL_TARGET_AVX2_FMA, gnu::always_inline]] inline __m256i avx2_load_pair(const std::uint8_t* p) noexcept {
    const __m128i lo = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
    const __m128i hi = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 48));
    return _mm256_inserti128_si256(_mm256_castsi128_si256(lo), hi, 1);
}
[[VIGIL_TARGET_AVX2_FMA, gnu::always_inline]] inline void avx2_store_pair(std::uint8_t* p, __m256i v) noexcept {
    _mm_storeu_si128(reinterpret_cast<__m128i*>(p), _mm256_castsi256_si128(v));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(p + 48), _mm256_extracti128_si256(v, 1));
}
/// 32 packed triplets at p -> the three channels in memory order, 32 bytes each
/// (lane 0: pixels 0-15, lane 1: pixels 16-31).
[[VIGIL_TARGET_AVX2_FMA, gnu::always_inline]] inline void avx2_split3(const std::uint8_t* p, __m256i& c0, __m256i& c1, __m256i& c2) noexcept {
    const __m256i a0 = avx2_load_pair(p), a1 = avx2_load_pair(p + 16), a2 = avx2_load_pair(p + 32);
    const auto& s = shuffle_mask.split;
    c0 = _mm256_or_si256(_mm256_or_si256(_mm256_shuffle_epi8(a0, avx2_mask(s[0][0])),
                                         _mm256_shuffle_epi8(a1, avx2_mask(s[0][1]))),
                         _mm256_shuffle_epi8(a2, avx2_mask(s[0][2])));
    c1 = _mm256_or_si256(_mm256_or_si256(_mm256_shuffle_epi8(a0, avx2_mask(s[1][0])),
                                         _mm256_shuffle_epi8(a1, avx2_mask(s[1][1]))),
                         _mm256_shuffle_epi8(a2, avx2_mask(s[1][2])));
    c2 = _mm256_or_si256(_mm256_or_si256(_mm256_shuffle_epi8(a0, avx2_mask(s[2][0])),
                                         _mm256_shuffle_epi8(a1, avx2_mask(s[2][1]))),
                         _mm256_shuffle_epi8(a2, avx2_mask(s[2][2])));
}
/// Output block j (bytes 16 j .. 16 j + 15 of each 16-pixel group) of avx2_merge3.
[[VIGIL_TARGET_AVX2_FMA, gnu::always_inline]] inline __m256i avx2_merge_block(__m256i c0, __m256i c1, __m256i c2, int j) noexcept {
    const auto& m = shuffle_mask.merge[static_cast<std::size_t>(j)];
    return _mm256_or_si256(_mm256_or_si256(_mm256_shuffle_epi8(c0, avx2_mask(m[0])),
                                           _mm256_shuffle_epi8(c1, avx2_mask(m[1]))),
                           _mm256_shuffle_epi8(c2, avx2_mask(m[2])));
}
/// The inverse of avx2_split3.
[[VIGIL_TARGET_AVX2_FMA, gnu::always_inline]] inline void avx2_merge3(std::uint8_t* p, __m256i c0, __m256i c1, __m256i c2) noexcept {
    avx2_store_pair(p, avx2_merge_block(c0, c1, c2, 0));
    avx2_store_pair(p + 16, avx2_merge_block(c0, c1, c2, 1));
    avx2_store_pair(p + 32, avx2_merge_block(c0, c1, c2, 2));
}
/// The low (part 0) or high (part 1) 128-bit lane.
[[VIGIL_TARGET_AVX2_FMA, gnu::always_inline]] inline __m128i avx2_lane(__m256i x, int part) noexcept {
    return part == 0 ? _mm256_castsi256_si128(x) : _mm256_extracti128_si256(x, 1);
}
/// 8 bytes as 8 floats.
[[VIGIL_TARGET_AVX2_FMA, gnu::always_inline]] inline __m256 avx2_u8_to_ps(__m128i x8) noexcept {
    return _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(x8));
}
/// Four vectors of 8 int32 (pixels 0-7, 8-15, 16-23, 24-31) -> 32 uint8 in pixel order,
/// in the lane layout of avx2_split3 (lane 0: pixels 0-15).
[[VIGIL_TARGET_AVX2_FMA, gnu::always_inline]] inline __m256i avx2_pack_u8(__m256i q0, __m256i q1, __m256i q2, __m256i q3) noexcept {
    // packs works within lanes: (q0, q1) -> 0-3 8-11 | 4-7 12-15; the permute restores order.
    const __m256i w01 = _mm256_permute4x64_epi64(_mm256_packs_epi32(q0, q1), 0xD8);
    const __m256i w23 = _mm256_permute4x64_epi64(_mm256_packs_epi32(q2, q3), 0xD8);
    // (w01, w23) -> 0-7 16-23 | 8-15 24-31; permute to 0-15 | 16-31.
    return _mm256_permute4x64_epi64(_mm256_packus_epi16(w01, w23), 0xD8);
}

// HSV without tables. OpenCV's value is floor((diff * sdiv[v] + 2^11) / 2^12) and
// floor((numerator * hdiv[diff] + 2^11) / 2^12) with integer tables. We compute both table
// entries from one division, r = 1 / (v * diff):
//   sdiv[v]    = round(255 * 2^12 * diff * r),   hdiv[diff] = round(30 * 2^12 * v * r).
// The two float roundings err by < 2.5e-7 relative, i.e. < 0.13 / v and < 0.015 / diff in
// absolute terms, while the exact quotients stay >= 1 / (2 v) resp. 1 / (2 diff) away from a
// half-integer, so the rounded entries are exact. With the entry T exact, x = diff * T is an
// integer below 2^28 and floor(fl(x) / 2^12 + 1/2) = floor(x / 2^12 + 1/2): rounding is
// monotone and the bounds k * 2^12 - 2^11 and k * 2^12 + 2^11 - 1 are representable. The hue
// adds 180.5 instead of 0.5 so that it stays positive: t = h + 180, and h = t - 180 if that is
// not negative (OpenCV's "h += 180 if h < 0"): min_epu16(t, t - 180) does both at once.
// The tests compare this with the portable path on all 2^24 colours.
/// Hue numerators (see hsv_of) in int16 for the 16 pixels of lane `part`.
[[VIGIL_TARGET_AVX2_FMA, gnu::always_inline]] inline __m256i avx2_hue_numerator(__m256i r, __m256i g, __m256i b, __m256i diff, __m256i is_r,
                                                 __m256i is_g, int part) noexcept {
    const __m256i r16 = _mm256_cvtepu8_epi16(avx2_lane(r, part));
    const __m256i g16 = _mm256_cvtepu8_epi16(avx2_lane(g, part));
    const __m256i b16 = _mm256_cvtepu8_epi16(avx2_lane(b, part));
    const __m256i d16 = _mm256_cvtepu8_epi16(avx2_lane(diff, part));
    const __m256i mr = _mm256_cvtepi8_epi16(avx2_lane(is_r, part));
    const __m256i mg = _mm256_cvtepi8_epi16(avx2_lane(is_g, part));
    const __m256i gb = _mm256_sub_epi16(g16, b16);
    const __m256i br = _mm256_add_epi16(_mm256_sub_epi16(b16, r16), _mm256_slli_epi16(d16, 1));
    const __m256i rg = _mm256_add_epi16(_mm256_sub_epi16(r16, g16), _mm256_slli_epi16(d16, 2));
    return _mm256_blendv_epi8(_mm256_blendv_epi8(rg, br, mg), gb, mr);
}

/// Saturation (s) and hue + 180 (t) as int32 for the 8 pixels 8q .. 8q+7 of a block.
[[VIGIL_TARGET_AVX2_FMA, gnu::always_inline]] inline void avx2_hsv_quarter(__m256i v, __m256i diff, const __m256i numerator[2], int q,
                                            __m256i& s, __m256i& t) noexcept {
    const __m256 one = _mm256_set1_ps(1.0f);
    const __m256 inv_4096 = _mm256_set1_ps(1.0f / 4096.0f);
    // Pixels 8q .. 8q+7 are in lane q / 2, bytes 8 (q % 2) ..
    const __m128i v_lane = avx2_lane(v, q / 2), d_lane = avx2_lane(diff, q / 2);
    const __m128i v8 = q % 2 ? _mm_srli_si128(v_lane, 8) : v_lane;
    const __m128i d8 = q % 2 ? _mm_srli_si128(d_lane, 8) : d_lane;
    const __m256 vf = avx2_u8_to_ps(v8), df = avx2_u8_to_ps(d8);
    const __m256 reciprocal = _mm256_div_ps(one, _mm256_max_ps(_mm256_mul_ps(vf, df), one));
    const __m256 sdiv = _mm256_round_ps(_mm256_mul_ps(_mm256_mul_ps(df, _mm256_set1_ps(255.0f * 4096.0f)), reciprocal),
                                        _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    const __m256 hdiv = _mm256_round_ps(_mm256_mul_ps(_mm256_mul_ps(vf, _mm256_set1_ps(30.0f * 4096.0f)), reciprocal),
                                        _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    s = _mm256_cvttps_epi32(_mm256_fmadd_ps(_mm256_mul_ps(df, sdiv), inv_4096, _mm256_set1_ps(0.5f)));
    const __m256 nf = _mm256_cvtepi32_ps(_mm256_cvtepi16_epi32(avx2_lane(numerator[q / 2], q % 2)));
    t = _mm256_cvttps_epi32(_mm256_fmadd_ps(_mm256_mul_ps(nf, hdiv), inv_4096, _mm256_set1_ps(180.5f)));
}

// HSV without tables. OpenCV's value is floor((diff * sdiv[v] + 2^11) / 2^12) and
// floor((numerator * hdiv[diff] + 2^11) / 2^12) with integer tables. We compute both table
// entries from one division, r = 1 / (v * diff):
//   sdiv[v]    = round(255 * 2^12 * diff * r),   hdiv[diff] = round(30 * 2^12 * v * r).
// The two float roundings err by < 2.5e-7 relative, i.e. < 0.13 / v and < 0.015 / diff in
// absolute terms, while the exact quotients stay >= 1 / (2 v) resp. 1 / (2 diff) away from a
// half-integer, so the rounded entries are exact. With the entry T exact, x = diff * T is an
// integer below 2^28 and floor(fl(x) / 2^12 + 1/2) = floor(x / 2^12 + 1/2): rounding is
// monotone and the bounds k * 2^12 - 2^11 and k * 2^12 + 2^11 - 1 are representable. The hue
// adds 180.5 instead of 0.5 so that it stays positive: t = h + 180, and h = t - 180 if that is
// not negative (OpenCV's "h += 180 if h < 0"): min_epu16(t, t - 180) does both at once.
// diff = 0 (grey) gives sdiv = 0 and numerator = 0, hence s = h = 0 as in OpenCV.
// The tests compare this with the portable path on all 2^24 colours.
template <bool Bgr>
[[VIGIL_TARGET_AVX2_FMA]] inline void hsv8_row_avx2(const std::uint8_t* src, std::uint8_t* dst,
                                                      std::ptrdiff_t n) noexcept {
    std::ptrdiff_t i = 0;
    const __m256i k180 = _mm256_set1_epi16(180);
    for (; i + 32 <= n; i += 32, src += 96, dst += 96) {
        __m256i c0, c1, c2;
        avx2_split3(src, c0, c1, c2);
        const __m256i r = Bgr ? c2 : c0, g = c1, b = Bgr ? c0 : c2;
        const __m256i v = _mm256_max_epu8(_mm256_max_epu8(r, g), b);
        const __m256i diff = _mm256_sub_epi8(v, _mm256_min_epu8(_mm256_min_epu8(r, g), b));
        const __m256i is_r = _mm256_cmpeq_epi8(v, r), is_g = _mm256_cmpeq_epi8(v, g);
        const __m256i numerator[2] = {avx2_hue_numerator(r, g, b, diff, is_r, is_g, 0),
                                      avx2_hue_numerator(r, g, b, diff, is_r, is_g, 1)};
        __m256i s0, s1, s2, s3, t0, t1, t2, t3;
        avx2_hsv_quarter(v, diff, numerator, 0, s0, t0);
        avx2_hsv_quarter(v, diff, numerator, 1, s1, t1);
        avx2_hsv_quarter(v, diff, numerator, 2, s2, t2);
        avx2_hsv_quarter(v, diff, numerator, 3, s3, t3);
        const __m256i s = avx2_pack_u8(s0, s1, s2, s3);
        // Hue: t = h + 180 in [150, 330]; h = min(t, t - 180) as unsigned 16-bit.
        const __m256i t01 = _mm256_permute4x64_epi64(_mm256_packs_epi32(t0, t1), 0xD8);
        const __m256i t23 = _mm256_permute4x64_epi64(_mm256_packs_epi32(t2, t3), 0xD8);
        const __m256i h01 = _mm256_min_epu16(t01, _mm256_sub_epi16(t01, k180));
        const __m256i h23 = _mm256_min_epu16(t23, _mm256_sub_epi16(t23, k180));
        const __m256i h = _mm256_permute4x64_epi64(_mm256_packus_epi16(h01, h23), 0xD8);
        avx2_merge3(dst, h, s, v);
    }
    hsv8_row_portable<Bgr>(src, dst, n - i);
}

/// (b, g, r) int16 pixels 0-3 (high = false) or 4-7 (high = true) of each lane -> int32 grey.
[[VIGIL_TARGET_AVX2_FMA, gnu::always_inline]] inline __m256i avx2_gray_dot(__m256i b, __m256i g, __m256i r, bool high) noexcept {
    // (b, g) pairs times (weight_b, weight_g) with pmaddwd; the rounding term rides along as
    // the pair (r, 1) times (weight_r, 2^14).
    const __m256i w_bg = _mm256_set1_epi32((gray_fixed_g << 16) | gray_fixed_b);
    const __m256i w_r1 = _mm256_set1_epi32(((1 << (gray_shift - 1)) << 16) | gray_fixed_r);
    const __m256i ones = _mm256_set1_epi16(1);
    const __m256i bg = high ? _mm256_unpackhi_epi16(b, g) : _mm256_unpacklo_epi16(b, g);
    const __m256i r1 = high ? _mm256_unpackhi_epi16(r, ones) : _mm256_unpacklo_epi16(r, ones);
    return _mm256_srli_epi32(_mm256_add_epi32(_mm256_madd_epi16(bg, w_bg), _mm256_madd_epi16(r1, w_r1)),
                             gray_shift);
}

template <bool Bgr>
[[VIGIL_TARGET_AVX2_FMA]] inline void gray8_row_avx2(const std::uint8_t* src, std::uint8_t* dst,
                                                       std::ptrdiff_t n) noexcept {
    std::ptrdiff_t i = 0;
    for (; i + 32 <= n; i += 32, src += 96, dst += 32) {
        __m256i c0, c1, c2;
        avx2_split3(src, c0, c1, c2);
        const __m256i r = Bgr ? c2 : c0, g = c1, b = Bgr ? c0 : c2;
        const __m256i zero = _mm256_setzero_si256();
        // Within each lane: bytes 0-7 (lo) and 8-15 (hi) widened to int16.
        const __m256i b_lo = _mm256_unpacklo_epi8(b, zero), b_hi = _mm256_unpackhi_epi8(b, zero);
        const __m256i g_lo = _mm256_unpacklo_epi8(g, zero), g_hi = _mm256_unpackhi_epi8(g, zero);
        const __m256i r_lo = _mm256_unpacklo_epi8(r, zero), r_hi = _mm256_unpackhi_epi8(r, zero);
        // Unpacking is its own inverse under packs: lo/hi splits recombine in order.
        const __m256i y_lo = _mm256_packs_epi32(avx2_gray_dot(b_lo, g_lo, r_lo, false),
                                                avx2_gray_dot(b_lo, g_lo, r_lo, true));
        const __m256i y_hi = _mm256_packs_epi32(avx2_gray_dot(b_hi, g_hi, r_hi, false),
                                                avx2_gray_dot(b_hi, g_hi, r_hi, true));
        const __m256i y = _mm256_packus_epi16(y_lo, y_hi);
        // Lane 0 holds pixels 0-15, lane 1 pixels 16-31: already in order.
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst), y);
    }
    gray8_row_portable<Bgr>(src, dst, n - i);
}

#endif  // VIGIL_SIMD_X86

/// Runs `row(src, dst, n)` over the rows of a conversion, as one long row when both views are
/// contiguous; row by row otherwise, so that the padding between rows is neither read nor written.
template <class Src, class Dst, class Row>
void for_each_row(const image_view<const Src>& src, const image_view<Dst>& dst, Row row) {
    if (src.empty()) return;
    if (src.contiguous() && dst.contiguous()) {
        row(src.data(), dst.data(), static_cast<std::ptrdiff_t>(src.width()) * src.height());
        return;
    }
    for (int y = 0; y < src.height(); ++y) row(src.row_ptr(y), dst.row_ptr(y), std::ptrdiff_t{src.width()});
}


template <class Src>
void to_hsv8(image_view<const Src> src, image_view<hsv8> dst, color_path path) {
    require_same_size(src, dst, "to_hsv");
    constexpr bool bgr = is_bgr<Src>;
    const bool avx2 = use_avx2_fma(path);
    for_each_row(src, dst, [avx2](const Src* s, hsv8* d, std::ptrdiff_t n) {
        const auto* in = reinterpret_cast<const std::uint8_t*>(s);
        auto* out = reinterpret_cast<std::uint8_t*>(d);
#if VIGIL_SIMD_X86
        if (avx2) return hsv8_row_avx2<bgr>(in, out, n);
#endif
        (void)avx2;
        hsv8_row_portable<bgr>(in, out, n);
    });
}

template <class Src>
void to_gray8(image_view<const Src> src, image_view<gray8> dst, color_path path) {
    require_same_size(src, dst, "to_gray");
    constexpr bool bgr = is_bgr<Src>;
    const bool avx2 = use_avx2_fma(path);
    for_each_row(src, dst, [avx2](const Src* s, gray8* d, std::ptrdiff_t n) {
        const auto* in = reinterpret_cast<const std::uint8_t*>(s);
#if VIGIL_SIMD_X86
        if (avx2) return gray8_row_avx2<bgr>(in, d, n);
#endif
        (void)avx2;
        gray8_row_portable<bgr>(in, d, n);
    });
}

/// Pixel-wise map src -> dst with `f`, for the float conversions.
template <class Src, class Dst, class F>
void map_pixels(image_view<const Src> src, image_view<Dst> dst, F f, const char* what) {
    require_same_size(src, dst, what);
    for_each_row(src, dst, [f](const Src* s, Dst* d, std::ptrdiff_t n) {
        for (std::ptrdiff_t i = 0; i < n; ++i) d[i] = f(s[i]);
    });
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------
// Whole images. Source and destination must have the same size (vigil::error otherwise); an
// empty image converts to an empty image (nothing is done). Destination and source must not
// overlap.

/// cv::cvtColor(src, dst, COLOR_RGB2GRAY) (or COLOR_BGR2GRAY for bgr8), bit-exact.
inline void to_gray(image_view<const rgb8> src, image_view<gray8> dst) {
    detail::to_gray8(src, dst, detail::color_path::automatic);
}
inline void to_gray(image_view<const bgr8> src, image_view<gray8> dst) {
    detail::to_gray8(src, dst, detail::color_path::automatic);
}
/// Float grey like cv::cvtColor on CV_32FC3 (equal to float rounding: OpenCV's vector path
/// fuses the multiply-adds).
inline void to_gray(image_view<const rgb32f> src, image_view<gray32f> dst) {
    detail::map_pixels(src, dst, [](rgb32f p) { return to_gray(p); }, "to_gray");
}
inline void to_gray(image_view<const bgr32f> src, image_view<gray32f> dst) {
    detail::map_pixels(src, dst, [](bgr32f p) { return to_gray(p); }, "to_gray");
}

/// cv::cvtColor(src, dst, COLOR_RGB2HSV) (or COLOR_BGR2HSV for bgr8), bit-exact, H in [0, 180).
inline void to_hsv(image_view<const rgb8> src, image_view<hsv8> dst) {
    detail::to_hsv8(src, dst, detail::color_path::automatic);
}
inline void to_hsv(image_view<const bgr8> src, image_view<hsv8> dst) {
    detail::to_hsv8(src, dst, detail::color_path::automatic);
}
/// cv::cvtColor on CV_32FC3: H in degrees, S in [0, 1], V = max channel (equal to float rounding).
inline void to_hsv(image_view<const rgb32f> src, image_view<hsv32f> dst) {
    detail::map_pixels(src, dst, [](rgb32f p) { return to_hsv(p); }, "to_hsv");
}
inline void to_hsv(image_view<const bgr32f> src, image_view<hsv32f> dst) {
    detail::map_pixels(src, dst, [](bgr32f p) { return to_hsv(p); }, "to_hsv");
}

/// The book's HSI (Eq. 3.7-3.10) of every pixel; see to_hsi(rgb8) for the conventions.
inline void to_hsi(image_view<const rgb8> src, image_view<hsi32f> dst) {
    detail::map_pixels(src, dst, [](rgb8 p) { return to_hsi(p); }, "to_hsi");
}
inline void to_hsi(image_view<const bgr8> src, image_view<hsi32f> dst) {
    detail::map_pixels(src, dst, [](bgr8 p) { return to_hsi(p); }, "to_hsi");
}
inline void to_hsi(image_view<const rgb32f> src, image_view<hsi32f> dst) {
    detail::map_pixels(src, dst, [](rgb32f p) { return to_hsi(p); }, "to_hsi");
}
inline void to_hsi(image_view<const bgr32f> src, image_view<hsi32f> dst) {
    detail::map_pixels(src, dst, [](bgr32f p) { return to_hsi(p); }, "to_hsi");
}
/// The book's name for to_hsi (Sect. 3.3 calls the HSI model "HSV").
inline void book_hsv(image_view<const rgb8> src, image_view<hsi32f> dst) { to_hsi(src, dst); }
inline void book_hsv(image_view<const bgr8> src, image_view<hsi32f> dst) { to_hsi(src, dst); }

/// Owning conveniences: a new image holding the conversion.
template <class Src>
    requires(std::is_same_v<Src, rgb8> || std::is_same_v<Src, bgr8>)
[[nodiscard]] image<gray8> to_gray(image_view<const Src> src) {
    image<gray8> out(src.width(), src.height());
    to_gray(src, out.view());
    return out;
}
template <class Src>
    requires(std::is_same_v<Src, rgb8> || std::is_same_v<Src, bgr8>)
[[nodiscard]] image<hsv8> to_hsv(image_view<const Src> src) {
    image<hsv8> out(src.width(), src.height());
    to_hsv(src, out.view());
    return out;
}
/// to_gray and to_hsv of an owning colour image or a mutable view.
template <readable_image V>
[[nodiscard]] image<gray8> to_gray(const V& src) {
    return to_gray(as_const_view(src));
}
template <readable_image V>
[[nodiscard]] image<hsv8> to_hsv(const V& src) {
    return to_hsv(as_const_view(src));
}

}  // namespace vigil::inline VIGIL_ABI
