// vigil/fusion/fuzzy/detail/messages.hpp — the wording shared by the fuzzy layer's errors, so that
// the compile-time engine, the run-time engine and the FLL reader say the same thing the same way.
#pragma once

#include <charconv>
#include <string>
#include <string_view>

#include "vigil/core/error.hpp"

namespace vigil::inline VIGIL_ABI::fuzzy::detail {

/// `v` in the shortest form that reads back to the same double; nan, inf, -inf as FLL writes them.
inline std::string number_text(double v) {
    if (v != v) return "nan";
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);  // "inf", "-inf" for the infinities
    return std::string(buf, r.ptr);
}

/// The names of `items` (anything with a .name: terms, variables), comma-separated: "left, centre, right".
template <class Items>
std::string name_list(const Items& items) {
    std::string list;
    for (const auto& item : items) {
        if (!list.empty()) list += ", ";
        list += item.name;
    }
    return list;
}

/// The error of an input that an engine rejects (both engines reject the same inputs, see
/// detail::rejected): "fuzzy engine: input 'x' is NaN, expected a number" or "fuzzy engine: input
/// 'x' = 10.5 is outside its range [0, 10]".
inline error input_error(std::string_view name, double x, double minimum, double maximum) {
    std::string m = "fuzzy engine: input " + in_quotes(name);
    if (x != x) return error(m + " is NaN, expected a number");
    return error(m + " = " + number_text(x) + " is outside its range [" + number_text(minimum) + ", " +
                 number_text(maximum) + "]");
}

}  // namespace vigil::inline VIGIL_ABI::fuzzy::detail
