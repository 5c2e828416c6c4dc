// Must not compile: a set of one frame (the lanes) asked of a mass function of another (the
// vehicle frame of Table 7.1). subset<lane_frame> and subset<vehicle_evidence::frame> are
// different types with no conversion between them.
// expect-error: dempster_shafer_foreign_frame.cpp:[0-9:]+ error: (cannot convert|no viable conversion from) .*subset<lane_frame>.* to .*subset<vigil::.*vehicle_evidence::frame>
#include "lane_frame.hpp"

int main() {
    namespace ve = vigil::vehicle_evidence;
    constexpr vigil::subset<lane_frame> ego = lane::ego;
    (void)ego;
#ifndef VIGIL_COMPILE_FAIL_CONTROL
    return ve::aghaar_symmetry.belief(ego) > 0.5;
#else
    return ve::aghaar_symmetry.belief(ve::target) > 0.5;
#endif
}
