// Row kernels of vigil/core/resize.hpp in SSE2 (the x86-64 baseline, no run-time dispatch needed)
// and AVX2 (target attribute, run only where detail::cpu_has_avx2() says so). Each computes exactly
// the integer expression that resize.hpp's portable loops compute, lane by lane; the tests run
// every kernel against cv::resize. Defining VIGIL_NO_SIMD leaves only the portable loops.
//
// Buffer contract: the horizontal kernels write `padded` entries, a multiple of 16 with
// padded >= width; the per-column tables have `padded` entries too, the extra ones pointing at a
// valid pixel pair with zero weights, so every kernel loads and stores whole vectors. The row
// buffers have 16 entries of slack past `padded` (the AVX2 vertical kernels step by 32); the
// vertical kernels store exactly `width` pixels.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/detail/simd.hpp"
#include "vigil/core/pixel.hpp"

namespace vigil::inline VIGIL_ABI::detail {

/// The kernels resize.hpp can run; `automatic` picks AVX2 where the CPU has it, else SSE2, else
/// the portable loops. The tests force each one.
enum class resize_kernel { automatic, portable, sse2, avx2 };

inline constexpr int resize_block = 16;  // entries per padded block (one 16-byte store of pixels)

inline int resize_padded(int width) { return (width + resize_block - 1) / resize_block * resize_block; }

/// The source pixels a vector horizontal pass reads: per destination column the pair
/// s[o], s[o + 1], and per block of 8 columns whether one 16-byte load s[base .. base + 16) holds
/// all eight pairs (then `mask` picks them out with one byte shuffle: the AVX2 kernels use it) or
/// the pairs are gathered one by one (base = -1). The shuffle needs the block's offsets within 14
/// bytes of each other: downscales up to 2:1, and every upscale.
struct resize_columns {
    std::vector<int> offset;               // padded entries
    std::vector<int> block_base;           // padded / 8 entries
    std::vector<std::uint8_t> block_mask;  // 16 per block: indices of s[o], s[o + 1] in the load

    /// Fills the block plan from `offset` for source rows of `width` pixels.
    void plan(int width) {
        const std::size_t blocks = offset.size() / 8;
        block_base.assign(blocks, -1);
        block_mask.assign(blocks * 16, 0);
        for (std::size_t b = 0; b < blocks; ++b) {
            const auto first = offset.begin() + static_cast<std::ptrdiff_t>(8 * b);
            const int lo = *std::min_element(first, first + 8), hi = *std::max_element(first, first + 8);
            if (hi + 1 - lo > 15 || lo + 16 > width) continue;
            block_base[b] = lo;
            for (std::size_t j = 0; j < 8; ++j) {
                block_mask[16 * b + 2 * j] = static_cast<std::uint8_t>(offset[8 * b + j] - lo);
                block_mask[16 * b + 2 * j + 1] = static_cast<std::uint8_t>(offset[8 * b + j] + 1 - lo);
            }
        }
    }
};

#if VIGIL_SIMD_X86

/// The two bytes s[o], s[o + 1] as one 16-bit lane (s[o] low), loaded without aliasing issues.
inline int load_pair(const gray8* s, int o) {
    std::uint16_t v;
    std::memcpy(&v, s + o, 2);
    return v;
}

/// Eight pixel pairs (s[ofs[i]], s[ofs[i] + 1]), i = 0..7, as 16-bit lanes.
inline __m128i gather_pairs_sse2(const gray8* s, const int* ofs) {
    __m128i v = _mm_cvtsi32_si128(load_pair(s, ofs[0]));
    v = _mm_insert_epi16(v, load_pair(s, ofs[1]), 1);
    v = _mm_insert_epi16(v, load_pair(s, ofs[2]), 2);
    v = _mm_insert_epi16(v, load_pair(s, ofs[3]), 3);
    v = _mm_insert_epi16(v, load_pair(s, ofs[4]), 4);
    v = _mm_insert_epi16(v, load_pair(s, ofs[5]), 5);
    v = _mm_insert_epi16(v, load_pair(s, ofs[6]), 6);
    v = _mm_insert_epi16(v, load_pair(s, ofs[7]), 7);
    return v;
}

/// INTER_LINEAR horizontal pass: out[i] = (s[o] * alpha[2i] + s[o + 1] * alpha[2i + 1]) >> 4,
/// o = ofs[i], the 32-bit sum of the portable loop already shifted as the vertical pass uses it
/// (at most 255 * 2048 >> 4 = 32640: fits int16). `alpha` is interleaved (a0, a1) per column.
inline void linear_hrow_sse2(const gray8* s, const resize_columns& c, const std::int16_t* alpha, std::int16_t* out,
                             int padded) {
    const __m128i zero = _mm_setzero_si128();
    for (int i = 0; i < padded; i += 8) {
        const __m128i v = gather_pairs_sse2(s, c.offset.data() + i);
        const __m128i lo = _mm_unpacklo_epi8(v, zero);  // s[o0], s[o0+1], s[o1], ... as int16
        const __m128i hi = _mm_unpackhi_epi8(v, zero);
        const __m128i a = _mm_madd_epi16(lo, _mm_loadu_si128(reinterpret_cast<const __m128i*>(alpha + 2 * i)));
        const __m128i b = _mm_madd_epi16(hi, _mm_loadu_si128(reinterpret_cast<const __m128i*>(alpha + 2 * i + 8)));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i),
                         _mm_packs_epi32(_mm_srai_epi32(a, 4), _mm_srai_epi32(b, 4)));
    }
}

