// Integral images (Sect. 3.2, Eq. 3.4-3.6): upright sum, squared sum and the 45° tilted sum,
// in the memory layout and with the values of cv::integral.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/detail/simd.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/geometry.hpp"
#include "vigil/core/image.hpp"
#include "vigil/core/image_view.hpp"

namespace vigil::inline VIGIL_ABI {

// Layout. For a W x H source every integral is (W+1) x (H+1), row 0 and column 0 hold zeros
// (the tilted one excepted, see below), and entry (X, Y) sums the source over
//   sum:    x < X, y < Y                                   (Eq. 3.4)
//   sqsum:  the same, of the squared values
//   tilted: y < Y, |x - X + 1| <= Y - 1 - y                (Eq. 3.6; Lienhart's rotated sum)
// exactly as cv::integral(src, sum, sqsum, tilted) does.
//
// Accumulators. An integer accumulator must hold the largest possible sum: for an 8-bit source
// an int32 sum supports W*H <= 8,421,504 pixels (2^31-1 / 255, e.g. 4096 x 2056) and an int32
// squared sum only 33,025 pixels; int64 and double hold any image that fits in memory (double is
// exact while the sum stays below 2^53). Larger images are rejected with vigil::error before any
// work is done. float accumulators round as cv::integral's CV_32F output does (exact below 2^24).
// Unsigned integer accumulators count modulo 2^N, as C++ unsigned arithmetic does, so no size is
// rejected: a rectangle sum taken from them (rect_sum, also mod 2^N) is exact whenever the
// rectangle's true sum is below 2^N. cv::CascadeClassifier relies on that with its CV_32S squared
// integral, and vigil::detect uses uint32 planes for it.

namespace detail {

template <class Src>
constexpr double largest_value() noexcept {
    if constexpr (std::is_integral_v<Src>) return static_cast<double>(std::numeric_limits<Src>::max());
    else return 0.0;  // floating sources are not bounded: no overflow check is possible or needed
}

/// Throws unless `count` pixels of at most `per_pixel` each fit in Acc without overflow (signed
/// integer accumulators; unsigned ones count mod 2^N, floating ones cannot overflow).
template <class Acc>
void require_capacity(double per_pixel, int width, int height, const char* what) {
    if constexpr (std::is_integral_v<Acc> && std::is_signed_v<Acc>) {
        const double total = per_pixel * static_cast<double>(width) * static_cast<double>(height);
        if (total > static_cast<double>(std::numeric_limits<Acc>::max()))
            fail(std::string("integral: the ") + what + " of a " + std::to_string(width) + "x" +
                 std::to_string(height) + " image can reach " + std::to_string(total) +
                 ", more than its " + std::to_string(sizeof(Acc) * 8) +
                 "-bit accumulator holds; use a wider accumulator (int64 or double)");
    }
}

template <class Src, class Out>
void require_integral_shape(const image_view<const Src>& src, const image_view<Out>& out, const char* what) {
    if (out.width() != src.width() + 1 || out.height() != src.height() + 1)
        fail(std::string("integral: ") + what + " is " + std::to_string(out.width()) + "x" +
             std::to_string(out.height()) + ", expected (W+1)x(H+1) = " + std::to_string(src.width() + 1) +
             "x" + std::to_string(src.height() + 1));
}

template <class Out>
void zero_row(const image_view<Out>& out, int y) {
    Out* row = out.row_ptr(y);
    for (int x = 0; x < out.width(); ++x) row[x] = Out{};
}

/// One output of an integral entry point: the view, the largest value one source pixel adds to
/// it, and its name in error messages ("sum", "squared sum", "tilted sum").
template <class Out>
struct integral_output {
    image_view<Out> view;
    double per_pixel;
    const char* name;
};

/// What every entry point does first: each output is (W+1) x (H+1), then each accumulator holds
/// the largest possible total (vigil::error before anything is written), then row 0 of each is 0.
template <class Src, class... Out>
void start_integrals(const image_view<const Src>& src, const integral_output<Out>&... outputs) {
    (require_integral_shape(src, outputs.view, outputs.name), ...);
    (require_capacity<Out>(outputs.per_pixel, src.width(), src.height(), outputs.name), ...);
    (zero_row(outputs.view, 0), ...);
}

/// The 32-bit sums the vector kernels write: OpenCV's int32, or uint32 (mod 2^32).
template <class T>
inline constexpr bool is_32bit_sum = std::is_same_v<T, std::int32_t> || std::is_same_v<T, std::uint32_t>;

/// Where the vector kernels keep a row's running sum of squares: int32 for a double squared sum
/// (exact while the row is at most integral_avx2_max_width pixels wide), uint32 for a uint32 one.
template <class SqSum>
using row_prefix_t = std::conditional_t<std::is_same_v<SqSum, double>, std::int32_t, std::uint32_t>;

/// Columns [x, end) of a row of the 8-bit row kernels, one at a time, continuing the row totals
/// `run` (and `run_sq`): the kernels' scalar head and tail.
template <bool Squares, class Sum, class SqSum>
inline void integral_row_u8_scalar(const std::uint8_t* s, int x, int end, const Sum* above, Sum* out,
                                   const SqSum* above_sq, SqSum* out_sq, Sum& run,
                                   row_prefix_t<SqSum>& run_sq) noexcept {
    for (; x < end; ++x) {
        const std::int32_t v = s[x];
        run += static_cast<Sum>(v);
        out[x + 1] = above[x + 1] + run;
        if constexpr (Squares) {
            run_sq += static_cast<row_prefix_t<SqSum>>(v * v);
            out_sq[x + 1] = above_sq[x + 1] + static_cast<SqSum>(run_sq);
        }
    }
}

// AVX2 row kernel for the common case 8-bit source, 32-bit sum and (optionally) double or uint32
// squared sum. Writes out[1..w] = above[1..w] + the row's inclusive prefix sum, and likewise for
// the squares. Same values as the portable loops: every partial sum is an exact integer (for a
// double squared sum the row's squared prefix is kept in int32, so the caller guarantees
// w * 255^2 < 2^31, w <= 33025; uint32 sums are mod 2^32 in both).
// Per 16 pixels: the 16-bit prefix inside each 128-bit lane by three shift-adds, the low lane's
// total added to the high lane, then widened to int32, offset by the running row total (kept
// off the critical path: the carry chain is one add per 16 pixels).
#if VIGIL_SIMD_X86
template <bool Squares, class Sum, class SqSum>
[[VIGIL_TARGET_AVX2_PREFETCHW]] inline void integral_row_u8_avx2(const std::uint8_t* s, int w, const Sum* above, Sum* out,
                                                                 const SqSum* above_sq, SqSum* out_sq, const Sum* next,
                                                                 const SqSum* next_sq) noexcept {
    const __m256i seven = _mm256_set1_epi32(7);
    // A scalar head up to the first 32-byte aligned output, so that the vector stores do not
    // straddle cache lines (rows of vigil::image are 64-byte aligned: both outputs align).
    Sum run = 0;
    row_prefix_t<SqSum> run_sq = 0;
    int x = std::min(w, static_cast<int>(((32 - (reinterpret_cast<std::uintptr_t>(out + 1) & 31)) & 31) / 4));
    integral_row_u8_scalar<Squares>(s, 0, x, above, out, above_sq, out_sq, run, run_sq);
    __m256i carry = _mm256_set1_epi32(static_cast<int>(run)), carry_sq = _mm256_set1_epi32(static_cast<int>(run_sq));
#pragma GCC unroll 4
    for (; x + 16 <= w; x += 16) {
        // Prefetch for writing the same columns of the next output row: the stores then find
        // their lines in cache (worth ~20% when the outputs have left the cache in between).
        __builtin_prefetch(next + 1 + x, 1, 3);
        if constexpr (Squares) __builtin_prefetch(next_sq + 1 + x, 1, 3), __builtin_prefetch(next_sq + 9 + x, 1, 3);
        const __m256i px = _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(s + x)));
        __m256i p = _mm256_add_epi16(px, _mm256_slli_si256(px, 2));
        p = _mm256_add_epi16(p, _mm256_slli_si256(p, 4));
        p = _mm256_add_epi16(p, _mm256_slli_si256(p, 8));
        const __m256i lane_total = _mm256_unpackhi_epi64(_mm256_shufflehi_epi16(p, 0xFF), _mm256_shufflehi_epi16(p, 0xFF));
        p = _mm256_add_epi16(p, _mm256_permute2x128_si256(lane_total, lane_total, 0x08));
        const __m256i lo = _mm256_cvtepu16_epi32(_mm256_castsi256_si128(p));
        const __m256i hi = _mm256_cvtepu16_epi32(_mm256_extracti128_si256(p, 1));
        const __m256i total = _mm256_permutevar8x32_epi32(hi, seven);
        Sum* o = out + 1 + x;
        const Sum* a = above + 1 + x;
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(o),
                            _mm256_add_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(a)),
                                             _mm256_add_epi32(lo, carry)));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(o + 8),
                            _mm256_add_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(a + 8)),
                                             _mm256_add_epi32(hi, carry)));
        carry = _mm256_add_epi32(carry, total);
        if constexpr (Squares) {
            const __m256i sq = _mm256_mullo_epi16(px, px);  // <= 255^2: exact in uint16
            __m256i q0 = _mm256_cvtepu16_epi32(_mm256_castsi256_si128(sq));
            __m256i q1 = _mm256_cvtepu16_epi32(_mm256_extracti128_si256(sq, 1));
            q0 = _mm256_add_epi32(q0, _mm256_slli_si256(q0, 4));
            q1 = _mm256_add_epi32(q1, _mm256_slli_si256(q1, 4));
            q0 = _mm256_add_epi32(q0, _mm256_slli_si256(q0, 8));
            q1 = _mm256_add_epi32(q1, _mm256_slli_si256(q1, 8));
            const __m256i t0 = _mm256_shuffle_epi32(q0, 0xFF), t1 = _mm256_shuffle_epi32(q1, 0xFF);
            q0 = _mm256_add_epi32(q0, _mm256_permute2x128_si256(t0, t0, 0x08));
            q1 = _mm256_add_epi32(q1, _mm256_permute2x128_si256(t1, t1, 0x08));
            q1 = _mm256_add_epi32(q1, _mm256_permutevar8x32_epi32(q0, seven));
            const __m256i total_sq = _mm256_permutevar8x32_epi32(q1, seven);
            q0 = _mm256_add_epi32(q0, carry_sq);
            q1 = _mm256_add_epi32(q1, carry_sq);
            carry_sq = _mm256_add_epi32(carry_sq, total_sq);
            SqSum* os = out_sq + 1 + x;
            const SqSum* as = above_sq + 1 + x;
            if constexpr (std::is_same_v<SqSum, double>) {
                const __m256d d0 = _mm256_cvtepi32_pd(_mm256_castsi256_si128(q0));
                const __m256d d1 = _mm256_cvtepi32_pd(_mm256_extracti128_si256(q0, 1));
                const __m256d d2 = _mm256_cvtepi32_pd(_mm256_castsi256_si128(q1));
                const __m256d d3 = _mm256_cvtepi32_pd(_mm256_extracti128_si256(q1, 1));
                _mm256_storeu_pd(os, _mm256_add_pd(_mm256_loadu_pd(as), d0));
                _mm256_storeu_pd(os + 4, _mm256_add_pd(_mm256_loadu_pd(as + 4), d1));
                _mm256_storeu_pd(os + 8, _mm256_add_pd(_mm256_loadu_pd(as + 8), d2));
                _mm256_storeu_pd(os + 12, _mm256_add_pd(_mm256_loadu_pd(as + 12), d3));
            } else {
                const auto* va = reinterpret_cast<const __m256i*>(as);
                _mm256_storeu_si256(reinterpret_cast<__m256i*>(os), _mm256_add_epi32(_mm256_loadu_si256(va), q0));
                _mm256_storeu_si256(reinterpret_cast<__m256i*>(os + 8), _mm256_add_epi32(_mm256_loadu_si256(va + 1), q1));
            }
        }
    }
    run = static_cast<Sum>(_mm256_cvtsi256_si32(carry));
    run_sq = static_cast<row_prefix_t<SqSum>>(_mm256_cvtsi256_si32(carry_sq));
    integral_row_u8_scalar<Squares>(s, x, w, above, out, above_sq, out_sq, run, run_sq);
}

