// Census and mean-normalised census data costs (Sect. 3.6, Eq. 3.23-3.24): the census transform
// of a window into bit signatures, their Hamming-type distance, and a cost volume of it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/image.hpp"
#include "vigil/core/image_view.hpp"
#include "vigil/core/pixel.hpp"
#include "vigil/stereo/cost_volume.hpp"
#include "vigil/stereo/detail/simd.hpp"

namespace vigil::inline VIGIL_ABI {

/// What the window's pixels are compared with: the centre value I(p) (census cost E_cen) or the
/// window mean (mean-normalised census E_mcen of Eq. 3.23).
enum class census_reference { centre, mean };

/// How two signatures are compared. The book gives two readings that differ only for ties:
///  - ternary_eq_3_24: Eq. 3.24 as printed, rho_ij = 0 only when both neighbours are strictly
///    below or both strictly above their references; a tie in either window counts 1;
///  - ternary_hamming: the Hamming distance of the sgn vectors a_p and b_q (the sentence after
///    Eq. 3.24): a position counts 1 when the signs (-1, 0, +1) differ;
///  - binary: the classic census (Zabih & Woodfill) the book cites: one bit "neighbour < reference"
///    per position and the Hamming distance of the bit strings.
/// For the centre reference the centre position compares I(p) with itself and is left out.
enum class census_comparison { binary, ternary_hamming, ternary_eq_3_24 };

/// Window (2 radius_x + 1) x (2 radius_y + 1); at most 64 compared positions. The default is the
/// 9 x 7 window common in SGM with census (the book's Fig. 3.6 uses a 9-wide, 3-high MCEN: set
/// radius_x = 4, radius_y = 1 for that).
struct census_options {
    int radius_x = 4;
    int radius_y = 3;
    census_reference reference = census_reference::centre;
    census_comparison comparison = census_comparison::binary;

