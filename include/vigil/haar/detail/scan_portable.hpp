// The portable eight-window lanes of the cascade engine (vigil/haar/detect.hpp): the same lane
// interface as detail/scan_avx2.hpp (u32x8, i32x8, f32x8, f64x8, mask8, eight_windows and their
// operations), written with GCC/clang vector extensions of 16 bytes instead of intrinsics, so that
// every target the compiler vectorises for runs eight windows at once in its baseline instruction
// set: SSE2 on x86-64, NEON on AArch64, scalar code elsewhere. This is the path of
// `detect_params::simd = false` and of CPUs without AVX2; a hand-written back end for another
// instruction set (NEON intrinsics, say) is one more header of these types beside this one.
//
// Every operation is the scalar one lane by lane (IEEE float and double, each product rounded on
// its own: the products go through `unfused`, whose empty asm statement no compiler can fuse
// into a multiply-add whatever -ffp-contract and -march say), so the results are bit-identical to
// the one-window path and to the AVX2 lanes.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "vigil/core/config.hpp"

// VIGIL_PORTABLE_LANES: 1 where the compiler has GCC's vector extensions (g++, clang++); elsewhere
// the engine scans one window at a time.
#if defined(__GNUC__) || defined(__clang__)
#define VIGIL_PORTABLE_LANES 1
#else
#define VIGIL_PORTABLE_LANES 0
#endif

#if VIGIL_PORTABLE_LANES

