// The message of a failure either way it is reported: thrown by a plain form, held by the result
// of a try_ form (core/error.hpp). No test framework: the fuzz targets use it too.
#pragma once

#include <string>
#include <vigil/core/error.hpp>

namespace vigil_test {

/// The message of the vigil::error that f() throws, or "no error".
template <class F>
std::string thrown_by(F&& f) {
    try {
        (void)f();
    } catch (const vigil::error& e) {
        return e.what();
    }
    return "no error";
}

/// The message of a result: its error's, or "no error" when it holds a value.
template <class Result>
std::string message_of(const Result& r) {
    return r.has_value() ? "no error" : r.message();
}

}  // namespace vigil_test
