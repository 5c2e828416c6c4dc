// Run-time selection of the AVX2 kernels of core/ (colour conversion, integral images).
// vigil is compiled for the baseline target of its user (x86-64: SSE2); the AVX2 functions carry
// a target attribute and run only where the CPU reports AVX2 and FMA. Every such kernel has a
// portable counterpart that gives identical values; the tests run both.
// Define VIGIL_NO_SIMD to compile the portable code only.
#pragma once

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"

#if !defined(VIGIL_NO_SIMD) && (defined(__x86_64__) || defined(__i386__)) && \
    (defined(__GNUC__) || defined(__clang__))
#define VIGIL_X86_AVX2 1
#include <immintrin.h>
#else
#define VIGIL_X86_AVX2 0
#endif

// SSE2 belongs to x86-64 itself (and to 32-bit x86 built with -msse2): kernels that need no more
// run without a CPU check.
#if VIGIL_X86_AVX2 && defined(__SSE2__)
#define VIGIL_X86_SSE2 1
#else
#define VIGIL_X86_SSE2 0
#endif

namespace vigil::inline VIGIL_ABI::detail {

/// Which implementation a kernel uses. `automatic` picks the fastest the CPU runs; the others
/// exist so that tests can run every path and compare them. Kernels without an AVX-512 version
/// treat `avx512` like `avx2`.
enum class simd_path { automatic, portable, avx2, avx512 };

/// True when this CPU runs the AVX2 + FMA kernels (a CPUID query, no cached state).
inline bool cpu_has_avx2() noexcept {
#if VIGIL_X86_AVX2
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
    return false;
#endif
}

/// True when this CPU (and OS) runs AVX-512 F, BW and VL code.
inline bool cpu_has_avx512() noexcept {
#if VIGIL_X86_AVX2
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512vl") && cpu_has_avx2();
#else
    return false;
#endif
}

/// Whether to run the AVX2 kernel for `path`; throws vigil::error when AVX2 is requested
/// explicitly but is not available.
inline bool use_avx2(simd_path path) {
    if (path == simd_path::avx2 || path == simd_path::avx512) {
        if (!VIGIL_X86_AVX2) fail("simd: the AVX2 path was requested but is not compiled in (VIGIL_NO_SIMD or not x86)");
        if (!cpu_has_avx2()) fail("simd: the AVX2 path was requested but this CPU has no AVX2/FMA");
        return true;
    }
    return path == simd_path::automatic && cpu_has_avx2();
}

/// Whether to run the AVX-512 kernel for `path` (for kernels that have one); throws when it is
/// requested explicitly but not available.
inline bool use_avx512(simd_path path) {
    if (path == simd_path::avx512) {
        if (!VIGIL_X86_AVX2) fail("simd: the AVX-512 path was requested but is not compiled in (VIGIL_NO_SIMD or not x86)");
        if (!cpu_has_avx512()) fail("simd: the AVX-512 path was requested but this CPU has no AVX-512 F/BW/VL");
        return true;
    }
    return path == simd_path::automatic && cpu_has_avx512();
}

}  // namespace vigil::inline VIGIL_ABI::detail