// The same row kernel with AVX-512 (F, BW, VL): 16 int32 lanes per block, the prefix by four
// lane-shift-adds (valignd against zero), sum and squared sum packed into one lane (below).
// The first block is cut short (masked) so that the others store to 64-byte aligned outputs,
// and the last block is masked too: no scalar loops.
// The maskz forms with a full mask stand in for the plain ones: GCC 12's plain forms warn about
// an uninitialised operand inside its own headers (GCC bug 105593).
template <bool Squares, class Sum, class SqSum>
[[VIGIL_TARGET_AVX512_PREFETCHW, gnu::always_inline]] inline void integral_block_avx512(
    const std::uint8_t* s, const Sum* above, Sum* out, const SqSum* above_sq, SqSum* out_sq, __mmask16 valid,
    __m512i& carry, __m512i& carry_sq) noexcept {
    const __mmask16 all = 0xFFFF;
    const __mmask8 all8 = 0xFF;
    const __m512i last = _mm512_set1_epi32(15);
    const __m512i px = _mm512_maskz_cvtepu8_epi32(all, _mm_maskz_loadu_epi8(valid, s));  // 0 beyond `valid`
    // One prefix for both sums: lane = v^2 * 2^12 + v. Over 16 pixels the sum of v stays below
    // 2^12 (16 * 255 = 4080) and the sum of squares below 2^20 (16 * 255^2), so the packed
    // prefix fits in uint32 and the two parts never carry into each other.
    __m512i p = px;
    if constexpr (Squares)
        p = _mm512_mullo_epi32(px, _mm512_add_epi32(_mm512_maskz_slli_epi32(all, px, 12), _mm512_set1_epi32(1)));
    // Inclusive prefix over the 16 lanes in four levels: pairs by a 64-bit shift (no shuffle
    // unit needed), then each group's upper half plus the lower half's last lane, for groups of
    // 4, 8 and 16 lanes.
    p = _mm512_add_epi32(p, _mm512_maskz_slli_epi64(all8, p, 32));
    p = _mm512_add_epi32(p, _mm512_maskz_shuffle_epi32(0xCCCC, p, _MM_PERM_BBBB));
    const __m512i third_level = _mm512_set_epi32(11, 11, 11, 11, 0, 0, 0, 0, 3, 3, 3, 3, 0, 0, 0, 0);
    p = _mm512_add_epi32(p, _mm512_maskz_permutexvar_epi32(0xF0F0, third_level, p));
    p = _mm512_add_epi32(p, _mm512_maskz_permutexvar_epi32(0xFF00, _mm512_set1_epi32(7), p));
    const __m512i total = _mm512_maskz_permutexvar_epi32(all, last, p);  // lanes past `valid` add 0
    const __m512i low12 = _mm512_set1_epi32(0xFFF);
    const __m512i ps = Squares ? _mm512_and_si512(p, low12) : p;
    _mm512_mask_storeu_epi32(out, valid,
                             _mm512_add_epi32(_mm512_maskz_loadu_epi32(valid, above), _mm512_add_epi32(ps, carry)));
    carry = _mm512_add_epi32(carry, Squares ? _mm512_and_si512(total, low12) : total);
    if constexpr (Squares) {
        const __m512i q = _mm512_add_epi32(_mm512_maskz_srli_epi32(all, p, 12), carry_sq);
        carry_sq = _mm512_add_epi32(carry_sq, _mm512_maskz_srli_epi32(all, total, 12));
        if constexpr (std::is_same_v<SqSum, double>) {
            const auto lo = static_cast<__mmask8>(valid & 0xFF), hi = static_cast<__mmask8>(valid >> 8);
            const __m512d d0 = _mm512_maskz_cvtepi32_pd(all8, _mm512_maskz_extracti64x4_epi64(all8, q, 0));
            const __m512d d1 = _mm512_maskz_cvtepi32_pd(all8, _mm512_maskz_extracti64x4_epi64(all8, q, 1));
            _mm512_mask_storeu_pd(out_sq, lo, _mm512_add_pd(_mm512_maskz_loadu_pd(lo, above_sq), d0));
            _mm512_mask_storeu_pd(out_sq + 8, hi, _mm512_add_pd(_mm512_maskz_loadu_pd(hi, above_sq + 8), d1));
        } else {
            _mm512_mask_storeu_epi32(out_sq, valid, _mm512_add_epi32(_mm512_maskz_loadu_epi32(valid, above_sq), q));
        }
    }
}

