// vigil/fusion/fuzzy/collision_risk.hpp — the book's fuzzy fusion system for crash risk
// (Chapter 8): the eight inputs and 23 linguistic terms of Table 8.1, the output risk level in
// [0, 1], the 45-rule three-input experiment of Sect. 8.6 and a complete eight-input knowledge
// base written as 63 rules that cover all 3,240 combinations of input terms.
//
// Parameters are chosen inside the ranges of Table 8.1 (the book does not print them):
//   yaw   [-65, 65] deg   left  = z_sigmoid(-15, 0.3)  centre = gaussian(0, 15)  right = s_sigmoid(15, 0.3)
//   pitch [-45, 45] deg   up    = z_sigmoid(-10, 0.4)  centre = gaussian(0, 10)  down  = s_sigmoid(10, 0.4)
//   roll  [-45, 45] deg   left  = z_sigmoid(-10, 0.4)  middle = gaussian(0, 10)  right = s_sigmoid(10, 0.4)
//   eye [0, 1]: closed = singleton(1), open = singleton(0); yawning [0, 1]: yawning = singleton(1),
//   normal = singleton(0); nodding [0, 1]: nodding = singleton(1), normal = singleton(0)
//   distance [0, 100] m   very_close = left_trapezoid(5, 10)  close = triangle(7, 15, 23)
//                         medium = triangle(20, 30, 40)  far = triangle(37, 50, 63)
//                         very_far = right_trapezoid(50, 65)
//   angle [-60, 60] deg   left_lane = z_sigmoid(-12, 0.5)  same_lane = gaussian(0, 6)
//                         right_lane = s_sigmoid(12, 0.5)
//   risk  [0, 1]          very_low = triangle(0, 0, .25)  low = (0, .25, .5)  medium = (.25, .5, .75)
//                         high = (.5, .75, 1)  very_high = (.75, 1, 1)
// Sign convention: Table 8.1's, negative angles to the left (yaw left = looking left, vehicle
// angle left = vehicle in the left lane). Sect. 8.6 writes V2 "in the left lane" at +42 deg; in
// this convention that vehicle is at -42 deg.
#pragma once

#include <array>
#include <cstddef>

#include "vigil/core/config.hpp"
#include "vigil/fusion/fuzzy/membership.hpp"
#include "vigil/fusion/fuzzy/rule.hpp"
#include "vigil/fusion/fuzzy/static_engine.hpp"
#include "vigil/fusion/fuzzy/variable.hpp"

