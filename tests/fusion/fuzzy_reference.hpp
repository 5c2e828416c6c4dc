// Reference outputs of the book's 45-rule engine (collision_risk::three_input_engine, Sect. 8.6)
// computed by fuzzylite 6 from its FLL export (to_fll(to_engine(...))), printed to 17 digits.
// tests/fusion/fuzzy_vs_fuzzylite.cpp checks fuzzylite and vigil's engines against them to 1e-12,
// so they stay fuzzylite's; tests/noexcept/fusion.cpp, which cannot link fuzzylite, compares with
// them. (vigil's centroid sums in fuzzylite's order: in a build without fused multiply-adds its
// values equal these bit for bit; the checks allow 1e-12.)
#pragma once

#include <array>

namespace vigil_test {

struct risk_reference {
    std::array<double, 3> input;  // yaw (deg), distance (m), angle (deg)
    double fuzzylite_risk;
};

inline constexpr risk_reference book_risk_points[] = {
    {{11.3, 54.4, -49.5}, 0.18149059313570939},  // Fig. 8.3's sample input
    {{-30, 7, -42}, 0.29971773526236095},        // Sect. 8.6 point A (Table 8.1's sign convention)
    {{40, 7, 0}, 0.88235043411263525},           // Sect. 8.6 point B
};

}  // namespace vigil_test