template <bool Squares, class Sum, class SqSum>
[[VIGIL_TARGET_AVX512_PREFETCHW]] inline void integral_row_u8_avx512(const std::uint8_t* s, int w, const Sum* above,
                                                                     Sum* out, const SqSum* above_sq, SqSum* out_sq,
                                                                     const Sum* next, const SqSum* next_sq) noexcept {
    __m512i carry = _mm512_setzero_si512(), carry_sq = _mm512_setzero_si512();
    // Outputs start at index 1; the first block ends where out + 1 + x is 64-byte aligned (rows
    // of vigil::image are 64-byte aligned, so both outputs align there).
    int x = std::min(w, static_cast<int>(((64 - (reinterpret_cast<std::uintptr_t>(out + 1) & 63)) & 63) / 4));
    if (x > 0)
        integral_block_avx512<Squares, Sum, SqSum>(s, above + 1, out + 1, Squares ? above_sq + 1 : nullptr, Squares ? out_sq + 1 : nullptr,
                                       static_cast<__mmask16>((1u << x) - 1), carry, carry_sq);
#pragma GCC unroll 4
    for (; x + 16 <= w; x += 16) {
        __builtin_prefetch(next + 1 + x, 1, 3);  // the next output row, as in the AVX2 kernel
        if constexpr (Squares) __builtin_prefetch(next_sq + 1 + x, 1, 3), __builtin_prefetch(next_sq + 9 + x, 1, 3);
        integral_block_avx512<Squares, Sum, SqSum>(s + x, above + 1 + x, out + 1 + x, Squares ? above_sq + 1 + x : nullptr,
                                       Squares ? out_sq + 1 + x : nullptr, 0xFFFF, carry, carry_sq);
    }
    if (x < w)
        integral_block_avx512<Squares, Sum, SqSum>(s + x, above + 1 + x, out + 1 + x, Squares ? above_sq + 1 + x : nullptr,
                                       Squares ? out_sq + 1 + x : nullptr,
                                       static_cast<__mmask16>((1u << (w - x)) - 1), carry, carry_sq);
}
#endif