/// Stores the 16 bytes `v` at d[x..x+16) when x + 16 <= width, otherwise only d[x..width).
inline void store_tail_sse2(gray8* d, int x, int width, __m128i v) {
    if (x + 16 <= width) {
        _mm_storeu_si128(reinterpret_cast<__m128i*>(d + x), v);
    } else {
        alignas(16) gray8 tmp[16];
        _mm_store_si128(reinterpret_cast<__m128i*>(tmp), v);
        std::memcpy(d + x, tmp, static_cast<std::size_t>(width - x));
    }
}

/// INTER_LINEAR vertical pass: d[x] = (((b0 * h0[x]) >> 16) + ((b1 * h1[x]) >> 16) + 2) >> 2.
inline void linear_vrow_sse2(const std::int16_t* h0, const std::int16_t* h1, int b0, int b1, gray8* d, int width) {
    const __m128i w0 = _mm_set1_epi16(static_cast<std::int16_t>(b0)), w1 = _mm_set1_epi16(static_cast<std::int16_t>(b1));
    const __m128i two = _mm_set1_epi16(2);
    for (int x = 0; x < width; x += 16) {
        const auto* p0 = reinterpret_cast<const __m128i*>(h0 + x);
        const auto* p1 = reinterpret_cast<const __m128i*>(h1 + x);
        __m128i a = _mm_add_epi16(_mm_mulhi_epi16(_mm_loadu_si128(p0), w0), _mm_mulhi_epi16(_mm_loadu_si128(p1), w1));
        __m128i b = _mm_add_epi16(_mm_mulhi_epi16(_mm_loadu_si128(p0 + 1), w0), _mm_mulhi_epi16(_mm_loadu_si128(p1 + 1), w1));
        a = _mm_srai_epi16(_mm_add_epi16(a, two), 2);
        b = _mm_srai_epi16(_mm_add_epi16(b, two), 2);
        store_tail_sse2(d, x, width, _mm_packus_epi16(a, b));
    }
}

