// Must not compile: Dempster's rule over mass functions of two different frames (the vehicle frame
// of Table 7.1 and a lane frame). dempster_combine takes two mass functions of one type.
// expect-error: dempster_shafer_mixed_frames.cpp:[0-9:]+ error: no matching function for call to .*dempster_combine
#include "lane_frame.hpp"

int main() {
    namespace ve = vigil::vehicle_evidence;
    constexpr vigil::mass_function<lane_frame> ego_lane{{lane::ego, 0.7}, {vigil::subset<lane_frame>::whole_frame(), 0.3}};
#ifndef VIGIL_COMPILE_FAIL_CONTROL
    return vigil::dempster_combine(ve::aghaar_symmetry, ego_lane).conflict > 0.5;
#else
    return vigil::dempster_combine(ego_lane, ego_lane).conflict > 0.5 && vigil::dempster_combine(ve::aghaar_symmetry, ve::aghaar_symmetry).conflict > 0.5;
#endif
}