/// Largest width for which the AVX2 kernel's int32 squared row prefix cannot overflow.
inline constexpr int integral_avx2_max_width = 33025;  // 33025 * 255^2 < 2^31

}  // namespace detail

namespace detail {

template <class Src, class Sum>
void integral_sum(image_view<const Src> src, image_view<Sum> sum, simd_path path) {
    start_integrals(src, integral_output<Sum>{sum, largest_value<Src>(), "sum"});
    const int w = src.width();
#if VIGIL_SIMD_X86
    if constexpr (std::is_same_v<Src, std::uint8_t> && is_32bit_sum<Sum>) {
        const bool avx512 = use_avx512(path);
        if (avx512 || use_avx2(path)) {
            for (int y = 0; y < src.height(); ++y) {
                Sum* out = sum.row_ptr(y + 1);
                const Sum* next = y + 2 <= src.height() ? sum.row_ptr(y + 2) : out;  // prefetch target
                out[0] = 0;
                if (avx512)
                    integral_row_u8_avx512<false, Sum, double>(src.row_ptr(y), w, sum.row_ptr(y), out, nullptr, nullptr, next,
                                                               nullptr);
                else
                    integral_row_u8_avx2<false, Sum, double>(src.row_ptr(y), w, sum.row_ptr(y), out, nullptr, nullptr, next,
                                                             nullptr);
            }
            return;
        }
    }
#endif
    if (path == simd_path::avx512) (void)use_avx512(path);  // throws when it is missing
    if (path == simd_path::avx2) (void)use_avx2(path);
    for (int y = 0; y < src.height(); ++y) {
        const Src* s = src.row_ptr(y);
        const Sum* above = sum.row_ptr(y);
        Sum* out = sum.row_ptr(y + 1);
        out[0] = Sum{};
        // Row prefix first (a serial chain), then the vertical add (vectorises): faster than
        // interleaving the two.
        Sum run{};
        for (int x = 0; x < w; ++x) out[x + 1] = run += static_cast<Sum>(s[x]);
        for (int x = 1; x <= w; ++x) out[x] += above[x];
    }
}

}  // namespace detail

