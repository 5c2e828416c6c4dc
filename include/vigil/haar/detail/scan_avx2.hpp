// The eight-window lanes of the cascade engine (vigil/haar/detect.hpp). The engine's arithmetic,
// the feature values (feature.hpp), the variance normalisation and the stump sums (detect.hpp),
// is written once, as templates over a lane type: detect.hpp instantiates them with plain numbers
// for one window, and with the types here for eight neighbouring windows at once: int32 box sums
// (i32x8; u32x8 for the squared plane, mod 2^32), float feature values (f32x8), double stage sums
// (f64x8) and comparison masks (mask8). Every operation is the scalar one, lane by lane (IEEE
// float and double, the products unfused), so both paths give bit-identical results.
//
// Compiled for AVX2 without FMA (VIGIL_TARGET_AVX2, core/detail/simd.hpp), run only where the CPU
// has AVX2. The operations are `inline` functions with that target, deliberately not always_inline:
// GCC and clang reject an always_inline function with a target inside a function without it, and
// the shared templates have no target of their own. The templates are always_inline, so they are
// expanded inside the AVX2 scanner first and the operations then inlined into it (at -O0 they
// are calls from AVX2 code to AVX2 code, so the vector arguments cross no ABI boundary). For the
// same reason the shared templates take no lambdas that return these types.
#pragma once

#include <cstdint>

#include "vigil/core/config.hpp"
#include "vigil/core/detail/simd.hpp"

#if VIGIL_SIMD_X86

namespace vigil::inline VIGIL_ABI::detail::cascade_engine::avx2 {

struct u32x8 {
    __m256i v;  // eight integral entries or box sums, uint32 (mod 2^32)
};
struct i32x8 {
    __m256i v;  // eight box sums as OpenCV's int, or eight LBP codes
};
struct f32x8 {
    __m256 v;  // eight feature values
};
struct f64x8 {
    __m256d lo, hi;  // eight double sums: windows 0-3 and 4-7
};
struct mask8 {
    __m256i v;  // all ones in the lanes where a comparison holds
};

/// Eight windows at once: those whose top-left integral entries are w, w + 1, ..., w + 7 (the
/// planes at step 1, or the planes split by column parity at step 2: windows x, x + 2, ...).
struct eight_windows {
    const std::uint32_t* w;
    using floats = f32x8;
    using doubles = f64x8;
    using ints = i32x8;
    /// The eight entries at offset o from each window's top-left entry.
    [[VIGIL_TARGET_AVX2]] u32x8 entry(std::int32_t o) const noexcept {
        return {_mm256_loadu_si256(reinterpret_cast<const __m256i*>(w + o))};
    }
    [[VIGIL_TARGET_AVX2]] static f32x8 floats_of(float a) noexcept { return {_mm256_set1_ps(a)}; }
};

[[VIGIL_TARGET_AVX2]] inline u32x8 operator+(u32x8 a, u32x8 b) noexcept { return {_mm256_add_epi32(a.v, b.v)}; }
[[VIGIL_TARGET_AVX2]] inline u32x8 operator-(u32x8 a, u32x8 b) noexcept { return {_mm256_sub_epi32(a.v, b.v)}; }
[[VIGIL_TARGET_AVX2]] inline i32x8 to_signed(u32x8 a) noexcept { return {a.v}; }

// ---- Haar: float terms and sums, the comparison with a node threshold ----------------------------

/// unfused() of core/detail/simd.hpp for eight floats and four doubles.
[[VIGIL_TARGET_AVX2, gnu::always_inline]] inline __m256 unfused(__m256 v) noexcept {
    asm("" : "+x"(v));
    return v;
}
[[VIGIL_TARGET_AVX2, gnu::always_inline]] inline __m256d unfused(__m256d v) noexcept {
    asm("" : "+x"(v));
    return v;
}

/// haar_term of feature.hpp, lane by lane: weight * (float)box, rounded on its own.
[[VIGIL_TARGET_AVX2]] inline f32x8 haar_term(float weight, i32x8 box) noexcept {
    return {unfused(_mm256_mul_ps(_mm256_set1_ps(weight), _mm256_cvtepi32_ps(box.v)))};
}
[[VIGIL_TARGET_AVX2]] inline f32x8 operator+(f32x8 a, f32x8 b) noexcept { return {_mm256_add_ps(a.v, b.v)}; }
[[VIGIL_TARGET_AVX2]] inline f32x8 operator*(f32x8 a, f32x8 b) noexcept { return {_mm256_mul_ps(a.v, b.v)}; }
// (Scalars from the stump tables are taken by reference: then the broadcasts read them from
// memory directly, one instruction instead of a load and a broadcast.)
[[VIGIL_TARGET_AVX2]] inline mask8 operator<(f32x8 a, const float& b) noexcept {
    return {_mm256_castps_si256(_mm256_cmp_ps(a.v, _mm256_set1_ps(b), _CMP_LT_OQ))};
}

// ---- LBP: codes and the node's category subset ---------------------------------------------------

[[VIGIL_TARGET_AVX2]] inline mask8 operator>=(i32x8 a, i32x8 b) noexcept {
    return {_mm256_xor_si256(_mm256_cmpgt_epi32(b.v, a.v), _mm256_set1_epi32(-1))};
}
/// lbp_bit of feature.hpp, lane by lane: `bit` where the mask is set, else 0.
[[VIGIL_TARGET_AVX2]] inline i32x8 lbp_bit(mask8 set, int bit) noexcept { return {_mm256_and_si256(set.v, _mm256_set1_epi32(bit))}; }
[[VIGIL_TARGET_AVX2]] inline i32x8 operator|(i32x8 a, i32x8 b) noexcept { return {_mm256_or_si256(a.v, b.v)}; }
/// Whether each lane's code (0..255) is in the 256-bit set `subset`: bit code % 32 of word code / 32.
[[VIGIL_TARGET_AVX2]] inline mask8 in_subset(i32x8 code, const std::uint32_t* subset) noexcept {
    const __m256i words = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(subset));
    const __m256i word = _mm256_permutevar8x32_epi32(words, _mm256_srli_epi32(code.v, 5));
    const __m256i one = _mm256_set1_epi32(1);
    const __m256i bit = _mm256_and_si256(_mm256_srlv_epi32(word, _mm256_and_si256(code.v, _mm256_set1_epi32(31))), one);
    return {_mm256_cmpeq_epi32(bit, one)};
}