/// INTER_LINEAR_EXACT horizontal pass: out[i] = w0[i] * s[o] + w1[i] * s[o + 1] (< 2^16, so the
/// 16-bit lane products and sum are exact).
inline void exact_hrow_sse2(const gray8* s, const resize_columns& c, const std::uint16_t* w0, const std::uint16_t* w1,
                            std::uint16_t* out, int padded) {
    const __m128i low = _mm_set1_epi16(0xff);
    for (int i = 0; i < padded; i += 8) {
        const __m128i v = gather_pairs_sse2(s, c.offset.data() + i);
        const __m128i a = _mm_and_si128(v, low), b = _mm_srli_epi16(v, 8);
        const __m128i r = _mm_add_epi16(_mm_mullo_epi16(a, _mm_loadu_si128(reinterpret_cast<const __m128i*>(w0 + i))),
                                        _mm_mullo_epi16(b, _mm_loadu_si128(reinterpret_cast<const __m128i*>(w1 + i))));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), r);
    }
}

/// (h0 * w0 + h1 * w1 + 2^15) >> 16 for eight unsigned 16-bit lanes: pmaddwd multiplies signed
/// lanes, so h - 2^15 goes in and 2^15 * (w0 + w1) comes back in the constant.
inline __m128i exact_v8_sse2(__m128i h0, __m128i h1, __m128i w, __m128i bias) {
    const __m128i flip = _mm_set1_epi16(static_cast<std::int16_t>(0x8000));
    h0 = _mm_xor_si128(h0, flip);
    h1 = _mm_xor_si128(h1, flip);
    const __m128i a = _mm_srli_epi32(_mm_add_epi32(_mm_madd_epi16(_mm_unpacklo_epi16(h0, h1), w), bias), 16);
    const __m128i b = _mm_srli_epi32(_mm_add_epi32(_mm_madd_epi16(_mm_unpackhi_epi16(h0, h1), w), bias), 16);
    return _mm_packs_epi32(a, b);  // <= 255
}

/// INTER_LINEAR_EXACT vertical pass: d[x] = (h0[x] * w0 + h1[x] * w1 + 2^15) >> 16.
inline void exact_vrow_sse2(const std::uint16_t* h0, const std::uint16_t* h1, int w0, int w1, gray8* d, int width) {
    const __m128i w = _mm_set1_epi32(w0 | (w1 << 16));
    const __m128i bias = _mm_set1_epi32(32768 * (w0 + w1) + 32768);
    for (int x = 0; x < width; x += 16) {
        const auto* p0 = reinterpret_cast<const __m128i*>(h0 + x);
        const auto* p1 = reinterpret_cast<const __m128i*>(h1 + x);
        const __m128i a = exact_v8_sse2(_mm_loadu_si128(p0), _mm_loadu_si128(p1), w, bias);
        const __m128i b = exact_v8_sse2(_mm_loadu_si128(p0 + 1), _mm_loadu_si128(p1 + 1), w, bias);
        store_tail_sse2(d, x, width, _mm_packus_epi16(a, b));
    }
}

/// INTER_LINEAR_EXACT rows above the first / below the last source centre: d[x] = (h[x] + 128) >> 8.
inline void exact_copy_row_sse2(const std::uint16_t* h, gray8* d, int width) {
    const __m128i half = _mm_set1_epi16(128);
    for (int x = 0; x < width; x += 16) {
        const auto* p = reinterpret_cast<const __m128i*>(h + x);
        const __m128i a = _mm_srli_epi16(_mm_add_epi16(_mm_loadu_si128(p), half), 8);
        const __m128i b = _mm_srli_epi16(_mm_add_epi16(_mm_loadu_si128(p + 1), half), 8);
        store_tail_sse2(d, x, width, _mm_packus_epi16(a, b));
    }
}

/// The eight pixel pairs of columns i..i+7 as 16-bit lanes: one load and one byte shuffle where
/// the plan allows it, else gathered.
[[VIGIL_TARGET_AVX2, gnu::always_inline]] inline __m128i pairs8_avx2(const gray8* s, const resize_columns& c, int i) {
    const int base = c.block_base[static_cast<std::size_t>(i / 8)];
    if (base >= 0)
        return _mm_shuffle_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(s + base)),
                                _mm_loadu_si128(reinterpret_cast<const __m128i*>(c.block_mask.data() + 2 * i)));
    return gather_pairs_sse2(s, c.offset.data() + i);
}