/// Upright integral `sum` ((W+1) x (H+1)) of `src`, Eq. 3.4.
template <class Src, class Sum>
void integral(image_view<const Src> src, image_view<Sum> sum) {
    detail::integral_sum(src, sum, detail::simd_path::automatic);
}

namespace detail {

/// With `squares` (optional): the portable path's row buffer for 8- and 16-bit sources, kept by a
/// caller that integrates frame after frame (the cascade detector), so that it is not allocated anew.
template <class Src, class Sum, class SqSum>
void integral_sum_sqsum(image_view<const Src> src, image_view<Sum> sum, image_view<SqSum> sqsum, simd_path path,
                        std::vector<std::int64_t>* squares = nullptr) {
    const double top = largest_value<Src>();
    start_integrals(src, integral_output<Sum>{sum, top, "sum"}, integral_output<SqSum>{sqsum, top * top, "squared sum"});
    const int w = src.width();
#if VIGIL_SIMD_X86
    if constexpr (std::is_same_v<Src, std::uint8_t> && is_32bit_sum<Sum> &&
                  (std::is_same_v<SqSum, double> || std::is_same_v<SqSum, std::uint32_t>)) {
        // A double squared sum needs the row's squared prefix exact in int32; a uint32 one is mod 2^32.
        const bool fits = !std::is_same_v<SqSum, double> || w <= integral_avx2_max_width;
        const bool avx512 = fits && use_avx512(path);
        if (avx512 || (fits && use_avx2(path))) {
            for (int y = 0; y < src.height(); ++y) {
                Sum* out = sum.row_ptr(y + 1);
                SqSum* out_sq = sqsum.row_ptr(y + 1);
                const bool more = y + 2 <= src.height();  // prefetch targets: the next row, or this one
                const Sum* next = more ? sum.row_ptr(y + 2) : out;
                const SqSum* next_sq = more ? sqsum.row_ptr(y + 2) : out_sq;
                out[0] = 0;
                out_sq[0] = 0;
                if (avx512)
                    integral_row_u8_avx512<true, Sum, SqSum>(src.row_ptr(y), w, sum.row_ptr(y), out, sqsum.row_ptr(y), out_sq,
                                                 next, next_sq);
                else
                    integral_row_u8_avx2<true, Sum, SqSum>(src.row_ptr(y), w, sum.row_ptr(y), out, sqsum.row_ptr(y), out_sq, next,
                                               next_sq);
            }
            return;
        }
    }
#endif
    if (path == simd_path::avx512) (void)use_avx512(path);  // throws when it is missing
    if (path == simd_path::avx2) (void)use_avx2(path);
    // For 8- and 16-bit sources a row's squared prefix fits in 64-bit integers: keep the serial
    // chain in integers and convert once per pixel in the vectorisable pass.
    using row_acc = std::conditional_t<std::is_integral_v<Src> && (sizeof(Src) <= 2), std::int64_t, SqSum>;
    std::vector<row_acc> own;
    std::vector<row_acc>* buffer = &own;
    if constexpr (std::is_same_v<row_acc, std::int64_t>)
        if (squares) buffer = squares;
    std::vector<row_acc>& row_squares = *buffer;
    row_squares.assign(static_cast<std::size_t>(w) + 1, row_acc{});
    for (int y = 0; y < src.height(); ++y) {
        const Src* s = src.row_ptr(y);
        const Sum* above = sum.row_ptr(y);
        const SqSum* above_sq = sqsum.row_ptr(y);
        Sum* out = sum.row_ptr(y + 1);
        SqSum* out_sq = sqsum.row_ptr(y + 1);
        out[0] = Sum{};
        out_sq[0] = SqSum{};
        Sum run{};
        row_acc run_sq{};
        for (int x = 0; x < w; ++x) {
            const auto v = s[x];
            out[x + 1] = run += static_cast<Sum>(v);
            row_squares[static_cast<std::size_t>(x) + 1] = run_sq += static_cast<row_acc>(v) * static_cast<row_acc>(v);
        }
        for (int x = 1; x <= w; ++x) {
            out[x] += above[x];
            out_sq[x] = above_sq[x] + static_cast<SqSum>(row_squares[static_cast<std::size_t>(x)]);
        }
    }
}

}  // namespace detail

