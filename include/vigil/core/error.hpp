// vigil's error policy (DESIGN.md, "Bad input", "Embeddable"): one error type, vigil::error; one
// way to fail, vigil::fail; and vigil::result<T>, the value-or-error that the try_ forms of every
// fallible function return, with or without exceptions.
//
// - Bad data (a malformed file, a singular system, a value outside a variable's range) is
//   reported by the try_ form as a result holding the error; the plain form is try_(...).value(),
//   which throws that same error, or, built without exceptions, calls the failure handler.
// - Broken preconditions (an empty view, an ROI outside the image, a negative size) call fail(),
//   which throws vigil::error or, without exceptions, calls the failure handler.
//
// The failure handler: define VIGIL_FAILURE_HANDLER(message) before including vigil (the same
// definition in every translation unit) to take over every failure; `message` is a const char*,
// the handler must not return (vigil aborts if it does). Without it, vigil throws when exceptions
// are on and otherwise writes "vigil: <message>" to stderr and calls std::abort().
#pragma once

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

#include "vigil/core/config.hpp"

namespace vigil::inline VIGIL_ABI {

/// Every failure's description: the message names the file or function, the element and what was
/// expected, e.g. "integral_image: image 70000x70000 has 4.9e9 pixels, the 32-bit sum supports ...".
/// Thrown when exceptions are on; held by vigil::result in both modes.
class error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Reports `e` by the policy above: the failure handler, or a throw, or stderr and abort.
[[noreturn]] [[gnu::cold]] inline void fail(const error& e) {
#if defined(VIGIL_FAILURE_HANDLER)
    VIGIL_FAILURE_HANDLER(e.what());
    std::abort();
#elif VIGIL_EXCEPTIONS
    throw e;
#else
    std::fputs("vigil: ", stderr);
    std::fputs(e.what(), stderr);
    std::fputc('\n', stderr);
    std::abort();
#endif
}

/// Fails with vigil::error(message). Kept out of line of the hot code by [[noreturn]] and cold.
[[noreturn]] [[gnu::cold]] inline void fail(const std::string& message) { fail(error(message)); }

/// A T or the vigil::error that prevented it: what every try_ function returns. Like
/// std::expected<T, vigil::error> (C++23) in the parts vigil uses. value() on an error fails with
/// that error (throws it, or calls the failure handler), so `try_f(x).value()` is `f(x)`.
template <class T>
class [[nodiscard]] result {
public:
    using value_type = T;
    using error_type = vigil::error;

    result(T value) : state_(std::in_place_index<0>, std::move(value)) {}         // NOLINT: implicit
    result(error_type failure) : state_(std::in_place_index<1>, std::move(failure)) {}  // NOLINT

    [[nodiscard]] bool has_value() const noexcept { return state_.index() == 0; }
    explicit operator bool() const noexcept { return has_value(); }

    /// The value; fails with the held error when there is none.
    [[nodiscard]] T& value() & { return checked(); }
    [[nodiscard]] const T& value() const& { return const_cast<result&>(*this).checked(); }
    [[nodiscard]] T&& value() && { return std::move(checked()); }
    /// The value or `fallback` when there is an error.
    template <class U>
    [[nodiscard]] T value_or(U&& fallback) const& {
        return has_value() ? *std::get_if<0>(&state_) : static_cast<T>(std::forward<U>(fallback));
    }

    /// The value; the caller has checked has_value() (checked anyway: fails on an error).
    [[nodiscard]] T& operator*() & { return checked(); }
    [[nodiscard]] const T& operator*() const& { return const_cast<result&>(*this).checked(); }
    [[nodiscard]] T&& operator*() && { return std::move(checked()); }
    [[nodiscard]] T* operator->() { return &checked(); }
    [[nodiscard]] const T* operator->() const { return &const_cast<result&>(*this).checked(); }

    /// The error; fails (with a message saying so) when the result holds a value.
    [[nodiscard]] const error_type& error() const& {
        if (has_value()) fail(error_type("result: error() called on a result that holds a value"));
        return *std::get_if<1>(&state_);
    }
    /// The message of the error, or "" when the result holds a value.
    [[nodiscard]] const char* message() const noexcept { return has_value() ? "" : std::get_if<1>(&state_)->what(); }

private:
    T& checked() {
        if (!has_value()) fail(*std::get_if<1>(&state_));
        return *std::get_if<0>(&state_);
    }
    std::variant<T, error_type> state_;
};

/// The result of a fallible operation that gives no value: success, or the error.
template <>
class [[nodiscard]] result<void> {
public:
    using value_type = void;
    using error_type = vigil::error;

    result() = default;
    result(error_type failure) : failure_(std::move(failure)), failed_(true) {}  // NOLINT: implicit

    [[nodiscard]] bool has_value() const noexcept { return !failed_; }
    explicit operator bool() const noexcept { return has_value(); }
    /// Fails with the held error, if any.
    void value() const {
        if (failed_) fail(failure_);
    }
    [[nodiscard]] const error_type& error() const& {
        if (!failed_) fail(error_type("result: error() called on a result that holds a value"));
        return failure_;
    }
    [[nodiscard]] const char* message() const noexcept { return failed_ ? failure_.what() : ""; }

private:
    error_type failure_{""};
    bool failed_ = false;
};

/// 'text' in single quotes, for naming files and elements in messages. (Written as appends:
/// g++ 12 warns falsely, -Wrestrict, on "literal" + std::string temporaries at -O2.)
[[nodiscard]] inline std::string in_quotes(std::string_view text) {
    std::string out;
    out.reserve(text.size() + 2);
    out += '\'';
    out += text;
    out += '\'';
    return out;
}

}  // namespace vigil::inline VIGIL_ABI