    /// Number of compared positions (the largest possible cost).
    [[nodiscard]] constexpr int bits() const noexcept {
        const int n = (2 * radius_x + 1) * (2 * radius_y + 1);
        return reference == census_reference::centre ? n - 1 : n;
    }
};

/// Per pixel two bit strings over the window positions in left-to-right, top-to-bottom order
/// (bit k for position k): `less` has bit k set when the neighbour is below the reference,
/// `greater` when it is above (ties set neither). Pixels outside the image replicate the border.
struct census_image {
    image<std::uint64_t> less;
    image<std::uint64_t> greater;
    census_options options;
};

namespace detail {
inline void require_census_options(const census_options& o, const char* what) {
    if (o.radius_x < 0 || o.radius_y < 0 || o.bits() < 1 || o.bits() > 64)
        fail(std::string(what) + ": census window " + std::to_string(2 * o.radius_x + 1) + "x" +
             std::to_string(2 * o.radius_y + 1) + " must compare between 1 and 64 positions");
}
/// The census kernels (signatures and costs): plain C++, SSE2, AVX2.
enum class census_kernel { portable, sse2, avx2 };

[[nodiscard]] inline census_kernel best_census_kernel() noexcept {
    if (cpu_has_avx2()) return census_kernel::avx2;
    return VIGIL_SIMD_X86 ? census_kernel::sse2 : census_kernel::portable;
}

/// The image with a replicated border of rx columns and ry rows on each side.
inline image<gray8> replicate_border(image_view<const gray8> src, int rx, int ry) {
    image<gray8> out(src.width() + 2 * rx, src.height() + 2 * ry);
    for (int y = 0; y < out.height(); ++y) {
        const gray8* s = src.row_ptr(std::clamp(y - ry, 0, src.height() - 1));
        gray8* d = out.view().row_ptr(y);
        for (int x = 0; x < out.width(); ++x) d[x] = s[std::clamp(x - rx, 0, src.width() - 1)];
    }
    return out;
}

#if VIGIL_SIMD_X86
/// Census signatures of pixels [0, end) of one row (end a multiple of 16), 16 pixels at a time:
/// per group of 8 window positions one byte per pixel is built from byte compares, then the 8
/// bytes of each pixel are transposed into its 64-bit word. `positions[k]` points at the
/// neighbour of pixel 0 for window position k; `centre` at pixel 0 itself. With `scale` = n > 0
/// the mean reference is used: n * I(q) against the window sums `sums` (16-bit).
/// Without `Greater` only `less` is computed (all the binary census needs).
template <bool Greater>
inline void census_row_sse2(const gray8* const* positions, int count, const gray8* centre, const std::int16_t* sums,
                            int scale, int end, std::uint64_t* less, std::uint64_t* greater) {
    const __m128i flip = _mm_set1_epi8(static_cast<char>(0x80)), zero = _mm_setzero_si128();
    const __m128i vscale = _mm_set1_epi16(static_cast<short>(scale));
    const auto store = [](const __m128i* b, std::uint64_t* dst) {
        const __m128i a01l = _mm_unpacklo_epi8(b[0], b[1]), a01h = _mm_unpackhi_epi8(b[0], b[1]);
        const __m128i a23l = _mm_unpacklo_epi8(b[2], b[3]), a23h = _mm_unpackhi_epi8(b[2], b[3]);
        const __m128i a45l = _mm_unpacklo_epi8(b[4], b[5]), a45h = _mm_unpackhi_epi8(b[4], b[5]);
        const __m128i a67l = _mm_unpacklo_epi8(b[6], b[7]), a67h = _mm_unpackhi_epi8(b[6], b[7]);
        const __m128i q[8] = {_mm_unpacklo_epi16(a01l, a23l), _mm_unpackhi_epi16(a01l, a23l),
                              _mm_unpacklo_epi16(a01h, a23h), _mm_unpackhi_epi16(a01h, a23h),
                              _mm_unpacklo_epi16(a45l, a67l), _mm_unpackhi_epi16(a45l, a67l),
                              _mm_unpacklo_epi16(a45h, a67h), _mm_unpackhi_epi16(a45h, a67h)};
        for (int k = 0; k < 4; ++k) {
            _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + 4 * k), _mm_unpacklo_epi32(q[k], q[k + 4]));
            _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + 4 * k + 2), _mm_unpackhi_epi32(q[k], q[k + 4]));
        }
    };
    for (int x = 0; x < end; x += 16) {
        __m128i lt[8], gt[8];
        for (int g = 0; g < 8; ++g) lt[g] = gt[g] = zero;
        __m128i ref8 = zero, ref_lo = zero, ref_hi = zero;
        if (scale) {
            ref_lo = _mm_loadu_si128(reinterpret_cast<const __m128i*>(sums + x));
            ref_hi = _mm_loadu_si128(reinterpret_cast<const __m128i*>(sums + x + 8));
        } else {
            ref8 = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(centre + x)), flip);
        }
        for (int k = 0; k < count; ++k) {
            const __m128i nb = _mm_loadu_si128(reinterpret_cast<const __m128i*>(positions[k] + x));
            __m128i below, above;
            if (scale) {
                const __m128i lo = _mm_mullo_epi16(_mm_unpacklo_epi8(nb, zero), vscale);
                const __m128i hi = _mm_mullo_epi16(_mm_unpackhi_epi8(nb, zero), vscale);
                below = _mm_packs_epi16(_mm_cmplt_epi16(lo, ref_lo), _mm_cmplt_epi16(hi, ref_hi));
                above = _mm_packs_epi16(_mm_cmpgt_epi16(lo, ref_lo), _mm_cmpgt_epi16(hi, ref_hi));
            } else {
                const __m128i v = _mm_xor_si128(nb, flip);
                below = _mm_cmplt_epi8(v, ref8);
                above = _mm_cmpgt_epi8(v, ref8);
            }
            const __m128i bit = _mm_set1_epi8(static_cast<char>(1u << (k & 7)));
            lt[k >> 3] = _mm_or_si128(lt[k >> 3], _mm_and_si128(below, bit));
            if constexpr (Greater) gt[k >> 3] = _mm_or_si128(gt[k >> 3], _mm_and_si128(above, bit));
        }
        store(lt, less + x);
        if constexpr (Greater) store(gt, greater + x);
    }
}
/// The eight byte planes b[0..8) of 32 pixels (bit group g of pixel i in byte i of b[g]) as the
/// pixels' 64-bit words: the unpack sequence of census_row_sse2 within each 128-bit half (pixels
/// 0-15 and 16-31), then the halves put in place.
[[VIGIL_TARGET_AVX2]] inline void census_store_avx2(const __m256i* b, std::uint64_t* dst) {
    const __m256i a01l = _mm256_unpacklo_epi8(b[0], b[1]), a01h = _mm256_unpackhi_epi8(b[0], b[1]);
    const __m256i a23l = _mm256_unpacklo_epi8(b[2], b[3]), a23h = _mm256_unpackhi_epi8(b[2], b[3]);
    const __m256i a45l = _mm256_unpacklo_epi8(b[4], b[5]), a45h = _mm256_unpackhi_epi8(b[4], b[5]);
    const __m256i a67l = _mm256_unpacklo_epi8(b[6], b[7]), a67h = _mm256_unpackhi_epi8(b[6], b[7]);
    const __m256i q[8] = {_mm256_unpacklo_epi16(a01l, a23l), _mm256_unpackhi_epi16(a01l, a23l),
                          _mm256_unpacklo_epi16(a01h, a23h), _mm256_unpackhi_epi16(a01h, a23h),
                          _mm256_unpacklo_epi16(a45l, a67l), _mm256_unpackhi_epi16(a45l, a67l),
                          _mm256_unpacklo_epi16(a45h, a67h), _mm256_unpackhi_epi16(a45h, a67h)};
    for (int k = 0; k < 4; ++k) {
        // Pixels 4k, 4k + 1 (low half) and 16 + 4k, 17 + 4k (high half); then 4k + 2, 4k + 3, ...
        const __m256i lo = _mm256_unpacklo_epi32(q[k], q[k + 4]), hi = _mm256_unpackhi_epi32(q[k], q[k + 4]);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + 4 * k), _mm256_permute2x128_si256(lo, hi, 0x20));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + 16 + 4 * k), _mm256_permute2x128_si256(lo, hi, 0x31));
    }
}
/// census_row_sse2 for 32 pixels at a time with AVX2 (pixels [0, end), end a multiple of 32).
template <bool Greater>
[[VIGIL_TARGET_AVX2]] inline void census_row_avx2(const gray8* const* positions, int count, const gray8* centre,
                                                  const std::int16_t* sums, int scale, int end, std::uint64_t* less,
                                                  std::uint64_t* greater) {
    const __m256i flip = _mm256_set1_epi8(static_cast<char>(0x80));
    const __m256i vscale = _mm256_set1_epi16(static_cast<short>(scale));
    for (int x = 0; x < end; x += 32) {
        __m256i lt[8], gt[8];
        for (int g = 0; g < 8; ++g) lt[g] = gt[g] = _mm256_setzero_si256();
        __m256i ref8 = _mm256_setzero_si256(), ref_lo = ref8, ref_hi = ref8;
        if (scale) {
            ref_lo = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(sums + x));
            ref_hi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(sums + x + 16));
        } else {
            ref8 = _mm256_xor_si256(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(centre + x)), flip);
        }
        for (int k = 0; k < count; ++k) {
            __m256i below, above;
            if (scale) {
                const gray8* q = positions[k] + x;
                const __m256i lo = _mm256_mullo_epi16(
                    _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(q))), vscale);
                const __m256i hi = _mm256_mullo_epi16(
                    _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(q + 16))), vscale);
                // packs works within 128-bit halves: (0-7, 16-23 | 8-15, 24-31), reordered.
                below = _mm256_permute4x64_epi64(
                    _mm256_packs_epi16(_mm256_cmpgt_epi16(ref_lo, lo), _mm256_cmpgt_epi16(ref_hi, hi)), 0xd8);
                if constexpr (Greater)
                    above = _mm256_permute4x64_epi64(
                        _mm256_packs_epi16(_mm256_cmpgt_epi16(lo, ref_lo), _mm256_cmpgt_epi16(hi, ref_hi)), 0xd8);
            } else {
                const __m256i v = _mm256_xor_si256(
                    _mm256_loadu_si256(reinterpret_cast<const __m256i*>(positions[k] + x)), flip);
                below = _mm256_cmpgt_epi8(ref8, v);
                if constexpr (Greater) above = _mm256_cmpgt_epi8(v, ref8);
            }
            const __m256i bit = _mm256_set1_epi8(static_cast<char>(1u << (k & 7)));
            lt[k >> 3] = _mm256_or_si256(lt[k >> 3], _mm256_and_si256(below, bit));
            if constexpr (Greater) gt[k >> 3] = _mm256_or_si256(gt[k >> 3], _mm256_and_si256(above, bit));
        }
        census_store_avx2(lt, less + x);
        if constexpr (Greater) census_store_avx2(gt, greater + x);
    }
}
#endif
}  // namespace detail