/// Upright `sum` and squared `sqsum` integrals of `src` in one pass.
template <class Src, class Sum, class SqSum>
void integral(image_view<const Src> src, image_view<Sum> sum, image_view<SqSum> sqsum) {
    detail::integral_sum_sqsum(src, sum, sqsum, detail::simd_path::automatic);
}

namespace detail {

#if VIGIL_SIMD_X86
[[VIGIL_TARGET_AVX2, gnu::always_inline]] inline __m256i avx2_widen8(const std::uint8_t* p) noexcept {
    return _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)));
}
template <class T>
[[VIGIL_TARGET_AVX2, gnu::always_inline]] inline __m256i avx2_load8(const T* p) noexcept {
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
}

/// One row of the tilted recurrence below for 8-bit sources and 32-bit sums, 8 columns at a time
/// (the same additions in the same order as the portable loop: identical values).
template <bool HasAbove, class T>
[[VIGIL_TARGET_AVX2_PREFETCHW]] inline void tilted_row_u8_avx2(const std::uint8_t* s, const std::uint8_t* s_above,
                                                               const T* t_above, T* t, const T* q_prev, const T* q_prev2,
                                                               T* q_now, int w, const T* next) noexcept {
    int x = 1;
    for (; x + 8 <= w; x += 8) {  // columns x .. x+7 < w: all have the Q terms
        __builtin_prefetch(next + x, 1, 3);  // the next output row (see integral_row_u8_avx2)
        __m256i v = _mm256_add_epi32(avx2_load8(t_above + x - 1), avx2_widen8(s + x - 1));
        if constexpr (HasAbove) v = _mm256_add_epi32(v, avx2_widen8(s_above + x - 1));
        v = _mm256_add_epi32(v, _mm256_add_epi32(avx2_load8(q_prev + x + 1), avx2_load8(q_prev2 + x + 1)));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(t + x), v);
    }
    for (; x <= w; ++x) {
        T v = t_above[x - 1] + static_cast<T>(s[x - 1]);
        if constexpr (HasAbove) v += static_cast<T>(s_above[x - 1]);
        if (x < w) v += q_prev[x + 1] + q_prev2[x + 1];
        t[x] = v;
    }
    x = 0;
    for (; x + 8 <= w; x += 8)
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(q_now + x + 1), _mm256_add_epi32(avx2_widen8(s + x), avx2_load8(q_prev + x + 2)));
    for (; x < w; ++x) q_now[x + 1] = static_cast<T>(s[x]) + q_prev[x + 2];
}
#endif