// ---- trees: per-lane node indices ------------------------------------------------------------------

[[VIGIL_TARGET_AVX2]] inline mask8 operator==(i32x8 a, int b) noexcept { return {_mm256_cmpeq_epi32(a.v, _mm256_set1_epi32(b))}; }
/// True when no lane of the mask is set.
[[VIGIL_TARGET_AVX2]] inline bool none(mask8 m) noexcept { return _mm256_testz_si256(m.v, m.v) != 0; }
[[VIGIL_TARGET_AVX2]] inline i32x8 select(mask8 m, i32x8 a, i32x8 b) noexcept { return {_mm256_blendv_epi8(b.v, a.v, m.v)}; }
[[VIGIL_TARGET_AVX2]] inline i32x8 select(mask8 m, int a, int b) noexcept {
    return {_mm256_blendv_epi8(_mm256_set1_epi32(b), _mm256_set1_epi32(a), m.v)};
}

// ---- double sums: leaf values, stage thresholds, the variance normalisation ----------------------

/// Splits an 8 x 32-bit mask into two 4 x 64-bit masks (windows 0-3, 4-7).
[[VIGIL_TARGET_AVX2, gnu::always_inline]] inline f64x8 widen(mask8 m) noexcept {
    return {_mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm256_castsi256_si128(m.v))),
            _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm256_extracti128_si256(m.v, 1)))};
}
/// `if_set` in the lanes where the mask is set, `otherwise` in the others.
[[VIGIL_TARGET_AVX2]] inline f64x8 select(mask8 m, const double& if_set, const double& otherwise) noexcept {
    const f64x8 wide = widen(m);
    const __m256d a = _mm256_set1_pd(if_set), b = _mm256_set1_pd(otherwise);
    return {_mm256_blendv_pd(b, a, wide.lo), _mm256_blendv_pd(b, a, wide.hi)};
}
[[VIGIL_TARGET_AVX2]] inline f64x8 select(mask8 m, const double& if_set, f64x8 otherwise) noexcept {
    const f64x8 wide = widen(m);
    const __m256d a = _mm256_set1_pd(if_set);
    return {_mm256_blendv_pd(otherwise.lo, a, wide.lo), _mm256_blendv_pd(otherwise.hi, a, wide.hi)};
}
[[VIGIL_TARGET_AVX2]] inline f64x8 operator+(f64x8 a, f64x8 b) noexcept {
    return {_mm256_add_pd(a.lo, b.lo), _mm256_add_pd(a.hi, b.hi)};
}
[[VIGIL_TARGET_AVX2]] inline f64x8 operator-(f64x8 a, f64x8 b) noexcept {
    return {_mm256_sub_pd(a.lo, b.lo), _mm256_sub_pd(a.hi, b.hi)};
}
[[VIGIL_TARGET_AVX2]] inline f64x8 operator*(f64x8 a, f64x8 b) noexcept {
    return {_mm256_mul_pd(a.lo, b.lo), _mm256_mul_pd(a.hi, b.hi)};
}
[[VIGIL_TARGET_AVX2]] inline f64x8 operator*(double a, f64x8 b) noexcept {
    const __m256d s = _mm256_set1_pd(a);
    return {_mm256_mul_pd(s, b.lo), _mm256_mul_pd(s, b.hi)};
}
[[VIGIL_TARGET_AVX2]] inline f64x8 operator/(double a, f64x8 b) noexcept {
    const __m256d s = _mm256_set1_pd(a);
    return {_mm256_div_pd(s, b.lo), _mm256_div_pd(s, b.hi)};
}
[[VIGIL_TARGET_AVX2]] inline f64x8 unfused(f64x8 a) noexcept { return {unfused(a.lo), unfused(a.hi)}; }
/// sqrt(max(a, 1)), lane by lane (see variance_normalisation in detect.hpp).
[[VIGIL_TARGET_AVX2]] inline f64x8 root_of_at_least_one(f64x8 a) noexcept {
    const __m256d one = _mm256_set1_pd(1.0);
    return {_mm256_sqrt_pd(_mm256_max_pd(a.lo, one)), _mm256_sqrt_pd(_mm256_max_pd(a.hi, one))};
}
/// The lanes where a < b (a > b), as bits 0..7.
[[VIGIL_TARGET_AVX2]] inline unsigned operator<(f64x8 a, double b) noexcept {
    const __m256d s = _mm256_set1_pd(b);
    return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(a.lo, s, _CMP_LT_OQ))) |
           (static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(a.hi, s, _CMP_LT_OQ))) << 4);
}
[[VIGIL_TARGET_AVX2]] inline unsigned operator>(f64x8 a, double b) noexcept {
    const __m256d s = _mm256_set1_pd(b);
    return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(a.lo, s, _CMP_GT_OQ))) |
           (static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(a.hi, s, _CMP_GT_OQ))) << 4);
}

