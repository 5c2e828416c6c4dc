// The error policy's promise (vigil/core/error.hpp), checked the same way in every layer's tests:
// a try_ form returns the error its plain form throws, with the same message.
#pragma once

#include <catch2/catch.hpp>
#include <string>
#include <vigil/core/error.hpp>

namespace vigil_test {

/// Requires that `outcome` (a try_ form's result) holds an error whose message contains
/// `expected`, and that `plain` (a callable running the plain form on the same input) throws
/// vigil::error with exactly that message. Returns the message.
template <class Result, class Plain>
std::string same_failure(const Result& outcome, Plain&& plain, const std::string& expected) {
    REQUIRE_FALSE(outcome.has_value());
    const std::string message = outcome.message();
    CHECK_THAT(message, Catch::Contains(expected));
    std::string thrown = "(nothing thrown)";
    try {
        (void)plain();
    } catch (const vigil::error& e) {
        thrown = e.what();
    }
    CHECK(thrown == message);
    return message;
}

}  // namespace vigil_test