/// With `rows` (optional): the three rows of Q, kept by a caller that integrates frame after frame.
template <class Src, class Tilted>
void tilted_integral(image_view<const Src> src, image_view<Tilted> tilted, simd_path path,
                     std::array<std::vector<Tilted>, 3>* rows = nullptr) {
    start_integrals(src, integral_output<Tilted>{tilted, largest_value<Src>(), "tilted sum"});
    const int w = src.width();
    [[maybe_unused]] bool avx2 = use_avx2(path);
    // q1 = Q(., y-1) and q2 = Q(., y-2) relative to the source row y being folded in; index
    // x + 1 holds column x, index 0 and w + 1 are zero guards.
    std::array<std::vector<Tilted>, 3> own;
    std::array<std::vector<Tilted>, 3>& q = rows ? *rows : own;
    for (auto& r : q) r.assign(static_cast<std::size_t>(w) + 2, Tilted{});
    std::vector<Tilted>& q_prev = q[0];
    std::vector<Tilted>& q_prev2 = q[1];
    std::vector<Tilted>& q_now = q[2];
    for (int y = 0; y < src.height(); ++y) {
        const Src* s = src.row_ptr(y);
        const Src* s_above = y > 0 ? src.row_ptr(y - 1) : nullptr;
        const Tilted* t_above = tilted.row_ptr(y);
        Tilted* t = tilted.row_ptr(y + 1);
        t[0] = w >= 1 ? t_above[1] : Tilted{};
#if VIGIL_SIMD_X86
        if constexpr (std::is_same_v<Src, std::uint8_t> && is_32bit_sum<Tilted>) {
            if (avx2) {
                const Tilted* next = y + 2 <= src.height() ? tilted.row_ptr(y + 2) : t;
                if (s_above)
                    tilted_row_u8_avx2<true>(s, s_above, t_above, t, q_prev.data(), q_prev2.data(), q_now.data(), w,
                                             next);
                else
                    tilted_row_u8_avx2<false>(s, s_above, t_above, t, q_prev.data(), q_prev2.data(), q_now.data(), w,
                                              next);
                std::swap(q_prev2, q_prev);
                std::swap(q_prev, q_now);
                continue;
            }
        }
#endif
        // Row Y = y + 1 needs Q(X, Y-2) = Q(X, y-1) = q_prev and Q(X, Y-3) = Q(X, y-2) = q_prev2.
        for (int x = 1; x <= w; ++x) {
            Tilted v = t_above[x - 1] + static_cast<Tilted>(s[x - 1]);
            if (s_above) v += static_cast<Tilted>(s_above[x - 1]);
            if (x < w) v += q_prev[x + 1] + q_prev2[x + 1];  // Q(X, .) lives at index X + 1
            t[x] = v;
        }
        // Q(x, y) = I(x, y) + Q(x + 1, y - 1).
        for (int x = 0; x < w; ++x) q_now[x + 1] = static_cast<Tilted>(s[x]) + q_prev[x + 2];
        std::swap(q_prev2, q_prev);
        std::swap(q_prev, q_now);
    }
}

}  // namespace detail

/// 45° tilted integral (Eq. 3.6, the rotated summed-area table of Lienhart & Maydt), values
/// identical to cv::integral's `tilted` output. Entry (0, Y) equals entry (1, Y-1): the triangle
/// with its apex just left of the image still covers pixels of column 0 and beyond.
///
/// Recurrence (our derivation, O(W*H), two rows of extra memory): with Q(x, y) the sum along the
/// anti-diagonal from (x, y) up and to the right, Q(x, y) = I(x, y) + Q(x+1, y-1),
///   T(X, Y) = T(X-1, Y-1) + Q(X, Y-2) + Q(X, Y-3) + I(X-1, Y-1) + I(X-1, Y-2),
/// because T(X+1, Y-1) - T(X, Y-2), the two outer anti-diagonals of the triangle, is
/// Q(X, Y-2) + Q(X, Y-3).
template <class Src, class Tilted>
void tilted_integral(image_view<const Src> src, image_view<Tilted> tilted) {
    detail::tilted_integral(src, tilted, detail::simd_path::automatic);
}

/// All three integrals, like cv::integral(src, sum, sqsum, tilted).
template <class Src, class Sum, class SqSum, class Tilted>
void integral(image_view<const Src> src, image_view<Sum> sum, image_view<SqSum> sqsum, image_view<Tilted> tilted) {
    integral(src, sum, sqsum);
    tilted_integral(src, tilted);
}

/// Sum of the source over `r` from its upright integral in 3 additions (Eq. 3.5):
/// S(D) - S(B) - S(C) + S(A) with A..D the corners. `r` must lie inside the source image.
template <class Sum>
[[nodiscard]] constexpr Sum rect_sum(image_view<const Sum> sum, const rect<int>& r) {
    if constexpr (VIGIL_CHECKED) require_inside(r, {0, 0, sum.width() - 1, sum.height() - 1}, "rect_sum");
    const Sum* top = sum.row_ptr(r.y);
    const Sum* bottom = sum.row_ptr(r.y + r.height);
    return bottom[r.x + r.width] - bottom[r.x] - top[r.x + r.width] + top[r.x];
}

