// Internal: the SIMD helpers of the stereo kernels. They are SSE2 (128-bit) kernels, compiled
// where vigil's one switch VIGIL_SIMD_X86 (vigil/core/detail/simd.hpp) says the x86 kernels are:
// SSE2 is in the x86-64 baseline, so they need no target attribute and no CPU query. Every kernel
// also has a plain C++ twin (template argument Simd = false), which the tests compare with the
// SIMD one value for value.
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

}  // namespace vigil::inline VIGIL_ABI::detail
