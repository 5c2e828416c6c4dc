// vigil/fusion/fuzzy/output_settings.hpp — how an output variable aggregates, defuzzifies and
// what it reports when no rule fired; how an input variable treats values outside its range.
#pragma once

#include "vigil/core/config.hpp"
#include "vigil/fusion/fuzzy/defuzzifier.hpp"
#include "vigil/fusion/fuzzy/detail/math.hpp"
#include "vigil/fusion/fuzzy/norms.hpp"

namespace vigil::inline VIGIL_ABI::fuzzy {

/// What an input variable does with a crisp value outside [minimum, maximum]. NaN inputs are
/// always rejected. A rejected input is bad data: the engines' try_evaluate returns the error
/// ("fuzzy engine: input 'x' = 10.5 is outside its range [0, 10]", "... is NaN, expected a
/// number"), evaluate fails with it (throws vigil::error).
enum class out_of_range : unsigned char {
    clamp,        // use the nearest end of the range (fuzzylite "lock-range: true"); the default
    error,        // reject the input: an error naming the variable, the value and the range
    extrapolate,  // evaluate the membership functions at the value as given ("lock-range: false")
};

struct output_settings {
    s_norm aggregation = s_norm::maximum;         // Sect. 8.4.2
    defuzzifier defuzzification = centroid();     // Sect. 8.5, Eq. 8.18
    /// The result when no rule fired (no activation degree above 1e-6). NaN by default, as in
    /// fuzzylite ("default: nan"); result.fired tells the two cases apart either way.
    double default_value = detail::nan;
    bool lock_range = false;     // clamp the defuzzified value to the output range
    bool lock_previous = false;  // when no rule fired, repeat the previous value (if given, not NaN)
    friend constexpr bool operator==(const output_settings&, const output_settings&) = default;
};

}  // namespace vigil::inline VIGIL_ABI::fuzzy