/// Sum over the 45° rotated rectangle with top corner (x, y) that extends `width` steps down-right
/// and `height` steps down-left (Lienhart's tilted Haar rectangle, as in OpenCV's cascades):
/// the pixels (u, v) with x + y - 2 < u + v <= x + y + 2*width - 2 and
/// y - x < v - u <= y - x + 2*height. Four look-ups in the tilted integral.
template <class Tilted>
[[nodiscard]] constexpr Tilted tilted_rect_sum(image_view<const Tilted> tilted, const rect<int>& r) {
    const auto at = [&](int X, int Y) { return tilted(X, Y); };
    return at(r.x, r.y) - at(r.x - r.height, r.y + r.height) - at(r.x + r.width, r.y + r.width) +
           at(r.x + r.width - r.height, r.y + r.width + r.height);
}

/// The integrals for owning images and mutable views (see readable_image in core/image.hpp):
/// integral(img, sum_img) as integral(img.cview(), sum_img.view()). For views of the exact types
/// the overloads above are more specialised and chosen.
template <readable_image In, writable_image Sum>
void integral(const In& src, Sum&& sum) {
    integral(as_const_view(src), as_mutable_view(sum));
}
template <readable_image In, writable_image Sum, writable_image SqSum>
void integral(const In& src, Sum&& sum, SqSum&& sqsum) {
    integral(as_const_view(src), as_mutable_view(sum), as_mutable_view(sqsum));
}
template <readable_image In, writable_image Tilted>
void tilted_integral(const In& src, Tilted&& tilted) {
    tilted_integral(as_const_view(src), as_mutable_view(tilted));
}
/// rect_sum and tilted_rect_sum for an owning integral image or a mutable view of one.
template <readable_image Integral>
[[nodiscard]] constexpr auto rect_sum(const Integral& sum, const rect<int>& r) {
    return rect_sum(as_const_view(sum), r);
}
template <readable_image Integral>
[[nodiscard]] constexpr auto tilted_rect_sum(const Integral& tilted, const rect<int>& r) {
    return tilted_rect_sum(as_const_view(tilted), r);
}

/// Owning upright integral and squared integral of an image, with O(1) rectangle statistics.
template <class Sum = std::int32_t, class SqSum = double>
class integral_image {
public:
    integral_image() = default;
    template <class Src>
    explicit integral_image(image_view<const Src> src)
        : sum_(src.width() + 1, src.height() + 1), sqsum_(src.width() + 1, src.height() + 1) {
        integral(src, sum_.view(), sqsum_.view());
    }
    template <class Src>
    explicit integral_image(image_view<Src> src) : integral_image(image_view<const Src>(src)) {}
    template <class Src>
    explicit integral_image(const image<Src>& src) : integral_image(src.cview()) {}

    [[nodiscard]] image_view<const Sum> sum() const noexcept { return sum_.view(); }
    [[nodiscard]] image_view<const SqSum> squared_sum() const noexcept { return sqsum_.view(); }
    [[nodiscard]] extent<int> source_size() const noexcept { return {sum_.width() - 1, sum_.height() - 1}; }

    [[nodiscard]] Sum sum(const rect<int>& r) const {
        require_inside(r, {0, 0, sum_.width() - 1, sum_.height() - 1}, "integral_image::sum");
        return rect_sum(sum(), r);
    }
    [[nodiscard]] SqSum squared_sum(const rect<int>& r) const {
        require_inside(r, {0, 0, sum_.width() - 1, sum_.height() - 1}, "integral_image::squared_sum");
        return rect_sum(squared_sum(), r);
    }
    /// Mean over a non-empty rect (Eq. 3.2 restricted to r).
    [[nodiscard]] double mean(const rect<int>& r) const {
        if (r.empty()) fail("integral_image::mean: empty rect");
        return static_cast<double>(sum(r)) / static_cast<double>(r.area());
    }
    /// Variance over a non-empty rect, E[I^2] - E[I]^2 (Eq. 3.3), never negative.
    [[nodiscard]] double variance(const rect<int>& r) const {
        const double m = mean(r);
        const double v = static_cast<double>(squared_sum(r)) / static_cast<double>(r.area()) - m * m;
        return v > 0.0 ? v : 0.0;
    }

private:
    image<Sum> sum_;
    image<SqSum> sqsum_;
};

}  // namespace vigil::inline VIGIL_ABI
