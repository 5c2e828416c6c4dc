// Issue 11: every header compiles in any include order. These orders used to fail: the cascade
// scanner's detail header first (it defined the AVX2 macros that detect.hpp then redefined), and
// haar/detect.hpp before core/color.hpp (both defined VIGIL_AVX2, differently: a redefinition
// error under -Werror). Now core/detail/simd.hpp alone defines the switch and the target macros.
#include <vigil/haar/detail/scan_avx2.hpp>
#include <vigil/haar/detect.hpp>
#include <vigil/core/color.hpp>
#include <vigil/stereo/census.hpp>
#include <vigil/core/resize.hpp>
#include <vigil/core/detail/simd.hpp>

// The old names are gone, so no header can define them differently again.
#if defined(VIGIL_AVX2) || defined(VIGIL_HAAR_AVX2) || defined(VIGIL_X86_AVX2) || defined(VIGIL_X86_SSE2) || \
    defined(VIGIL_STEREO_SSE2) || defined(VIGIL_RESIZE_AVX2)
#error "an old SIMD macro is defined again: use VIGIL_SIMD_X86 and the VIGIL_TARGET_ macros of core/detail/simd.hpp"
#endif

static_assert(VIGIL_SIMD_X86 == 0 || VIGIL_SIMD_X86 == 1);
#if VIGIL_SIMD_X86 && !defined(VIGIL_TARGET_AVX2)
#error "VIGIL_SIMD_X86 without its target macros"
#endif