namespace detail {
/// The buffers of one census_rows: the border-replicated image and the per-row scratch.
struct census_row_buffers {
    std::vector<gray8> padded;
    std::vector<int> reference, column;
    std::vector<std::int16_t> reference16;
    std::vector<const gray8*> positions, shifted;
};

/// The census transform one row at a time (so that a cost volume needs no full signature
/// images), in buffers the caller keeps (vectors only grow: no allocation for a second image of
/// the same size).
class census_rows {
public:
    /// Without `greater` the rows' `greater` signatures are not computed (left as they are): the
    /// binary census reads `less` only.
    census_rows(image_view<const gray8> src, const census_options& options, census_row_buffers& buffers,
                bool greater = true, census_kernel kernel = best_census_kernel())
        : options_(options), b_(buffers), width_(src.width()), greater_(greater), kernel_(kernel) {
        const int rx = options.radius_x, ry = options.radius_y;
        const int pw = src.width() + 2 * rx, ph = src.height() + 2 * ry;
        b_.padded.resize(static_cast<std::size_t>(pw) * static_cast<std::size_t>(ph));
        padded_ = image_view<gray8>(b_.padded.data(), pw, ph);
        for (int y = 0; y < ph; ++y) {  // replicated border
            const gray8* s = src.row_ptr(std::clamp(y - ry, 0, src.height() - 1));
            gray8* d = padded_.row_ptr(y);
            std::fill_n(d, rx, s[0]);
            std::copy_n(s, src.width(), d + rx);
            std::fill_n(d + rx + src.width(), rx, s[src.width() - 1]);
        }
        b_.reference.resize(static_cast<std::size_t>(src.width()));
        b_.reference16.resize(static_cast<std::size_t>(src.width()));
        b_.column.resize(static_cast<std::size_t>(pw));
    }

