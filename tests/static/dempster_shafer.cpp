// Compile-time Dempster-Shafer: Table 7.1's sources combined by the compiler, against the products
// worked by hand (tests/fusion/dempster_shafer.cpp shows them: T = .6175 / .73, K = .27).
#include <array>
#include <vigil/fusion/dempster_shafer.hpp>

namespace {
using namespace vigil::vehicle_evidence;
constexpr bool close_to(double a, double b) { return a - b <= 1e-12 && b - a <= 1e-12; }

constexpr auto c = vigil::dempster_combine(aghaar_symmetry, corner_features);
static_assert(close_to(c.conflict, 0.27));
static_assert(close_to(c.combined[target], 0.6175 / 0.73));
static_assert(close_to(c.combined[non_target], 0.0925 / 0.73));
static_assert(close_to(c.combined[unknown], 0.02 / 0.73));
static_assert(c.combined.size() == 3);

// All three sources at once from a std::array (Eq. 7.25): T = .507 / .546375.
constexpr std::array<mass, 3> sources{aghaar_symmetry, corner_features, horizontal_lines};
constexpr auto all = vigil::dempster_combine(sources);
static_assert(close_to(all.conflict, 1 - 0.546375) && close_to(all.combined[target], 0.507 / 0.546375));

// Belief and plausibility of source 1: Bel(T) = m(T), Pl(T) = m(T) + m(U).
static_assert(aghaar_symmetry.belief(target) == 0.75 && close_to(aghaar_symmetry.plausibility(target), 0.85));

// Two certain, contradicting sources: K = 1, which dempster_combine reports as an error (in a
// constant expression, a compile error); their conflict alone is readable.
constexpr mass sure_yes{{target, 1.0}}, sure_no{{non_target, 1.0}};
static_assert(vigil::dempster_conflict(sure_yes, sure_no) == 1.0);

// The vacuous mass function is Dempster's neutral element.
static_assert(vigil::dempster_combine(aghaar_symmetry, mass::vacuous()).combined == aghaar_symmetry);

// Sets: the frame's algebra.
static_assert((target | non_target) == unknown && (target & non_target) == set::empty() && ~target == non_target);
static_assert(target.is_subset_of(unknown) && !unknown.is_subset_of(target) && unknown.size() == 2);
static_assert(set::name(status::non_target) == "NT");
}  // namespace
