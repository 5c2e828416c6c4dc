// Must not compile: a compile-time engine with an empty rule base. Its size is part of the type,
// so this is a static_assert even where the engine is not constexpr (it used to be a run-time
// error there).
// expect-error: the rule base is empty
#include <vigil/fusion/fuzzy/collision_risk.hpp>

namespace fz = vigil::fuzzy;
namespace cr = vigil::fuzzy::collision_risk;

int main() {
#ifndef VIGIL_COMPILE_FAIL_CONTROL
    const auto engine = fz::mamdani(fz::inputs(cr::yaw), fz::outputs(cr::risk), fz::rules());
#else
    const auto engine = fz::mamdani(fz::inputs(cr::yaw), fz::outputs(cr::risk),
                                    fz::rules(fz::if_(cr::yaw.is(cr::yaw["left"])).then(cr::risk.is(cr::risk["high"]))));
#endif
    return engine.rule_count > 5;
}