    /// Signatures of row y into less[0 .. width) and greater[0 .. width).
    void row(int y, std::uint64_t* less, std::uint64_t* greater) {
        const int rx = options_.radius_x, ry = options_.radius_y, w = width_;
        const image_view<const gray8> pv = padded_;
        const int n = (2 * rx + 1) * (2 * ry + 1);
        const bool mean = options_.reference == census_reference::mean;
        const int scale = mean ? n : 1;
        std::vector<int>& reference = b_.reference;
        std::vector<int>& column = b_.column;
        // reference[x]: the centre value, or the window sum (n * I(q) < sum  <=>  I(q) < mean, exact).
        if (mean) {
            std::fill(column.begin(), column.end(), 0);
            for (int j = 0; j <= 2 * ry; ++j) {
                const gray8* r = pv.row_ptr(y + j);
                for (int x = 0; x < pv.width(); ++x) column[static_cast<std::size_t>(x)] += r[x];
            }
            int sum = 0;
            for (int i = 0; i < 2 * rx; ++i) sum += column[static_cast<std::size_t>(i)];
            for (int x = 0; x < w; ++x) {
                sum += column[static_cast<std::size_t>(x + 2 * rx)];
                reference[static_cast<std::size_t>(x)] = sum;
                sum -= column[static_cast<std::size_t>(x)];
            }
        } else {
            const gray8* centre = pv.row_ptr(y + ry) + rx;
            for (int x = 0; x < w; ++x) reference[static_cast<std::size_t>(x)] = centre[x];
        }
        int start = 0;
#if VIGIL_SIMD_X86
        if (kernel_ != census_kernel::portable) {
            b_.positions.clear();
            for (int j = 0; j <= 2 * ry; ++j)
                for (int i = 0; i <= 2 * rx; ++i)
                    if (mean || i != rx || j != ry) b_.positions.push_back(pv.row_ptr(y + j) + i);
            for (int x = 0; x < w; ++x)  // window sums <= 64 * 255 fit 16 bits
                b_.reference16[static_cast<std::size_t>(x)] = static_cast<std::int16_t>(reference[static_cast<std::size_t>(x)]);
            const gray8* const* positions = b_.positions.data();
            const int count = static_cast<int>(b_.positions.size()), scale16 = mean ? n : 0;
            const gray8* centre = pv.row_ptr(y + ry) + rx;
            if (kernel_ == census_kernel::avx2) {
                start = w / 32 * 32;
                if (greater_) census_row_avx2<true>(positions, count, centre, b_.reference16.data(), scale16, start, less, greater);
                else census_row_avx2<false>(positions, count, centre, b_.reference16.data(), scale16, start, less, greater);
            }
            // SSE2 for the next 16 pixels (for the whole row with the SSE2 kernel)
            std::vector<const gray8*>& shifted = b_.shifted;
            shifted.resize(b_.positions.size());
            for (std::size_t k = 0; k < shifted.size(); ++k) shifted[k] = positions[k] + start;
            const int end = (w - start) / 16 * 16;
            if (greater_)
                census_row_sse2<true>(shifted.data(), count, centre + start, b_.reference16.data() + start, scale16, end,
                                      less + start, greater + start);
            else
                census_row_sse2<false>(shifted.data(), count, centre + start, b_.reference16.data() + start, scale16, end,
                                       less + start, greater + start);
            start += end;
        }
#endif
        // The rest of the row, one window position at a time: branch-free.
        std::fill_n(less + start, w - start, std::uint64_t{0});
        std::fill_n(greater + start, w - start, std::uint64_t{0});
        int bit = 0;
        for (int j = 0; j <= 2 * ry; ++j)
            for (int i = 0; i <= 2 * rx; ++i) {
                if (!mean && i == rx && j == ry) continue;
                const gray8* neighbour = pv.row_ptr(y + j) + i;
                const int* ref = reference.data();
                for (int x = start; x < w; ++x) {
                    const int v = scale * neighbour[x];
                    less[x] |= static_cast<std::uint64_t>(v < ref[x]) << bit;
                    greater[x] |= static_cast<std::uint64_t>(v > ref[x]) << bit;
                }
                ++bit;
            }
    }

private:
    census_options options_;
    census_row_buffers& b_;
    image_view<gray8> padded_;
    int width_;
    bool greater_;
    census_kernel kernel_;
};

/// The buffers of census_cost_volume: both images' census_rows, one row of signatures of each
/// image, the right row reversed.
struct census_volume_buffers {
    census_row_buffers left, right;
    std::vector<std::uint64_t> ll, lg, sl, sg, rl, rg;
};
}  // namespace detail