/// Sixteen pixel pairs, columns i..i+7 in the low 128-bit lane and i+8..i+15 in the high one.
[[VIGIL_TARGET_AVX2, gnu::always_inline]] inline __m256i pairs16_avx2(const gray8* s, const resize_columns& c, int i) {
    return _mm256_inserti128_si256(_mm256_castsi128_si256(pairs8_avx2(s, c, i)), pairs8_avx2(s, c, i + 8), 1);
}

/// linear_hrow_sse2, sixteen columns per step.
[[VIGIL_TARGET_AVX2]] inline void linear_hrow_avx2(const gray8* s, const resize_columns& c,
                                                     const std::int16_t* alpha, std::int16_t* out, int padded) {
    for (int i = 0; i < padded; i += 16) {
        const __m256i v = pairs16_avx2(s, c, i);
        const __m256i lo = _mm256_cvtepu8_epi16(_mm256_castsi256_si128(v));       // columns i..i+7
        const __m256i hi = _mm256_cvtepu8_epi16(_mm256_extracti128_si256(v, 1));  // columns i+8..i+15
        const __m256i a = _mm256_madd_epi16(lo, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(alpha + 2 * i)));
        const __m256i b = _mm256_madd_epi16(hi, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(alpha + 2 * i + 16)));
        const __m256i packed = _mm256_packs_epi32(_mm256_srai_epi32(a, 4), _mm256_srai_epi32(b, 4));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), _mm256_permute4x64_epi64(packed, 0xD8));
    }
}

/// Stores the 32 bytes `v` at d[x..x+32) when x + 32 <= width, otherwise only d[x..width).
[[VIGIL_TARGET_AVX2, gnu::always_inline]] inline void store_tail_avx2(gray8* d, int x, int width, __m256i v) {
    if (x + 32 <= width) {
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(d + x), v);
    } else {
        alignas(32) gray8 tmp[32];
        _mm256_store_si256(reinterpret_cast<__m256i*>(tmp), v);
        std::memcpy(d + x, tmp, static_cast<std::size_t>(width - x));
    }
}

/// The sixteen 16-bit lanes of a and of b as 32 bytes in order (packus works per 128-bit lane).
[[VIGIL_TARGET_AVX2, gnu::always_inline]] inline __m256i pack_bytes_avx2(__m256i a, __m256i b) {
    return _mm256_permute4x64_epi64(_mm256_packus_epi16(a, b), 0xD8);
}

/// linear_vrow_sse2, 32 columns per step (the buffers are padded to 16: the last step may read
/// 16 entries past `padded`, so the callers allocate resize_block extra entries).
[[VIGIL_TARGET_AVX2]] inline void linear_vrow_avx2(const std::int16_t* h0, const std::int16_t* h1, int b0, int b1,
                                                     gray8* d, int width) {
    const __m256i w0 = _mm256_set1_epi16(static_cast<std::int16_t>(b0));
    const __m256i w1 = _mm256_set1_epi16(static_cast<std::int16_t>(b1));
    const __m256i two = _mm256_set1_epi16(2);
    for (int x = 0; x < width; x += 32) {
        const auto* p0 = reinterpret_cast<const __m256i*>(h0 + x);
        const auto* p1 = reinterpret_cast<const __m256i*>(h1 + x);
        __m256i a = _mm256_add_epi16(_mm256_mulhi_epi16(_mm256_loadu_si256(p0), w0),
                                     _mm256_mulhi_epi16(_mm256_loadu_si256(p1), w1));
        __m256i b = _mm256_add_epi16(_mm256_mulhi_epi16(_mm256_loadu_si256(p0 + 1), w0),
                                     _mm256_mulhi_epi16(_mm256_loadu_si256(p1 + 1), w1));
        a = _mm256_srai_epi16(_mm256_add_epi16(a, two), 2);
        b = _mm256_srai_epi16(_mm256_add_epi16(b, two), 2);
        store_tail_avx2(d, x, width, pack_bytes_avx2(a, b));
    }
}

