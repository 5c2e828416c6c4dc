// Must not compile: a misspelt term name ("lft") looked up in a constant expression reaches the
// failure (unknown_term, not constexpr), which makes the initialiser not a constant expression.
// expect-error: unknown_term
#include <vigil/fusion/fuzzy/collision_risk.hpp>

namespace cr = vigil::fuzzy::collision_risk;

int main() {
#ifndef VIGIL_COMPILE_FAIL_CONTROL
    constexpr auto t = cr::yaw["lft"];
#else
    constexpr auto t = cr::yaw["left"];
#endif
    return static_cast<int>(t.index);
}