/// Memory of census_cost_volume kept between calls by the caller (border-replicated images, rows
/// of signatures): computing the volumes of frame after frame of one size then allocates nothing
/// after the first frame. Used by one call at a time; results never depend on it.
class census_workspace {
public:
    /// Internal: the buffers, for the census kernels.
    [[nodiscard]] detail::census_volume_buffers& buffers() noexcept { return buffers_; }

private:
    detail::census_volume_buffers buffers_;
};

/// The census transform of Sect. 3.6 (Eq. 3.24's comparisons). Throws vigil::error for an empty
/// image or a window of more than 64 positions.
[[nodiscard]] inline census_image census_transform(image_view<const gray8> src, const census_options& options = {}) {
    require_non_empty(src, "census_transform");
    detail::require_census_options(options, "census_transform");
    census_image out{image<std::uint64_t>(src.width(), src.height()), image<std::uint64_t>(src.width(), src.height()),
                     options};
    detail::census_row_buffers buffers;
    detail::census_rows rows(src, options, buffers);
    for (int y = 0; y < src.height(); ++y) rows.row(y, out.less.view().row_ptr(y), out.greater.view().row_ptr(y));
    return out;
}

/// The census cost of two signatures (a, b) under `comparison` with `bits` compared positions.
[[nodiscard]] constexpr int census_distance(std::uint64_t less_a, std::uint64_t greater_a, std::uint64_t less_b,
                                            std::uint64_t greater_b, census_comparison comparison, int bits) noexcept {
    switch (comparison) {
        case census_comparison::binary: return detail::popcount64(less_a ^ less_b);
        case census_comparison::ternary_hamming:
            return detail::popcount64((less_a ^ less_b) | (greater_a ^ greater_b));
        case census_comparison::ternary_eq_3_24:
            return bits - detail::popcount64((less_a & less_b) | (greater_a & greater_b));
    }
    return 0;
}

