// Without exceptions, a throwing form (here parse_fll) reports through the failure handler
// (VIGIL_FAILURE_HANDLER, core/error.hpp) with the message its try_ form returns. A handler must
// not return: this one compares the message with the try_ form's and ends the program, 0 if equal.
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {
std::string expected;  // try_parse_fll's message, set before the failing call
[[noreturn]] void compare_and_exit(const char* message) {
    const bool same = expected == message;
    std::printf("failure handler: %s\n%s\n", message, same ? "the try_ form's message" : "differs from the try_ form's");
    std::exit(same ? 0 : 1);
}
}  // namespace

#define VIGIL_FAILURE_HANDLER(message) compare_and_exit(message)
#include <vigil/fusion/fuzzy/fll.hpp>

#include "../fusion/fll_samples.hpp"
#include "check.hpp"

int main() {
    const std::string text = vigil_test::fll_error_cases().front().text;  // an unknown term in a rule
    const auto tried = vigil::fuzzy::try_parse_fll(text, "t.fll");
    if (!NOEXCEPT_CHECK(!tried.has_value())) return noexcept_report();
    expected = tried.message();
    (void)vigil::fuzzy::parse_fll(text, "t.fll");  // calls the handler, which exits
    NOEXCEPT_CHECK(!"parse_fll returned from a malformed text");
    return noexcept_report();
}
