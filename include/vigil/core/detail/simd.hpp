// CPU dispatch, the one place for it (issue 11): the compile-time switch, the run-time CPU queries,
// the target attributes of the vector kernels, and `unfused`, which keeps floating-point results
// independent of -ffp-contract and -march.
//
// vigil is compiled for its user's baseline target (x86-64: SSE2). A kernel with a faster version
// for a larger instruction set carries that set as a target attribute and runs only where the CPU
// reports it; every such kernel has a portable twin that gives identical values, and the tests run
// both. Define VIGIL_NO_SIMD to compile the portable code only.
//
// The feature sets, who needs which, and why:
//   SSE2           x86-64 baseline, no query       resize (its SSE2 kernels)
//   AVX2           cpu_has_avx2()                  resize, integral images, the cascade scanner
//   AVX2 + FMA     cpu_has_avx2_fma()              colour (its HSV kernel calls _mm256_fmadd_ps)
//   AVX-512 F/BW/VL cpu_has_avx512()               integral images
// The cascade scanner must compute OpenCV's roundings exactly, so its kernels are compiled for AVX2
// without FMA; and because a user's -mfma/-march=native enables FMA in every function anyway, its
// products also go through `unfused` (below), which no compiler can fuse into a multiply-add.
//
// Another back end (NEON, say) slots in beside this one: its own switch (VIGIL_SIMD_ARM), its own
// target macros and queries (none on AArch64, where NEON is the baseline, as SSE2 is here), its own
// simd_path value, and kernels beside the x86 ones with the same portable twin.
#pragma once

#include <string>
#include <type_traits>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"

// VIGIL_SIMD_X86: 1 when the x86 kernels are compiled in, i.e. the target is x86 with SSE2 (every
// x86-64; 32-bit x86 with -msse2), the compiler has GCC's target attributes and CPU queries (g++,
// clang++), and VIGIL_NO_SIMD is not defined. The only compile-time switch of vigil's kernels.
#if !defined(VIGIL_NO_SIMD) && (defined(__x86_64__) || defined(__i386__)) && defined(__SSE2__) && \
    (defined(__GNUC__) || defined(__clang__))
#define VIGIL_SIMD_X86 1
#include <immintrin.h>
#else
#define VIGIL_SIMD_X86 0
#endif

// The target attributes, written [[VIGIL_TARGET_AVX2]] or [[VIGIL_TARGET_AVX2, gnu::always_inline]].
// Defined only when VIGIL_SIMD_X86 is 1, here and nowhere else. Each names exactly the feature set
// that its run-time query checks; the _PREFETCHW forms add PREFETCHW (a hint: CPUs before Intel's
// Broadwell execute its opcode as a NOP), with which __builtin_prefetch(p, 1) prefetches for writing.
#if VIGIL_SIMD_X86
#define VIGIL_TARGET_AVX2 gnu::target("avx2")
#define VIGIL_TARGET_AVX2_PREFETCHW gnu::target("avx2,prfchw")
#define VIGIL_TARGET_AVX2_FMA gnu::target("avx2,fma")
#define VIGIL_TARGET_AVX512_PREFETCHW gnu::target("avx512f,avx512bw,avx512vl,avx2,prfchw")
#endif

namespace vigil::inline VIGIL_ABI::detail {

/// Which implementation a kernel uses. `automatic` picks the fastest the CPU runs; the others
/// exist so that tests can run every path and compare them. Kernels without an AVX-512 version
/// treat `avx512` like `avx2`.
enum class simd_path { automatic, portable, avx2, avx512 };

// The CPU queries. No state of vigil's own: __builtin_cpu_supports reads the CPU model that the
// compiler's runtime (libgcc, or compiler-rt) fills from CPUID once, in a constructor that runs
// before main, and only reads afterwards, so the queries are thread-safe and cost a few loads.
// __builtin_cpu_init() is the documented way to make them right even when called from another
// static constructor that runs first; once the model is filled it returns at once.

/// True when this CPU runs AVX2 code (the resize, integral and cascade kernels).
[[nodiscard]] inline bool cpu_has_avx2() noexcept {
#if VIGIL_SIMD_X86
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2");
#else
    return false;
#endif
}

/// True when this CPU runs AVX2 code that also uses FMA3 (the colour kernels).
[[nodiscard]] inline bool cpu_has_avx2_fma() noexcept {
#if VIGIL_SIMD_X86
    return cpu_has_avx2() && __builtin_cpu_supports("fma");
#else
    return false;
#endif
}

/// True when this CPU (and OS) runs AVX-512 F, BW and VL code (the integral kernels).
[[nodiscard]] inline bool cpu_has_avx512() noexcept {
#if VIGIL_SIMD_X86
    return cpu_has_avx2() && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512vl");
#else
    return false;
#endif
}

/// Whether to run a kernel's vector version for `path`: `explicitly` when `path` asks for it,
/// `available` the CPU query's answer; fails when it is asked for but missing.
inline bool use_path(simd_path path, bool explicitly, bool available, const char* name) {
    if (explicitly) {
        if (!VIGIL_SIMD_X86)
            fail(std::string("simd: the ") + name + " path was requested but is not compiled in (VIGIL_NO_SIMD or not x86)");
        if (!available) fail(std::string("simd: the ") + name + " path was requested but this CPU has no " + name);
        return true;
    }
    return path == simd_path::automatic && available;
}

/// Whether to run the AVX2 version of a kernel for `path` (`avx512` counts as a request for it).
inline bool use_avx2(simd_path path) {
    return use_path(path, path == simd_path::avx2 || path == simd_path::avx512, cpu_has_avx2(), "AVX2");
}
/// The same for a kernel whose AVX2 version also needs FMA.
inline bool use_avx2_fma(simd_path path) {
    return use_path(path, path == simd_path::avx2 || path == simd_path::avx512, cpu_has_avx2_fma(), "AVX2/FMA");
}
/// Whether to run the AVX-512 version of a kernel for `path` (for kernels that have one).
inline bool use_avx512(simd_path path) {
    return use_path(path, path == simd_path::avx512, cpu_has_avx512(), "AVX-512 F/BW/VL");
}

/// `v` unchanged, but opaque to the optimiser, so that an addition consuming it cannot be fused
/// with the multiplication that produced it into one fused multiply-add (FMA rounds once where
/// OpenCV's binary rounds twice). Needed whatever the flags say: GCC contracts across statements by
/// default (-ffp-contract=fast in GNU mode) once -mfma or -march=native enables FMA, and clang's
/// -ffp-contract=fast ignores `#pragma clang fp contract(off)`; an empty asm statement that "may
/// change" the value blocks both, and costs no instruction. The vector overloads (__m256, __m256d)
/// are beside the AVX2 kernels that use them. In constant evaluation there is nothing to fuse.
template <class T>
    requires std::is_floating_point_v<T>
[[nodiscard, gnu::always_inline]] constexpr T unfused(T v) noexcept {
    if (!std::is_constant_evaluated()) {
#if defined(__SSE2_MATH__)  // float and double live in SSE registers (x86-64; x86 with -mfpmath=sse)
        asm("" : "+x"(v));
#elif defined(__aarch64__)
        asm("" : "+w"(v));
#elif defined(__GNUC__) || defined(__clang__)
        asm("" : "+m"(v));  // any other target: through memory, still exact
#endif
    }
    return v;
}

}  // namespace vigil::inline VIGIL_ABI::detail