namespace detail {

/// Costs of left pixel x against the reversed right row for indices [0, valid) of the range.
/// `rl` and `rg` point at the reversed right signatures of index 0 (the right pixel x - min_d);
/// index i is rl[i].
template <bool Simd>
inline void census_costs(std::uint64_t la, std::uint64_t ga, const std::uint64_t* rl, const std::uint64_t* rg,
                         std::uint8_t* out, int valid, census_comparison comparison, int bits) {
    int i = 0;
#if VIGIL_SIMD_X86
    if constexpr (Simd) {
        const __m128i vla = _mm_set1_epi64x(static_cast<long long>(la));
        const __m128i vga = _mm_set1_epi64x(static_cast<long long>(ga));
        const __m128i vbits = _mm_set1_epi8(static_cast<char>(bits));
        const auto word = [&](int k) {
            const __m128i l = _mm_loadu_si128(reinterpret_cast<const __m128i*>(rl + k));
            if (comparison == census_comparison::binary) return popcount_epi64(_mm_xor_si128(vla, l));
            const __m128i g = _mm_loadu_si128(reinterpret_cast<const __m128i*>(rg + k));
            if (comparison == census_comparison::ternary_hamming)
                return popcount_epi64(_mm_or_si128(_mm_xor_si128(vla, l), _mm_xor_si128(vga, g)));
            return popcount_epi64(_mm_or_si128(_mm_and_si128(vla, l), _mm_and_si128(vga, g)));
        };
        for (; i + 16 <= valid; i += 16) {
            const __m128i lo = pack_counts(word(i), word(i + 2), word(i + 4), word(i + 6));
            const __m128i hi = pack_counts(word(i + 8), word(i + 10), word(i + 12), word(i + 14));
            __m128i bytes = _mm_packus_epi16(lo, hi);
            if (comparison == census_comparison::ternary_eq_3_24) bytes = _mm_subs_epu8(vbits, bytes);
            _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), bytes);
        }
    }
#endif
    for (; i < valid; ++i)
        out[i] = static_cast<std::uint8_t>(census_distance(la, ga, rl[i], rg[i], comparison, bits));
}

