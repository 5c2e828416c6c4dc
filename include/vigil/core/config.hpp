// vigil — configuration shared by every header: the modes a user chooses and the versioned
// namespace that records them.
#pragma once

#define VIGIL_VERSION_MAJOR 0
#define VIGIL_VERSION_MINOR 1
#define VIGIL_VERSION_PATCH 0

// VIGIL_EXCEPTIONS: 1 when vigil reports failures by throwing vigil::error (the default), 0 when
// the compiler has exceptions off (-fno-exceptions) or the user defines VIGIL_NO_EXCEPTIONS. In
// both modes every fallible function has a try_ form that returns vigil::result (core/error.hpp);
// without exceptions the throwing forms call the failure handler instead (VIGIL_FAILURE_HANDLER).
#if defined(VIGIL_NO_EXCEPTIONS)
#define VIGIL_EXCEPTIONS 0
#elif defined(__cpp_exceptions) || defined(__EXCEPTIONS) || defined(_CPPUNWIND)
#define VIGIL_EXCEPTIONS 1
#else
#define VIGIL_EXCEPTIONS 0
#endif

// VIGIL_CHECKED: 1 turns on the per-pixel bounds checks of image_view::operator() and row() and
// of rect_sum. An explicit choice (define it to 1 before including vigil, or -DVIGIL_CHECKED=1);
// it no longer follows NDEBUG, so a debug and a release translation unit agree unless asked not to.
#ifndef VIGIL_CHECKED
#define VIGIL_CHECKED 0
#endif

// VIGIL_ABI names the inline namespace every declaration lives in: vigil::v0, vigil::v0_checked,
// vigil::v0_noexcept or vigil::v0_checked_noexcept. The modes above change what inline functions
// do; recording them in the name makes two translation units built in different modes define
// different functions (a link error where they meet) instead of one function two ways (an ODR
// violation). Code names vigil::x, never the inline namespace.
#if VIGIL_CHECKED && VIGIL_EXCEPTIONS
#define VIGIL_ABI v0_checked
#elif VIGIL_CHECKED
#define VIGIL_ABI v0_checked_noexcept
#elif VIGIL_EXCEPTIONS
#define VIGIL_ABI v0
#else
#define VIGIL_ABI v0_noexcept
#endif

// VIGIL_SEPARATE_COMPILATION: 1 compiles the heavy engines once instead of in every translation
// unit that calls them (docs/building.md): EPnP (geometry/epnp.hpp) and cascade detection
// (haar/detect.hpp). Their headers then only declare the entry points; src/vigil_compiled.cpp
// (CMake: vigil::compiled, which also sets this macro for whoever links it) defines them. The same
// value in every translation unit of a program. 0, the default: header-only, everything inline.
#ifndef VIGIL_SEPARATE_COMPILATION
#define VIGIL_SEPARATE_COMPILATION 0
#endif
// VIGIL_ENGINE declares those entry points (inline, or not when compiled once); VIGIL_DEFINE_ENGINES
// is 1 where their definitions (and the code behind them) are compiled: everywhere header-only, in
// separate compilation only in the source that defines VIGIL_COMPILING_ENGINES.
#if VIGIL_SEPARATE_COMPILATION
#define VIGIL_ENGINE
#ifdef VIGIL_COMPILING_ENGINES
#define VIGIL_DEFINE_ENGINES 1
#else
#define VIGIL_DEFINE_ENGINES 0
#endif
#else
#define VIGIL_ENGINE inline
#define VIGIL_DEFINE_ENGINES 1
#endif
