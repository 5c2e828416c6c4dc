// Internal: the SIMD helpers of the stereo kernels, compiled where vigil's one switch
// VIGIL_SIMD_X86 (vigil/core/detail/simd.hpp) says the x86 kernels are. The SSE2 (128-bit) ones
// need no target attribute and no CPU query (SSE2 is in the x86-64 baseline); the AVX2 ones carry
// VIGIL_TARGET_AVX2 and run only where cpu_has_avx2() says so. Every kernel also has a plain C++
// twin, which the tests compare with the SIMD ones value for value.
#pragma once

#include <cstdint>

#include "vigil/core/config.hpp"
#include "vigil/core/detail/simd.hpp"

namespace vigil::inline VIGIL_ABI::detail {

/// True when the SSE2 kernels are compiled in.
inline constexpr bool stereo_simd = VIGIL_SIMD_X86 != 0;

/// Number of set bits, without relying on a POPCNT instruction (the x86-64 baseline has none).
[[nodiscard]] constexpr int popcount64(std::uint64_t v) noexcept {
    v = v - ((v >> 1) & 0x5555555555555555ULL);
    v = (v & 0x3333333333333333ULL) + ((v >> 2) & 0x3333333333333333ULL);
    v = (v + (v >> 4)) & 0x0f0f0f0f0f0f0f0fULL;
    return static_cast<int>((v * 0x0101010101010101ULL) >> 56);
}

#if VIGIL_SIMD_X86
/// Population count of each 64-bit lane, in the low 16 bits of that lane (SWAR + psadbw).
inline __m128i popcount_epi64(__m128i v) noexcept {
    const __m128i m1 = _mm_set1_epi8(0x55), m2 = _mm_set1_epi8(0x33), m4 = _mm_set1_epi8(0x0f);
    v = _mm_sub_epi8(v, _mm_and_si128(_mm_srli_epi64(v, 1), m1));
    v = _mm_add_epi8(_mm_and_si128(v, m2), _mm_and_si128(_mm_srli_epi64(v, 2), m2));
    v = _mm_and_si128(_mm_add_epi8(v, _mm_srli_epi64(v, 4)), m4);
    return _mm_sad_epu8(v, _mm_setzero_si128());
}
/// Eight such per-lane counts (four vectors of two) packed into eight 16-bit words, in order.
inline __m128i pack_counts(__m128i a, __m128i b, __m128i c, __m128i d) noexcept {
    // a = [c0, 0, c1, 0] as 32-bit words -> packs: [c0, 0, c1, 0, c2, 0, c3, 0] as 16-bit words,
    // which as 32-bit words is [c0, c1, c2, c3]; a second packs gives the 16-bit counts in order.
    const __m128i ab = _mm_packs_epi32(a, b), cd = _mm_packs_epi32(c, d);
    return _mm_packs_epi32(ab, cd);
}
#endif

// --- Lane types of the SGM kernels (vigil/stereo/sgm.hpp) -----------------------------------
// The path-cost recurrence is written once, as templates over a lane type: sgm_lanes1 (one
// disparity at a time, plain C++, the portable twin), sgm_lanes8 (SSE2, eight 16-bit lanes, the
// x86-64 baseline) and sgm_lanes16 (AVX2, sixteen lanes, run where cpu_has_avx2()). Every
// operation is integer arithmetic that stays inside int16 for path costs and is taken mod 2^16
// for the sums, so all three give the same numbers. As in haar/detail/scan_avx2.hpp the AVX2
// operations are `inline` functions with the AVX2 target (not always_inline) and the shared
// templates are always_inline, so they expand inside the AVX2 entry point first.

/// One disparity per lane, the portable implementation.
struct sgm_lanes1 {
    static constexpr int lanes = 1;
    int v;
    static sgm_lanes1 splat(int a) noexcept { return {a}; }
    static sgm_lanes1 costs(const std::uint8_t* c) noexcept { return {c[0]}; }
    static sgm_lanes1 load(const std::int16_t* p) noexcept { return {p[0]}; }
    static void store(std::int16_t* p, sgm_lanes1 a) noexcept { p[0] = static_cast<std::int16_t>(a.v); }
    static sgm_lanes1 load_sum(const std::uint16_t* p) noexcept { return {p[0]}; }
    static void store_sum(std::uint16_t* p, sgm_lanes1 a) noexcept { p[0] = static_cast<std::uint16_t>(a.v); }
    /// store_sum to a block aligned to the lanes that is not read again soon (the first pass's
    /// sums): the vector forms write around the caches (no read of the line before the write).
    static void stream_sum(std::uint16_t* p, sgm_lanes1 a) noexcept { p[0] = static_cast<std::uint16_t>(a.v); }
    static sgm_lanes1 add(sgm_lanes1 a, sgm_lanes1 b) noexcept { return {a.v + b.v}; }
    static sgm_lanes1 sub(sgm_lanes1 a, sgm_lanes1 b) noexcept { return {a.v - b.v}; }
    static sgm_lanes1 min(sgm_lanes1 a, sgm_lanes1 b) noexcept { return {a.v < b.v ? a.v : b.v}; }
    /// Lanes at and beyond `valid` set to `value` (never needed for one lane).
    static sgm_lanes1 tail(sgm_lanes1 a, int /*valid*/, int /*value*/) noexcept { return a; }
    static int minimum(sgm_lanes1 a) noexcept { return a.v; }
    /// First index of the smallest of s[0 .. count). The vector forms scan s[0 .. end), `count`
    /// rounded up to their lanes, whose padding holds 0xffff, above every total.
    static int first_minimum(const std::uint16_t* s, int count, int /*padded*/) noexcept {
        int best = 0;
        for (int i = 1; i < count; ++i)
            if (s[i] < s[best]) best = i;
        return best;
    }
};

#if VIGIL_SIMD_X86
/// Eight disparities, SSE2.
struct sgm_lanes8 {
    static constexpr int lanes = 8;
    __m128i v;
    static sgm_lanes8 splat(int a) noexcept { return {_mm_set1_epi16(static_cast<short>(a))}; }
    static sgm_lanes8 costs(const std::uint8_t* c) noexcept {
        return {_mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(c)), _mm_setzero_si128())};
    }
    static sgm_lanes8 load(const std::int16_t* p) noexcept { return {_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))}; }
    static void store(std::int16_t* p, sgm_lanes8 a) noexcept { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), a.v); }
    static sgm_lanes8 load_sum(const std::uint16_t* p) noexcept {
        return {_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))};
    }
    static void store_sum(std::uint16_t* p, sgm_lanes8 a) noexcept { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), a.v); }
    static void stream_sum(std::uint16_t* p, sgm_lanes8 a) noexcept { _mm_stream_si128(reinterpret_cast<__m128i*>(p), a.v); }
    static sgm_lanes8 add(sgm_lanes8 a, sgm_lanes8 b) noexcept { return {_mm_add_epi16(a.v, b.v)}; }
    static sgm_lanes8 sub(sgm_lanes8 a, sgm_lanes8 b) noexcept { return {_mm_sub_epi16(a.v, b.v)}; }
    static sgm_lanes8 min(sgm_lanes8 a, sgm_lanes8 b) noexcept { return {_mm_min_epi16(a.v, b.v)}; }
    static sgm_lanes8 tail(sgm_lanes8 a, int valid, int value) noexcept {
        const __m128i beyond = _mm_cmpgt_epi16(_mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7), _mm_set1_epi16(static_cast<short>(valid - 1)));
        return {_mm_or_si128(_mm_and_si128(beyond, _mm_set1_epi16(static_cast<short>(value))), _mm_andnot_si128(beyond, a.v))};
    }
    /// The smallest lane (lanes hold non-negative values).
    static int minimum(sgm_lanes8 a) noexcept {
        __m128i m = _mm_min_epi16(a.v, _mm_srli_si128(a.v, 8));
        m = _mm_min_epi16(m, _mm_srli_si128(m, 4));
        m = _mm_min_epi16(m, _mm_srli_si128(m, 2));
        return _mm_cvtsi128_si32(m) & 0xffff;
    }
    /// The smallest total (unsigned, through a sign flip), then its first lane by comparison.
    static int first_minimum(const std::uint16_t* s, int /*count*/, int end) noexcept {
        const __m128i flip = _mm_set1_epi16(static_cast<short>(0x8000));
        __m128i m = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(s)), flip);
        for (int i = 8; i < end; i += 8)
            m = _mm_min_epi16(m, _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(s + i)), flip));
        m = _mm_min_epi16(m, _mm_srli_si128(m, 8));
        m = _mm_min_epi16(m, _mm_srli_si128(m, 4));
        m = _mm_min_epi16(m, _mm_srli_si128(m, 2));
        const __m128i smallest = _mm_xor_si128(_mm_set1_epi16(static_cast<short>(_mm_cvtsi128_si32(m))), flip);
        for (int i = 0;; i += 8) {
            const __m128i eq = _mm_cmpeq_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(s + i)), smallest);
            if (const unsigned bits = static_cast<unsigned>(_mm_movemask_epi8(eq))) return i + __builtin_ctz(bits) / 2;
        }
    }
};