#if VIGIL_SIMD_X86
/// Population count of each 64-bit lane of an AVX2 vector (nibble table and psadbw).
[[VIGIL_TARGET_AVX2]] inline __m256i popcount_epi64_avx2(__m256i v) noexcept {
    const __m256i table = _mm256_setr_epi8(0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4, 0, 1, 1, 2, 1, 2, 2, 3, 1, 2,
                                           2, 3, 2, 3, 3, 4);
    const __m256i nibble = _mm256_set1_epi8(0x0f);
    const __m256i lo = _mm256_shuffle_epi8(table, _mm256_and_si256(v, nibble));
    const __m256i hi = _mm256_shuffle_epi8(table, _mm256_and_si256(_mm256_srli_epi16(v, 4), nibble));
    return _mm256_sad_epu8(_mm256_add_epi8(lo, hi), _mm256_setzero_si256());
}
/// The counts of census_distance for right indices [k, k + 4), before Eq. 3.24's `bits -`.
template <census_comparison Comparison>
[[VIGIL_TARGET_AVX2]] inline __m256i census_counts_avx2(__m256i la, __m256i ga, const std::uint64_t* rl,
                                                      const std::uint64_t* rg) noexcept {
    const __m256i l = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(rl));
    if constexpr (Comparison == census_comparison::binary) return popcount_epi64_avx2(_mm256_xor_si256(la, l));
    const __m256i g = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(rg));
    if constexpr (Comparison == census_comparison::ternary_hamming)
        return popcount_epi64_avx2(_mm256_or_si256(_mm256_xor_si256(la, l), _mm256_xor_si256(ga, g)));
    return popcount_epi64_avx2(_mm256_or_si256(_mm256_and_si256(la, l), _mm256_and_si256(ga, g)));
}
/// census_costs for 16 right indices at a time with AVX2; the rest one at a time.
template <census_comparison Comparison>
[[VIGIL_TARGET_AVX2]] inline void census_costs_avx2(std::uint64_t la, std::uint64_t ga, const std::uint64_t* rl,
                                                    const std::uint64_t* rg, std::uint8_t* out, int valid, int bits) {
    const __m256i vla = _mm256_set1_epi64x(static_cast<long long>(la));
    const __m256i vga = _mm256_set1_epi64x(static_cast<long long>(ga));
    const __m128i vbits = _mm_set1_epi8(static_cast<char>(bits));
    const __m256i order = _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7);
    int i = 0;
    for (; i + 16 <= valid; i += 16) {
        // Four vectors of four 64-bit counts; the packs work within 128-bit halves, so the 32-bit
        // pairs of counts come out as (0 1, 4 5, 8 9, 12 13 | 2 3, 6 7, 10 11, 14 15): reordered.
        const __m256i a = census_counts_avx2<Comparison>(vla, vga, rl + i, rg + i);
        const __m256i b = census_counts_avx2<Comparison>(vla, vga, rl + i + 4, rg + i + 4);
        const __m256i c = census_counts_avx2<Comparison>(vla, vga, rl + i + 8, rg + i + 8);
        const __m256i d = census_counts_avx2<Comparison>(vla, vga, rl + i + 12, rg + i + 12);
        const __m256i words = _mm256_permutevar8x32_epi32(
            _mm256_packs_epi32(_mm256_packs_epi32(a, b), _mm256_packs_epi32(c, d)), order);
        __m128i bytes = _mm_packus_epi16(_mm256_castsi256_si128(words), _mm256_extracti128_si256(words, 1));
        if constexpr (Comparison == census_comparison::ternary_eq_3_24) bytes = _mm_subs_epu8(vbits, bytes);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), bytes);
    }
    for (; i < valid; ++i)
        out[i] = static_cast<std::uint8_t>(census_distance(la, ga, rl[i], rg[i], Comparison, bits));
}
#endif


/// census_costs with `kernel`.
inline void census_costs_with(census_kernel kernel, std::uint64_t la, std::uint64_t ga, const std::uint64_t* rl,
                              const std::uint64_t* rg, std::uint8_t* out, int valid, census_comparison comparison,
                              int bits) {
#if VIGIL_SIMD_X86
    if (kernel == census_kernel::avx2) {
        switch (comparison) {
            case census_comparison::binary:
                return census_costs_avx2<census_comparison::binary>(la, ga, rl, rg, out, valid, bits);
            case census_comparison::ternary_hamming:
                return census_costs_avx2<census_comparison::ternary_hamming>(la, ga, rl, rg, out, valid, bits);
            case census_comparison::ternary_eq_3_24:
                return census_costs_avx2<census_comparison::ternary_eq_3_24>(la, ga, rl, rg, out, valid, bits);
        }
    }
    if (kernel == census_kernel::sse2) return census_costs<true>(la, ga, rl, rg, out, valid, comparison, bits);
#endif
    census_costs<false>(la, ga, rl, rg, out, valid, comparison, bits);
}