namespace vigil::inline VIGIL_ABI::fuzzy::collision_risk {

struct yaw_tag;
struct pitch_tag;
struct roll_tag;
struct eye_tag;
struct yawning_tag;
struct nodding_tag;
struct distance_tag;
struct angle_tag;
struct risk_tag;

// Table 8.1 — driver's head pose.
inline constexpr auto yaw = input<yaw_tag>("yaw", -65, 65, term{"left", z_sigmoid(-15, 0.3)},
                                           term{"centre", gaussian(0, 15)}, term{"right", s_sigmoid(15, 0.3)});
inline constexpr auto pitch = input<pitch_tag>("pitch", -45, 45, term{"up", z_sigmoid(-10, 0.4)},
                                               term{"centre", gaussian(0, 10)}, term{"down", s_sigmoid(10, 0.4)});
inline constexpr auto roll = input<roll_tag>("roll", -45, 45, term{"left", z_sigmoid(-10, 0.4)},
                                             term{"middle", gaussian(0, 10)}, term{"right", s_sigmoid(10, 0.4)});
// Table 8.1 — driver drowsiness (Eq. 8.9 singletons: 1 = true, 0 = false).
inline constexpr auto eye = input<eye_tag>("eye", 0, 1, term{"closed", singleton(1)}, term{"open", singleton(0)});
inline constexpr auto yawning = input<yawning_tag>("yawning", 0, 1, term{"yawning", singleton(1)},
                                                   term{"normal", singleton(0)});
inline constexpr auto nodding = input<nodding_tag>("nodding", 0, 1, term{"nodding", singleton(1)},
                                                   term{"normal", singleton(0)});
// Table 8.1 — vehicle detection.
inline constexpr auto distance = input<distance_tag>(
    "distance", 0, 100, term{"very_close", left_trapezoid(5, 10)}, term{"close", triangle(7, 15, 23)},
    term{"medium", triangle(20, 30, 40)}, term{"far", triangle(37, 50, 63)}, term{"very_far", right_trapezoid(50, 65)});
inline constexpr auto angle = input<angle_tag>("angle", -60, 60, term{"left_lane", z_sigmoid(-12, 0.5)},
                                               term{"same_lane", gaussian(0, 6)}, term{"right_lane", s_sigmoid(12, 0.5)});
// The output risk level in [0, 1] (Sect. 8.7), centroid defuzzification (Sect. 8.5).
inline constexpr auto risk = output<risk_tag>("risk", 0, 1, term{"very_low", triangle(0, 0, 0.25)},
                                              term{"low", triangle(0, 0.25, 0.5)}, term{"medium", triangle(0.25, 0.5, 0.75)},
                                              term{"high", triangle(0.5, 0.75, 1)}, term{"very_high", triangle(0.75, 1, 1)});

/// Term indices in the order above.
enum yaw_term : std::size_t { yaw_left, yaw_centre, yaw_right };
enum distance_term : std::size_t { very_close, close, medium_distance, far, very_far };
enum angle_term : std::size_t { left_lane, same_lane, right_lane };
enum risk_term : std::size_t { very_low, low, medium_risk, high, very_high };

/// The knowledge behind the 45 rules of Sect. 8.6 (yaw x distance x angle):
///  - a vehicle in the same lane: very close -> very high ... very far -> very low, one level
///    lower when the driver looks ahead (yaw centre);
///  - a vehicle in another lane: very close -> medium, close -> low, else very low when the driver
///    looks ahead; one level lower when the driver looks towards it; when the driver looks to
///    the other side: very close -> very high, close -> high, else low (Sect. 8.4's sample rule
///    "yaw left and vehicle in the right lane -> very high").
constexpr risk_term attentive_risk(std::size_t y, std::size_t d, std::size_t a) {
    if (a == same_lane) {
        const std::size_t base = 4 - d;
        return static_cast<risk_term>(y == yaw_centre ? (base > 0 ? base - 1 : 0) : base);
    }
    const std::size_t base = d < 2 ? 2 - d : 0;
    const bool towards = (y == yaw_left && a == left_lane) || (y == yaw_right && a == right_lane);
    if (y == yaw_centre) return static_cast<risk_term>(base);
    if (towards) return static_cast<risk_term>(base > 0 ? base - 1 : 0);
    return static_cast<risk_term>(d == very_close ? 4 : d == close ? 3 : 1);
}

/// Risk when the head is pitched or rolled away (not watching the road): the same lane by
/// distance (very close -> very high ...), other lanes very close -> high, close -> medium, else low.
constexpr risk_term distracted_risk(std::size_t d, std::size_t a) {
    if (a == same_lane) return static_cast<risk_term>(4 - d);
    return static_cast<risk_term>(d == very_close ? 3 : d == close ? 2 : 1);
}

namespace detail {
template <std::size_t N, class F>
constexpr auto generate(F f) {
    std::array<decltype(f(std::size_t{0})), N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = f(i);
    return out;
}
}  // namespace detail

/// The 45 rules of Sect. 8.6, one per combination of yaw (3) x distance (5) x angle (3):
///   if yaw is Y and distance is D and angle is A then risk is attentive_risk(Y, D, A)
constexpr auto three_input_rules() {
    return detail::generate<45>([](std::size_t i) {
        const std::size_t y = i / 15, d = (i / 3) % 5, a = i % 3;
        return if_(yaw.is({y}) && distance.is({d}) && angle.is({a})).then(risk.is({attentive_risk(y, d, a)}));
    });
}

/// The three-input engine of Sect. 8.6 (Fig. 8.3, 8.5-8.8); inputs (yaw, distance, angle).
inline constexpr auto three_input_engine = mamdani(inputs(yaw, distance, angle), outputs(risk), rules(three_input_rules()));

/// The complete eight-input knowledge base (Sect. 8.6: prod N_k = 3,240 combinations), 63 rules:
///   if eye is closed then risk is very_high
///   if eye is open and nodding is nodding then risk is high
///   if eye is open and nodding is normal and yawning is yawning then risk is medium
///   45 x: if <alert> and pitch is centre and roll is middle and yaw is Y and distance is D and
///         angle is A then risk is attentive_risk(Y, D, A)
///   15 x: if <alert> and (pitch is up or pitch is down or roll is left or roll is right) and
///         distance is D and angle is A then risk is distracted_risk(D, A)
/// where <alert> = eye is open and nodding is normal and yawning is normal.
constexpr auto eight_input_rules() {
    const auto closed = eye["closed"], open = eye["open"];
    const auto nod = nodding["nodding"], no_nod = nodding["normal"];
    const auto yawn = yawning["yawning"], no_yawn = yawning["normal"];
    const auto alert = eye.is(open) && nodding.is(no_nod) && yawning.is(no_yawn);
    const auto looking_ahead = pitch.is(pitch["centre"]) && roll.is(roll["middle"]);
    const auto head_away =
        pitch.is(pitch["up"]) || pitch.is(pitch["down"]) || roll.is(roll["left"]) || roll.is(roll["right"]);
    return rules(if_(eye.is(closed)).then(risk.is({very_high})),
                 if_(eye.is(open) && nodding.is(nod)).then(risk.is({high})),
                 if_(eye.is(open) && nodding.is(no_nod) && yawning.is(yawn)).then(risk.is({medium_risk})),
                 detail::generate<45>([=](std::size_t i) {
                     const std::size_t y = i / 15, d = (i / 3) % 5, a = i % 3;
                     return if_(alert && looking_ahead && yaw.is({y}) && distance.is({d}) && angle.is({a}))
                         .then(risk.is({attentive_risk(y, d, a)}));
                 }),
                 detail::generate<15>([=](std::size_t i) {
                     const std::size_t d = i / 3, a = i % 3;
                     return if_(alert && head_away && distance.is({d}) && angle.is({a})).then(risk.is({distracted_risk(d, a)}));
                 }));
}

/// The eight-input engine; inputs (yaw, pitch, roll, eye, yawning, nodding, distance, angle).
inline constexpr auto eight_input_engine =
    mamdani(inputs(yaw, pitch, roll, eye, yawning, nodding, distance, angle), outputs(risk), eight_input_rules());

}  // namespace vigil::inline VIGIL_ABI::fuzzy::collision_risk