/// Sixteen disparities, AVX2.
struct sgm_lanes16 {
    static constexpr int lanes = 16;
    __m256i v;
    [[VIGIL_TARGET_AVX2]] static sgm_lanes16 splat(int a) noexcept { return {_mm256_set1_epi16(static_cast<short>(a))}; }
    [[VIGIL_TARGET_AVX2]] static sgm_lanes16 costs(const std::uint8_t* c) noexcept {
        return {_mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(c)))};
    }
    [[VIGIL_TARGET_AVX2]] static sgm_lanes16 load(const std::int16_t* p) noexcept {
        return {_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p))};
    }
    [[VIGIL_TARGET_AVX2]] static void store(std::int16_t* p, sgm_lanes16 a) noexcept {
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), a.v);
    }
    [[VIGIL_TARGET_AVX2]] static sgm_lanes16 load_sum(const std::uint16_t* p) noexcept {
        return {_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p))};
    }
    [[VIGIL_TARGET_AVX2]] static void store_sum(std::uint16_t* p, sgm_lanes16 a) noexcept {
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), a.v);
    }
    [[VIGIL_TARGET_AVX2]] static void stream_sum(std::uint16_t* p, sgm_lanes16 a) noexcept {
        _mm256_stream_si256(reinterpret_cast<__m256i*>(p), a.v);
    }
    [[VIGIL_TARGET_AVX2]] static sgm_lanes16 add(sgm_lanes16 a, sgm_lanes16 b) noexcept { return {_mm256_add_epi16(a.v, b.v)}; }
    [[VIGIL_TARGET_AVX2]] static sgm_lanes16 sub(sgm_lanes16 a, sgm_lanes16 b) noexcept { return {_mm256_sub_epi16(a.v, b.v)}; }
    [[VIGIL_TARGET_AVX2]] static sgm_lanes16 min(sgm_lanes16 a, sgm_lanes16 b) noexcept { return {_mm256_min_epi16(a.v, b.v)}; }
    [[VIGIL_TARGET_AVX2]] static sgm_lanes16 tail(sgm_lanes16 a, int valid, int value) noexcept {
        const __m256i lane = _mm256_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
        const __m256i beyond = _mm256_cmpgt_epi16(lane, _mm256_set1_epi16(static_cast<short>(valid - 1)));
        return {_mm256_blendv_epi8(a.v, _mm256_set1_epi16(static_cast<short>(value)), beyond)};
    }
    /// The smallest lane (lanes hold non-negative values): SSE4.1's minpos, part of AVX2's set.
    [[VIGIL_TARGET_AVX2]] static int minimum(sgm_lanes16 a) noexcept {
        const __m128i m = _mm_min_epu16(_mm256_castsi256_si128(a.v), _mm256_extracti128_si256(a.v, 1));
        return _mm_cvtsi128_si32(_mm_minpos_epu16(m)) & 0xffff;
    }
    /// The smallest total by a vector minimum, then its first lane by comparison.
    [[VIGIL_TARGET_AVX2]] static int first_minimum(const std::uint16_t* s, int /*count*/, int end) noexcept {
        __m256i m = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s));
        for (int i = 16; i < end; i += 16)
            m = _mm256_min_epu16(m, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s + i)));
        const __m128i half = _mm_min_epu16(_mm256_castsi256_si128(m), _mm256_extracti128_si256(m, 1));
        const __m256i smallest = _mm256_broadcastw_epi16(_mm_minpos_epu16(half));
        for (int i = 0;; i += 16) {
            const __m256i eq = _mm256_cmpeq_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(s + i)), smallest);
            if (const unsigned bits = static_cast<unsigned>(_mm256_movemask_epi8(eq))) return i + __builtin_ctz(bits) / 2;
        }
    }
};
#endif

}  // namespace vigil::inline VIGIL_ABI::detail
