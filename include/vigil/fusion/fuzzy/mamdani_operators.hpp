// vigil/fusion/fuzzy/mamdani_operators.hpp — the operators of a Mamdani rule block.
#pragma once

#include "vigil/core/config.hpp"
#include "vigil/fusion/fuzzy/norms.hpp"

namespace vigil::inline VIGIL_ABI::fuzzy {

/// The book's engine (Sect. 8.4): AND = minimum, OR = maximum, implication = minimum.
struct mamdani_operators {
    t_norm conjunction = t_norm::minimum;
    s_norm disjunction = s_norm::maximum;
    t_norm implication = t_norm::minimum;  // minimum (Mamdani) or algebraic_product (Larsen)
    friend constexpr bool operator==(const mamdani_operators&, const mamdani_operators&) = default;
};

}  // namespace vigil::inline VIGIL_ABI::fuzzy