namespace vigil::inline VIGIL_ABI::detail::cascade_engine::portable {

typedef std::uint32_t v4u __attribute__((vector_size(16)));
typedef std::int32_t v4i __attribute__((vector_size(16)));
typedef float v4f __attribute__((vector_size(16)));
typedef std::int64_t v2l __attribute__((vector_size(16)));
typedef double v2d __attribute__((vector_size(16)));

struct u32x8 {
    v4u v[2];  // eight integral entries or box sums, uint32 (mod 2^32)
};
struct i32x8 {
    v4i v[2];  // eight box sums as OpenCV's int, eight LBP codes, or eight tree node indices
};
struct f32x8 {
    v4f v[2];  // eight feature values
};
struct f64x8 {
    v2d v[4];  // eight double sums, two per vector
};
struct mask8 {
    v4i v[2];  // all ones in the lanes where a comparison holds
};

/// `v` unchanged and opaque to the optimiser (core/detail/simd.hpp's unfused, for a vector).
template <class V>
[[nodiscard, gnu::always_inline]] inline V unfused(V v) noexcept {
#if defined(__SSE2__)
    asm("" : "+x"(v));
#elif defined(__aarch64__) || defined(__ARM_NEON)
    asm("" : "+w"(v));
#else
    asm("" : "+m"(v));
#endif
    return v;
}

/// Eight windows at once: those whose top-left integral entries are w, w + 1, ..., w + 7.
struct eight_windows {
    const std::uint32_t* w;
    using floats = f32x8;
    using doubles = f64x8;
    using ints = i32x8;
    [[nodiscard]] u32x8 entry(std::int32_t o) const noexcept {
        u32x8 r;
        std::memcpy(&r.v[0], w + o, sizeof r.v[0]);
        std::memcpy(&r.v[1], w + o + 4, sizeof r.v[1]);
        return r;
    }
    [[nodiscard]] static f32x8 floats_of(float a) noexcept { return {{v4f{a, a, a, a}, v4f{a, a, a, a}}}; }
};

[[nodiscard, gnu::always_inline]] inline u32x8 operator+(u32x8 a, u32x8 b) noexcept { return {{a.v[0] + b.v[0], a.v[1] + b.v[1]}}; }
[[nodiscard, gnu::always_inline]] inline u32x8 operator-(u32x8 a, u32x8 b) noexcept { return {{a.v[0] - b.v[0], a.v[1] - b.v[1]}}; }
[[nodiscard, gnu::always_inline]] inline i32x8 to_signed(u32x8 a) noexcept { return {{(v4i)a.v[0], (v4i)a.v[1]}}; }

// ---- Haar: float terms and sums, the comparison with a node threshold ----------------------------

/// haar_term of feature.hpp, lane by lane: weight * (float)box, rounded on its own.
[[nodiscard, gnu::always_inline]] inline f32x8 haar_term(float weight, i32x8 box) noexcept {
    return {{unfused(weight * __builtin_convertvector(box.v[0], v4f)), unfused(weight * __builtin_convertvector(box.v[1], v4f))}};
}
[[nodiscard, gnu::always_inline]] inline f32x8 operator+(f32x8 a, f32x8 b) noexcept { return {{a.v[0] + b.v[0], a.v[1] + b.v[1]}}; }
[[nodiscard, gnu::always_inline]] inline f32x8 operator*(f32x8 a, f32x8 b) noexcept { return {{a.v[0] * b.v[0], a.v[1] * b.v[1]}}; }
[[nodiscard, gnu::always_inline]] inline mask8 operator<(f32x8 a, float b) noexcept { return {{a.v[0] < b, a.v[1] < b}}; }

// ---- LBP: codes and the node's category subset ---------------------------------------------------

[[nodiscard, gnu::always_inline]] inline mask8 operator>=(i32x8 a, i32x8 b) noexcept { return {{a.v[0] >= b.v[0], a.v[1] >= b.v[1]}}; }
[[nodiscard, gnu::always_inline]] inline i32x8 lbp_bit(mask8 set, int bit) noexcept { return {{set.v[0] & bit, set.v[1] & bit}}; }
[[nodiscard, gnu::always_inline]] inline i32x8 operator|(i32x8 a, i32x8 b) noexcept { return {{a.v[0] | b.v[0], a.v[1] | b.v[1]}}; }
/// Whether each lane's code (0..255) is in the 256-bit set `subset`: bit code % 32 of word code / 32.
[[nodiscard, gnu::always_inline]] inline mask8 in_subset(i32x8 code, const std::uint32_t* subset) noexcept {
    mask8 r;
    for (int h = 0; h < 2; ++h)
        for (int i = 0; i < 4; ++i) {
            const auto c = static_cast<std::uint32_t>(code.v[h][i]);
            r.v[h][i] = -static_cast<std::int32_t>((subset[c >> 5] >> (c & 31u)) & 1u);
        }
    return r;
}

// ---- trees: per-lane node indices ------------------------------------------------------------------

[[nodiscard, gnu::always_inline]] inline mask8 operator==(i32x8 a, int b) noexcept { return {{a.v[0] == b, a.v[1] == b}}; }
/// True when no lane of the mask is set.
[[nodiscard, gnu::always_inline]] inline bool none(mask8 m) noexcept {
    const v4i any = m.v[0] | m.v[1];
    return (any[0] | any[1] | any[2] | any[3]) == 0;
}
[[nodiscard, gnu::always_inline]] inline i32x8 select(mask8 m, i32x8 a, i32x8 b) noexcept {
    return {{(m.v[0] & a.v[0]) | (~m.v[0] & b.v[0]), (m.v[1] & a.v[1]) | (~m.v[1] & b.v[1])}};
}
[[nodiscard, gnu::always_inline]] inline i32x8 select(mask8 m, int a, int b) noexcept {
    return {{(m.v[0] & a) | (~m.v[0] & b), (m.v[1] & a) | (~m.v[1] & b)}};
}

// ---- double sums: leaf values, stage thresholds, the variance normalisation ----------------------

/// The mask's lanes 2q and 2q + 1 as a two-lane 64-bit mask.
[[nodiscard, gnu::always_inline]] inline v2l wide(mask8 m, int q) noexcept {
    const v4i& h = m.v[q / 2];
    const int i = 2 * (q % 2);
    return v2l{h[i], h[i + 1]};
}
[[nodiscard, gnu::always_inline]] inline v2d blend(v2l m, v2d a, v2d b) noexcept { return (v2d)((m & (v2l)a) | (~m & (v2l)b)); }
/// `if_set` in the lanes where the mask is set, `otherwise` in the others.
[[nodiscard, gnu::always_inline]] inline f64x8 select(mask8 m, double if_set, double otherwise) noexcept {
    const v2d a{if_set, if_set}, b{otherwise, otherwise};
    return {{blend(wide(m, 0), a, b), blend(wide(m, 1), a, b), blend(wide(m, 2), a, b), blend(wide(m, 3), a, b)}};
}
[[nodiscard, gnu::always_inline]] inline f64x8 select(mask8 m, double if_set, f64x8 otherwise) noexcept {
    const v2d a{if_set, if_set};
    f64x8 r;
    for (int q = 0; q < 4; ++q) r.v[q] = blend(wide(m, q), a, otherwise.v[q]);
    return r;
}
[[nodiscard, gnu::always_inline]] inline f64x8 operator+(f64x8 a, f64x8 b) noexcept {
    return {{a.v[0] + b.v[0], a.v[1] + b.v[1], a.v[2] + b.v[2], a.v[3] + b.v[3]}};
}
[[nodiscard, gnu::always_inline]] inline f64x8 operator-(f64x8 a, f64x8 b) noexcept {
    return {{a.v[0] - b.v[0], a.v[1] - b.v[1], a.v[2] - b.v[2], a.v[3] - b.v[3]}};
}
[[nodiscard, gnu::always_inline]] inline f64x8 operator*(f64x8 a, f64x8 b) noexcept {
    return {{a.v[0] * b.v[0], a.v[1] * b.v[1], a.v[2] * b.v[2], a.v[3] * b.v[3]}};
}
[[nodiscard, gnu::always_inline]] inline f64x8 operator*(double a, f64x8 b) noexcept {
    return {{a * b.v[0], a * b.v[1], a * b.v[2], a * b.v[3]}};
}
[[nodiscard, gnu::always_inline]] inline f64x8 operator/(double a, f64x8 b) noexcept {
    return {{a / b.v[0], a / b.v[1], a / b.v[2], a / b.v[3]}};
}
[[nodiscard, gnu::always_inline]] inline f64x8 unfused(f64x8 a) noexcept {
    return {{unfused(a.v[0]), unfused(a.v[1]), unfused(a.v[2]), unfused(a.v[3])}};
}
/// sqrt(max(a, 1)), lane by lane (see variance_normalisation in detect.hpp).
[[nodiscard, gnu::always_inline]] inline f64x8 root_of_at_least_one(f64x8 a) noexcept {
    f64x8 r;
    for (int q = 0; q < 4; ++q)
        for (int i = 0; i < 2; ++i) r.v[q][i] = __builtin_sqrt(a.v[q][i] < 1.0 ? 1.0 : a.v[q][i]);
    return r;
}
/// The lanes where a < b (a > b), as bits 0..7.
[[nodiscard, gnu::always_inline]] inline unsigned operator<(f64x8 a, double b) noexcept {
    unsigned bits = 0;
    for (int q = 0; q < 4; ++q)
        for (int i = 0; i < 2; ++i) bits |= static_cast<unsigned>(a.v[q][i] < b) << (2 * q + i);
    return bits;
}
[[nodiscard, gnu::always_inline]] inline unsigned operator>(f64x8 a, double b) noexcept {
    unsigned bits = 0;
    for (int q = 0; q < 4; ++q)
        for (int i = 0; i < 2; ++i) bits |= static_cast<unsigned>(a.v[q][i] > b) << (2 * q + i);
    return bits;
}

// ---- conversions ----------------------------------------------------------------------------------

/// Eight int32, uint32 or float lanes widened to double, lane for lane.
template <class Lanes>
    requires std::is_same_v<Lanes, i32x8> || std::is_same_v<Lanes, u32x8> || std::is_same_v<Lanes, f32x8>
[[nodiscard, gnu::always_inline]] inline f64x8 to_double(Lanes a) noexcept {
    f64x8 r;
    for (int q = 0; q < 4; ++q) r.v[q] = v2d{static_cast<double>(a.v[q / 2][2 * (q % 2)]), static_cast<double>(a.v[q / 2][2 * (q % 2) + 1])};
    return r;
}
[[nodiscard, gnu::always_inline]] inline f32x8 to_float(f64x8 a) noexcept {
    f32x8 r;
    for (int q = 0; q < 4; ++q) {
        r.v[q / 2][2 * (q % 2)] = static_cast<float>(a.v[q][0]);
        r.v[q / 2][2 * (q % 2) + 1] = static_cast<float>(a.v[q][1]);
    }
    return r;
}

/// The eight lanes as numbers, for the scanner's one-lane tail and its results.
[[gnu::always_inline]] inline void store(const f32x8& a, float* out) noexcept { std::memcpy(out, a.v, sizeof a.v); }
[[gnu::always_inline]] inline void store(const f64x8& a, double* out) noexcept { std::memcpy(out, a.v, sizeof a.v); }

}  // namespace vigil::inline VIGIL_ABI::detail::cascade_engine::portable

#endif  // VIGIL_PORTABLE_LANES