/// exact_hrow_sse2, sixteen columns per step.
[[VIGIL_TARGET_AVX2]] inline void exact_hrow_avx2(const gray8* s, const resize_columns& c,
                                                    const std::uint16_t* w0, const std::uint16_t* w1,
                                                    std::uint16_t* out, int padded) {
    const __m256i low = _mm256_set1_epi16(0xff);
    for (int i = 0; i < padded; i += 16) {
        const __m256i v = pairs16_avx2(s, c, i);
        const __m256i a = _mm256_and_si256(v, low), b = _mm256_srli_epi16(v, 8);
        const __m256i r =
            _mm256_add_epi16(_mm256_mullo_epi16(a, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(w0 + i))),
                             _mm256_mullo_epi16(b, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(w1 + i))));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), r);
    }
}

/// exact_v8_sse2 for sixteen lanes (the result's order within each 128-bit lane is kept).
[[VIGIL_TARGET_AVX2, gnu::always_inline]] inline __m256i exact_v16_avx2(__m256i h0, __m256i h1, __m256i w, __m256i bias) {
    const __m256i flip = _mm256_set1_epi16(static_cast<std::int16_t>(0x8000));
    h0 = _mm256_xor_si256(h0, flip);
    h1 = _mm256_xor_si256(h1, flip);
    const __m256i a =
        _mm256_srli_epi32(_mm256_add_epi32(_mm256_madd_epi16(_mm256_unpacklo_epi16(h0, h1), w), bias), 16);
    const __m256i b =
        _mm256_srli_epi32(_mm256_add_epi32(_mm256_madd_epi16(_mm256_unpackhi_epi16(h0, h1), w), bias), 16);
    return _mm256_packs_epi32(a, b);  // unpack and pack are both per 128-bit lane: order restored
}

/// exact_vrow_sse2, 32 columns per step (reads up to 16 entries past `padded`, see linear_vrow_avx2).
[[VIGIL_TARGET_AVX2]] inline void exact_vrow_avx2(const std::uint16_t* h0, const std::uint16_t* h1, int w0, int w1,
                                                    gray8* d, int width) {
    const __m256i w = _mm256_set1_epi32(w0 | (w1 << 16));
    const __m256i bias = _mm256_set1_epi32(32768 * (w0 + w1) + 32768);
    for (int x = 0; x < width; x += 32) {
        const auto* p0 = reinterpret_cast<const __m256i*>(h0 + x);
        const auto* p1 = reinterpret_cast<const __m256i*>(h1 + x);
        const __m256i a = exact_v16_avx2(_mm256_loadu_si256(p0), _mm256_loadu_si256(p1), w, bias);
        const __m256i b = exact_v16_avx2(_mm256_loadu_si256(p0 + 1), _mm256_loadu_si256(p1 + 1), w, bias);
        store_tail_avx2(d, x, width, pack_bytes_avx2(a, b));
    }
}

/// exact_copy_row_sse2, 32 columns per step (reads up to 16 entries past `padded`).
[[VIGIL_TARGET_AVX2]] inline void exact_copy_row_avx2(const std::uint16_t* h, gray8* d, int width) {
    const __m256i half = _mm256_set1_epi16(128);
    for (int x = 0; x < width; x += 32) {
        const auto* p = reinterpret_cast<const __m256i*>(h + x);
        const __m256i a = _mm256_srli_epi16(_mm256_add_epi16(_mm256_loadu_si256(p), half), 8);
        const __m256i b = _mm256_srli_epi16(_mm256_add_epi16(_mm256_loadu_si256(p + 1), half), 8);
        store_tail_avx2(d, x, width, pack_bytes_avx2(a, b));
    }
}


#endif  // VIGIL_SIMD_X86

}  // namespace vigil::inline VIGIL_ABI::detail
