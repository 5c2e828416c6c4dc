// The AVX2 row scanner of the cascade engine: eight neighbouring window positions at once, every
// lane doing exactly the scalar arithmetic (int32 box sums, float feature values, double stage
// sums, IEEE sqrt and division), so the result is bit-identical to the scalar path. Compiled with
// target("avx2") (no FMA: no contraction can change a rounding) and used only when the CPU has
// AVX2. OpenCV's skip rule (the position after a window rejected by stage 0 is not evaluated) is
// resolved lane by lane after stage 0; later stages run on the lanes still alive.
#pragma once

#include <cstdint>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/detail/simd.hpp"

#if VIGIL_SIMD_X86

namespace vigil::inline VIGIL_ABI::detail::cascade_engine {

struct program;
struct level;
struct raw_list;

namespace avx2 {

/// Eight lanes w[o + k * step], k = 0..7, for step 1 or 2.
[[VIGIL_TARGET_AVX2]] inline __m256i lanes(const std::uint32_t* w, std::int32_t o, int step) noexcept {
    const std::uint32_t* p = w + o;
    if (step == 1) return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
    const __m256 a = _mm256_castsi256_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)));
    const __m256 b = _mm256_castsi256_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + 8)));
    const __m256 even = _mm256_shuffle_ps(a, b, _MM_SHUFFLE(2, 0, 2, 0));  // a0 a2 b0 b2 | a4 a6 b4 b6
    return _mm256_permute4x64_epi64(_mm256_castps_si256(even), _MM_SHUFFLE(3, 1, 2, 0));
}

[[VIGIL_TARGET_AVX2]] inline __m256i box(const std::uint32_t* w, const std::int32_t* o, int step) noexcept {
    return _mm256_add_epi32(_mm256_sub_epi32(_mm256_sub_epi32(lanes(w, o[0], step), lanes(w, o[1], step)), lanes(w, o[2], step)),
                            lanes(w, o[3], step));
}

struct doubles {
    __m256d lo, hi;
};

/// Splits an 8 x 32-bit mask into two 4 x 64-bit masks.
[[VIGIL_TARGET_AVX2]] inline doubles widen_mask(__m256i m) noexcept {
    return {_mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm256_castsi256_si128(m))),
            _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm256_extracti128_si256(m, 1)))};
}

/// t += mask ? left : right, per lane, in double.
[[VIGIL_TARGET_AVX2]] inline void accumulate(doubles& t, __m256i mask, double left, double right) noexcept {
    const doubles m = widen_mask(mask);
    const __m256d l = _mm256_set1_pd(left), r = _mm256_set1_pd(right);
    t.lo = _mm256_add_pd(t.lo, _mm256_blendv_pd(r, l, m.lo));
    t.hi = _mm256_add_pd(t.hi, _mm256_blendv_pd(r, l, m.hi));
}

[[VIGIL_TARGET_AVX2]] inline unsigned below(const doubles& t, double threshold) noexcept {
    const __m256d th = _mm256_set1_pd(threshold);
    return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(t.lo, th, _CMP_LT_OQ))) |
           (static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(t.hi, th, _CMP_LT_OQ))) << 4);
}

[[VIGIL_TARGET_AVX2]] inline __m256d uint_to_double(__m128i v) noexcept {
    const __m128i flipped = _mm_xor_si128(v, _mm_set1_epi32(static_cast<int>(0x80000000u)));
    return _mm256_add_pd(_mm256_cvtepi32_pd(flipped), _mm256_set1_pd(2147483648.0));
}

}  // namespace avx2
}  // namespace vigil::inline VIGIL_ABI::detail::cascade_engine

#endif