/// The census costs of one row: pixel x's `padded` entries at out + x * padded, entry i for
/// disparity range.min_disparity + i; entries without a right pixel and the padding get
/// `invalid`. ll, lg: the left row's signatures; rl, rg: the right row's, reversed
/// (rl[w - 1 - xr] for right pixel xr), so that the right pixels x - min_d - i are consecutive.
inline void census_cost_row(census_kernel kernel, const std::uint64_t* ll, const std::uint64_t* lg,
                            const std::uint64_t* rl, const std::uint64_t* rg, std::uint8_t* out, int w,
                            disparity_range range, int padded, census_comparison comparison, int bits,
                            std::uint8_t invalid) {
    for (int x = 0; x < w; ++x, out += padded) {
        const int valid = std::max(0, std::min(range.count, x - range.min_disparity + 1));
        if (valid > 0) {
            const std::size_t start = static_cast<std::size_t>(w - 1 - (x - range.min_disparity));
            census_costs_with(kernel, ll[x], lg[x], rl + start, rg + start, out, valid, comparison, bits);
        }
        std::memset(out + valid, invalid, static_cast<std::size_t>(padded - valid));  // no match, padding
    }
}

/// Fails when `kernel` cannot run here.
inline void require_census_kernel(census_kernel kernel, const char* what) {
    if (kernel == census_kernel::avx2 && !cpu_has_avx2())
        fail(std::string(what) + ": the AVX2 kernel was requested but this CPU has no AVX2");
    if (kernel != census_kernel::portable && !VIGIL_SIMD_X86)
        fail(std::string(what) + ": SIMD kernels are not compiled in (VIGIL_NO_SIMD or not x86)");
}

/// Writes every entry of `volume` (already shaped), padding included.
inline void census_cost_volume_impl(image_view<const gray8> left, image_view<const gray8> right,
                                    const census_options& options, cost_volume& volume, census_volume_buffers& b,
                                    census_kernel kernel) {
    require_census_kernel(kernel, "census_cost_volume");
    const int w = volume.width(), h = volume.height();
    const bool greater = options.comparison != census_comparison::binary;
    census_rows left_rows(left, options, b.left, greater, kernel), right_rows(right, options, b.right, greater, kernel);
    for (auto* v : {&b.ll, &b.lg, &b.sl, &b.sg, &b.rl, &b.rg}) v->resize(static_cast<std::size_t>(w));
    for (int y = 0; y < h; ++y) {
        left_rows.row(y, b.ll.data(), b.lg.data());
        right_rows.row(y, b.sl.data(), b.sg.data());
        std::reverse_copy(b.sl.begin(), b.sl.end(), b.rl.begin());
        std::reverse_copy(b.sg.begin(), b.sg.end(), b.rg.begin());
        census_cost_row(kernel, b.ll.data(), b.lg.data(), b.rl.data(), b.rg.data(), volume.costs(0, y), w,
                        volume.range(), volume.padded_count(), options.comparison, options.bits(),
                        volume.invalid_cost());
    }
}

}  // namespace detail

/// Cost volume of census costs (Eq. 3.23-3.24) between the left (base) and right images:
/// entry (x, y, d) = distance of the left signature at (x, y) and the right one at (x - d, y);
/// disparities with x - d < 0 get the largest cost, options.bits(). Throws vigil::error for
/// empty or differently sized images, or a range that does not fit the width. This overload
/// reuses the memory of `volume` and of `workspace`: for frames of one size it allocates nothing
/// after the first. Runs AVX2 where the CPU has it, else SSE2 (x86-64) or plain C++, with the
/// same costs.
inline void census_cost_volume(image_view<const gray8> left, image_view<const gray8> right, disparity_range range,
                               const census_options& options, cost_volume& volume, census_workspace& workspace) {
    require_stereo_pair(left, right, range, "census_cost_volume");
    detail::require_census_options(options, "census_cost_volume");
    volume.reshape_for_overwrite(left.width(), left.height(), range, static_cast<std::uint8_t>(options.bits()));
    detail::census_cost_volume_impl(left, right, options, volume, workspace.buffers(), detail::best_census_kernel());
}
inline void census_cost_volume(image_view<const gray8> left, image_view<const gray8> right, disparity_range range,
                               const census_options& options, cost_volume& volume) {
    census_workspace workspace;
    census_cost_volume(left, right, range, options, volume, workspace);
}
[[nodiscard]] inline cost_volume census_cost_volume(image_view<const gray8> left, image_view<const gray8> right,
                                                    disparity_range range, const census_options& options = {}) {
    cost_volume volume;
    census_cost_volume(left, right, range, options, volume);
    return volume;
}

}  // namespace vigil::inline VIGIL_ABI