// ---- conversions ----------------------------------------------------------------------------------

[[VIGIL_TARGET_AVX2]] inline f64x8 to_double(i32x8 a) noexcept {
    return {_mm256_cvtepi32_pd(_mm256_castsi256_si128(a.v)), _mm256_cvtepi32_pd(_mm256_extracti128_si256(a.v, 1))};
}
/// uint32 to double, exactly: flip the sign bit, convert as int32, add 2^31 back.
[[VIGIL_TARGET_AVX2]] inline f64x8 to_double(u32x8 a) noexcept {
    const f64x8 d = to_double(i32x8{_mm256_xor_si256(a.v, _mm256_set1_epi32(static_cast<int>(0x80000000u)))});
    const __m256d offset = _mm256_set1_pd(2147483648.0);
    return {_mm256_add_pd(d.lo, offset), _mm256_add_pd(d.hi, offset)};
}
[[VIGIL_TARGET_AVX2]] inline f64x8 to_double(f32x8 a) noexcept {
    return {_mm256_cvtps_pd(_mm256_castps256_ps128(a.v)), _mm256_cvtps_pd(_mm256_extractf128_ps(a.v, 1))};
}
[[VIGIL_TARGET_AVX2]] inline f32x8 to_float(f64x8 a) noexcept { return {_mm256_set_m128(_mm256_cvtpd_ps(a.hi), _mm256_cvtpd_ps(a.lo))}; }

/// The eight lanes as numbers, for the scanner's one-lane tail and its results.
[[VIGIL_TARGET_AVX2]] inline void store(const f32x8& a, float* out) noexcept { _mm256_storeu_ps(out, a.v); }
[[VIGIL_TARGET_AVX2]] inline void store(const f64x8& a, double* out) noexcept {
    _mm256_storeu_pd(out, a.lo);
    _mm256_storeu_pd(out + 4, a.hi);
}

}  // namespace vigil::inline VIGIL_ABI::detail::cascade_engine::avx2

#endif  // VIGIL_SIMD_X86
