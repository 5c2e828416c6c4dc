// Test helpers for the two forms of a fallible function (core/error.hpp): try_f(...) returns a
// vigil::result, f(...) is try_f(...).value(). Tests check that both report the same message and,
// on valid input, give the same value.
#pragma once

#include <catch2/catch.hpp>

#include <string>

#include "error_messages.hpp"

namespace vigil_test {

/// Checks a failure both ways: the try_ form returns the error `expected` and the throwing form
/// throws exactly that message.
template <class Try, class Throw>
void check_same_error(Try&& try_form, Throw&& throwing_form, const std::string& expected) {
    const auto r = try_form();
    CHECK(message_of(r) == expected);
    CHECK(thrown_by(throwing_form) == expected);
}

/// Checks a failure both ways when only part of the message is pinned: `outcome` (a try_ form's
/// result) holds an error whose message contains `expected`, and `plain` (the plain form on the
/// same input) throws exactly that message. Returns the message.
template <class Result, class Plain>
std::string same_failure(const Result& outcome, Plain&& plain, const std::string& expected) {
    REQUIRE_FALSE(outcome.has_value());
    const std::string message = message_of(outcome);
    CHECK_THAT(message, Catch::Contains(expected));
    CHECK(thrown_by(plain) == message);
    return message;
}

}  // namespace vigil_test
