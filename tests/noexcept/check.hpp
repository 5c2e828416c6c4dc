// The assertion of the no-exceptions tests (tests/noexcept/*.cpp, built with -fno-exceptions
// -fno-rtti): Catch2 v2 needs exceptions, so these programs check with NOEXCEPT_CHECK, which prints
// each failure, and return noexcept_report()'s count, non-zero when anything failed.
//
//   #include "check.hpp"
//   int main() {
//       const auto r = vigil::fuzzy::try_parse_fll("Engine: x\n", "x.fll");
//       NOEXCEPT_CHECK(!r.has_value());
//       NOEXCEPT_CHECK_EQUAL(r.message(), "x.fll: the engine has no InputVariable");
//       return noexcept_report();
//   }
#pragma once

#include <cstdio>
#include <string_view>

// The point of these programs: prove that they really are built without exceptions and RTTI.
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#error "tests/noexcept/ must be compiled with -fno-exceptions"
#endif
#if defined(__cpp_rtti) || defined(__GXX_RTTI)
#error "tests/noexcept/ must be compiled with -fno-rtti"
#endif

namespace vigil_noexcept {

inline int checks = 0, failures = 0;

inline bool check(bool ok, const char* expression, const char* file, int line) {
    ++checks;
    if (!ok) {
        ++failures;
        std::fprintf(stderr, "%s:%d: FAILED: %s\n", file, line, expression);
    }
    return ok;
}

inline bool check_equal(std::string_view got, std::string_view expected, const char* expression, const char* file,
                        int line) {
    const bool ok = check(got == expected, expression, file, line);
    if (!ok)
        std::fprintf(stderr, "  got:      %.*s\n  expected: %.*s\n", static_cast<int>(got.size()), got.data(),
                     static_cast<int>(expected.size()), expected.data());
    return ok;
}

}  // namespace vigil_noexcept

/// Checks a condition; prints file, line and the expression when it is false.
#define NOEXCEPT_CHECK(...) ::vigil_noexcept::check(static_cast<bool>(__VA_ARGS__), #__VA_ARGS__, __FILE__, __LINE__)
/// Checks that two strings are equal; prints both when they are not.
#define NOEXCEPT_CHECK_EQUAL(got, expected) \
    ::vigil_noexcept::check_equal((got), (expected), #got " == " #expected, __FILE__, __LINE__)

/// Prints the tally; main's return value: 0 when every check passed.
inline int noexcept_report() {
    std::printf("%d checks, %d failed\n", vigil_noexcept::checks, vigil_noexcept::failures);
    return vigil_noexcept::failures == 0 ? 0 : 1;
}
