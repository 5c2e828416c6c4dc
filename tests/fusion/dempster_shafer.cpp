// Tests of vigil/fusion/dempster_shafer.hpp: Dempster's rule worked by hand on the book's
// Table 7.1 masses and on a 16-hypothesis frame, and checked against a dense brute-force
// reference over all 2^N subsets of random small frames.
#include <catch2/catch.hpp>

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>
#include <vigil/fusion/dempster_shafer.hpp>

using namespace vigil;
using namespace vigil::vehicle_evidence;

namespace {

/// A frame of N hypotheses named h0, h1, ...: for the brute-force and the 16-hypothesis tests.
template <std::size_t N>
struct numbered_frame {
    enum class hypothesis : unsigned {};
    static constexpr std::array<std::string_view, N> names = [] {
        constexpr std::array<std::string_view, 16> all{"h0", "h1", "h2",  "h3",  "h4",  "h5",  "h6",  "h7",
                                                       "h8", "h9", "h10", "h11", "h12", "h13", "h14", "h15"};
        std::array<std::string_view, N> first{};
        for (std::size_t i = 0; i < N; ++i) first[i] = all[i];
        return first;
    }();
};

template <std::size_t N>
subset<numbered_frame<N>> hypotheses(std::initializer_list<unsigned> indices) {
    subset<numbered_frame<N>> s;
    for (unsigned i : indices) s = s | static_cast<typename numbered_frame<N>::hypothesis>(i);
    return s;
}

}  // namespace

TEST_CASE("dempster_combine: two sources of Table 7.1 by hand", "[dempster]") {
    const auto c = dempster_combine(aghaar_symmetry, corner_features);
    // Products: T = .75*.55 + .75*.20 + .10*.55 = .6175; NT = .15*.25 + .15*.20 + .10*.25 = .0925;
    // U = .10*.20 = .02; conflict K = .75*.25 + .15*.55 = .27; normalised by 1 - K = .73.
    CHECK(c.conflict == Approx(0.27).epsilon(1e-12));
    CHECK(c.combined[target] == Approx(0.6175 / 0.73).epsilon(1e-12));
    CHECK(c.combined[non_target] == Approx(0.0925 / 0.73).epsilon(1e-12));
    CHECK(c.combined[unknown] == Approx(0.02 / 0.73).epsilon(1e-12));
    CHECK(c.combined.size() == 3);
}

TEST_CASE("dempster_combine: the three sources of Eq. 7.25", "[dempster]") {
    const std::array<mass, 3> sources{aghaar_symmetry, corner_features, horizontal_lines};
    const auto c = dempster_combine(sources);  // a std::array, no span needed
    // Eq. 7.25 at once: the numerator for Z sums m1(A) m2(B) m3(C) over A∩B∩C = Z.
    // T: every triple of {T, U} except U,U,U:   (.85)(.75)(.80) - (.10)(.20)(.15) = .51 - .003 = .507
    // NT: every triple of {NT, U} except U,U,U: (.25)(.45)(.35) - .003 = .039375 - .003 = .036375
    // U: .10 * .20 * .15 = .003.  Agreement .507 + .036375 + .003 = .546375, conflict .453625.
    const double agree = 0.546375;
    CHECK(c.conflict == Approx(1 - agree).epsilon(1e-12));
    CHECK(c.combined[target] == Approx(0.507 / agree).epsilon(1e-12));
    CHECK(c.combined[non_target] == Approx(0.036375 / agree).epsilon(1e-12));
    CHECK(c.combined[unknown] == Approx(0.003 / agree).epsilon(1e-12));
    // Order does not matter (commutative and associative); any contiguous range will do.
    const std::vector<mass> reordered{sources[2], sources[0], sources[1]};
    CHECK(dempster_combine(reordered).combined[target] == Approx(c.combined[target]).epsilon(1e-14));
    const mass as_c_array[] = {sources[1], sources[2], sources[0]};
    CHECK(dempster_combine(as_c_array).combined[target] == Approx(c.combined[target]).epsilon(1e-14));
    CHECK(try_dempster_combine(std::span<const mass>(sources))->combined[target] == c.combined[target]);
}

TEST_CASE("mass_function: belief, plausibility, pignistic", "[dempster]") {
    const mass& m = aghaar_symmetry;
    CHECK(m.belief(target) == 0.75);
    CHECK(m.plausibility(target) == Approx(0.85));  // .75 + .10
    CHECK(m.belief(unknown) == Approx(1.0));
    CHECK(m.belief(set::empty()) == 0.0);
    CHECK(m.pignistic(status::target) == Approx(0.80));  // .75 + .10 / 2
    CHECK(m.pignistic(status::non_target) == Approx(0.20));
}

TEST_CASE("subset and mass_function print their hypotheses by name", "[dempster]") {
    CHECK(to_string(unknown) == "{T, NT}");
    CHECK(to_string(set::empty()) == "{}");
    CHECK(to_string(~hypotheses<5>({0, 3})) == "{h1, h2, h4}");
    std::ostringstream os;
    os << target << ' ' << aghaar_symmetry;
    CHECK(os.str() == "{T} {m({T})=0.75, m({NT})=0.15, m({T, NT})=0.1}");
}

TEST_CASE("dempster_combine: total conflict (K = 1) is an error, the same from both forms", "[dempster]") {
    const mass sure_yes{{target, 1.0}}, sure_no{{non_target, 1.0}};
    CHECK(dempster_conflict(sure_yes, sure_no) == 1.0);
    const auto r = try_dempster_combine(sure_yes, sure_no);
    REQUIRE_FALSE(r.has_value());
    const std::string message = r.message();
    CHECK(message ==
          "dempster_combine: the two sources are in total conflict (K = 1): every pair of their focal sets is "
          "disjoint, so Eq. 7.25 has nothing to normalise");
    CHECK_THROWS_WITH(dempster_combine(sure_yes, sure_no), Catch::Equals(message));
    CHECK_THROWS_WITH(r.value(), Catch::Equals(message));

    // Over several sources the message says where: source 2 contradicts the combination of 0 and 1.
    const std::array<mass, 3> sources{sure_yes, aghaar_symmetry, sure_no};
    const auto all = try_dempster_combine(sources);
    REQUIRE_FALSE(all.has_value());
    CHECK_THAT(all.message(), Catch::Contains("source 2 and the combination of sources 0 to 1 are in total conflict"));
    CHECK_THROWS_WITH(dempster_combine(sources), Catch::Equals(std::string(all.message())));
}

TEST_CASE("temporal_average (Eq. 7.24)", "[dempster]") {
    const std::array<mass, 2> history{mass{{target, 0.6}, {unknown, 0.4}}, mass{{target, 0.9}, {unknown, 0.1}}};
    const std::array<double, 2> weights{1.0, 2.0};
    const auto m = temporal_average(history, weights);
    CHECK(m[target] == Approx((0.6 + 1.8) / 3));   // .8
    CHECK(m[unknown] == Approx((0.4 + 0.2) / 3));  // .2
    CHECK(m[non_target] == 0.0);
    CHECK(m.size() == 2);
    const std::array<double, 2> zero{0.0, 0.0};
    CHECK_THROWS_WITH(temporal_average(history, zero), Catch::Contains("sum to 0"));
    CHECK_THROWS_WITH(temporal_average(history, std::span<const double>(weights).first(1)),
                      Catch::Contains("expected one weight per frame"));
    const std::array<double, 2> negative{1.0, -1.0};
    CHECK_THROWS_WITH(temporal_average(history, negative), Catch::Contains("weight 1 is -1"));
    const std::array<double, 2> infinite{1.0, std::numeric_limits<double>::infinity()};
    CHECK_THROWS_WITH(temporal_average(history, infinite), Catch::Contains("expected a finite non-negative number"));
}

TEST_CASE("mass_function: bad input", "[dempster]") {
    using Catch::Contains;
    CHECK_THROWS_WITH((mass{{target, 0.5}}), Contains("sum to 0.5"));
    CHECK_THROWS_WITH((mass{{target, 1.2}, {non_target, -0.2}}), Contains("mass of set {T} is 1.2") && Contains("expected a value in [0, 1]"));
    CHECK_THROWS_WITH((mass{{set::empty(), 0.5}, {target, 0.5}}), Contains("empty set"));
    CHECK_THROWS_WITH(set::from_bits(4), Contains("outside the frame"));
    CHECK_THROWS_WITH(set(static_cast<status>(2)), Contains("not one of the frame's 2 hypotheses"));
    mass nan_mass;
    CHECK_THROWS_WITH(nan_mass.add(target, std::numeric_limits<double>::quiet_NaN()), Contains("expected a value in [0, 1]"));
    mass half;  // built step by step and never completed: combining it is a broken precondition
    half.add(target, 0.5);
    CHECK_THROWS_WITH(dempster_combine(half, corner_features), Contains("sum to 0.5"));
    CHECK_THROWS_WITH(try_dempster_combine(half, corner_features), Contains("sum to 0.5"));
    CHECK_THROWS_WITH(dempster_combine(std::span<const mass>()), Contains("no sources"));
}

TEST_CASE("a 16-hypothesis frame costs its focal sets, not 2^16 masses", "[dempster]") {
    using frame16 = numbered_frame<16>;
    using mass16 = mass_function<frame16>;  // default capacity: 32 focal sets
    // The dense mass function this replaces held 2^16 doubles (512 KiB); this one holds 32
    // (subset, mass) pairs and a count: 520 bytes on x86-64.
    static_assert(mass16::capacity == 32);
    static_assert(sizeof(mass16) <= 32 * 2 * sizeof(double) + sizeof(std::size_t));
    static_assert(sizeof(mass_function<frame16, 8>) <= 8 * 2 * sizeof(double) + sizeof(std::size_t));

    // By hand: m1 = {h0,h1}: .6, W: .4; m2 = {h1,h2}: .5, W: .5; m3 = {h3}: .2, W: .8.
    // m1 ⊕ m2 (K = 0): {h1} .3, {h0,h1} .3, {h1,h2} .2, W .2.
    // ⊕ m3: {h3} meets only W: {h3} .2 * .2 = .04, conflict .06 + .06 + .04 = .16; times m3(W) = .8:
    // {h1} .24, {h0,h1} .24, {h1,h2} .16, W .16. Normalised by .84: 2/7, 2/7, 4/21, 4/21 and {h3} 1/21.
    const auto w = subset<frame16>::whole_frame();
    const auto h01 = hypotheses<16>({0, 1}), h12 = hypotheses<16>({1, 2}), h1 = hypotheses<16>({1}), h3 = hypotheses<16>({3});
    const std::array<mass16, 3> sources{mass16{{h01, 0.6}, {w, 0.4}}, mass16{{h12, 0.5}, {w, 0.5}}, mass16{{h3, 0.2}, {w, 0.8}}};
    const auto c = dempster_combine(sources);
    CHECK(c.conflict == Approx(0.16).epsilon(1e-12));
    CHECK(c.combined.size() == 5);
    CHECK(c.combined[h1] == Approx(2.0 / 7).epsilon(1e-12));
    CHECK(c.combined[h01] == Approx(2.0 / 7).epsilon(1e-12));
    CHECK(c.combined[h12] == Approx(4.0 / 21).epsilon(1e-12));
    CHECK(c.combined[w] == Approx(4.0 / 21).epsilon(1e-12));
    CHECK(c.combined[h3] == Approx(1.0 / 21).epsilon(1e-12));
    CHECK(c.combined.belief(h01) == Approx(4.0 / 7).epsilon(1e-12));          // {h1} + {h0,h1}
    CHECK(c.combined.plausibility(h3) == Approx(5.0 / 21).epsilon(1e-12));    // {h3} + W
}

TEST_CASE("capacity overflow is a clear error", "[dempster]") {
    using frame16 = numbered_frame<16>;
    using small = mass_function<frame16, 3>;
    const auto w = subset<frame16>::whole_frame();
    const auto h01 = hypotheses<16>({0, 1}), h12 = hypotheses<16>({1, 2});
    const small a{{h01, 0.5}, {w, 0.5}}, b{{h12, 0.5}, {w, 0.5}};
    // a ⊕ b has 4 focal sets, {h1}, {h0,h1}, {h1,h2}, W: one more than the capacity.
    const auto r = try_dempster_combine(a, b);
    REQUIRE_FALSE(r.has_value());
    CHECK_THAT(r.message(), Catch::Contains("gives more than 3 focal sets"));
    CHECK_THROWS_WITH(dempster_combine(a, b), Catch::Equals(std::string(r.message())));
    CHECK(try_dempster_combine(a, a).has_value());  // {h0,h1}, W: fits

    mass_function<frame16, 2> two;
    two.add(h01, 0.5);
    two.add(w, 0.25);
    two.add(w, 0.25);  // an existing set: no new focal set
    CHECK_THROWS_WITH(two.add(h12, 0.1), Catch::Contains("beyond the capacity of 2"));
    CHECK(two.size() == 2);  // unchanged by the failed add
    CHECK(two[h01] == 0.5);
    CHECK(two[w] == 0.5);
    CHECK(two[h12] == 0.0);

    const std::array<mass_function<frame16, 2>, 2> history{mass_function<frame16, 2>{{h01, 0.5}, {w, 0.5}},
                                                           mass_function<frame16, 2>{{h12, 0.5}, {w, 0.5}}};
    const std::array<double, 2> weights{1.0, 1.0};
    CHECK_THROWS_WITH(temporal_average(history, weights), Catch::Contains("more than 2 focal sets together"));
}

namespace {

/// A dense mass function over all 2^N subsets, indexed by their bits: the reference.
template <std::size_t N>
using dense = std::array<double, std::size_t{1} << N>;

template <std::size_t N>
using full_mass = mass_function<numbered_frame<N>, (std::size_t{1} << N) - 1>;  // never overflows

/// A random mass function of 1 to 6 focal sets (a set drawn twice gets both masses), with its dense twin.
template <std::size_t N>
full_mass<N> random_mass(std::mt19937& rng, dense<N>& reference) {
    std::uniform_int_distribution<std::uint64_t> pick_set(1, (std::uint64_t{1} << N) - 1);
    std::uniform_int_distribution<int> pick_count(1, 6);
    std::uniform_real_distribution<double> pick_weight(0.01, 1.0);
    const int count = pick_count(rng);
    std::vector<std::pair<std::uint64_t, double>> drawn;
    double total = 0;
    for (int i = 0; i < count; ++i) {
        const std::uint64_t bits = pick_set(rng);  // drawn in this order on every compiler
        const double weight = pick_weight(rng);
        drawn.emplace_back(bits, weight);
        total += weight;
    }
    full_mass<N> m;
    reference.fill(0.0);
    for (const auto& [bits, weight] : drawn) {
        m.add(subset<numbered_frame<N>>::from_bits(bits), weight / total);
        reference[bits] += weight / total;
    }
    m.validate();
    return m;
}

template <std::size_t N>
double dense_belief(const dense<N>& m, std::size_t a) {
    double b = 0;
    for (std::size_t s = 1; s < m.size(); ++s)
        if ((s & ~a) == 0) b += m[s];
    return b;
}
template <std::size_t N>
double dense_plausibility(const dense<N>& m, std::size_t a) {
    double p = 0;
    for (std::size_t s = 1; s < m.size(); ++s)
        if ((s & a) != 0) p += m[s];
    return p;
}
template <std::size_t N>
double dense_pignistic(const dense<N>& m, std::size_t h) {
    double p = 0;
    for (std::size_t s = 1; s < m.size(); ++s)
        if ((s >> h) & 1u) p += m[s] / static_cast<double>(std::popcount(s));
    return p;
}

/// Every mass, belief and plausibility of `m` equals the reference's, and every pignistic probability.
template <std::size_t N>
void check_against(const full_mass<N>& m, const dense<N>& reference) {
    using set_type = subset<numbered_frame<N>>;
    for (std::size_t a = 0; a < reference.size(); ++a) {
        const auto s = set_type::from_bits(a);
        CHECK(m[s] == Approx(reference[a]).margin(1e-12));
        CHECK(m.belief(s) == Approx(dense_belief<N>(reference, a)).margin(1e-12));
        CHECK(m.plausibility(s) == Approx(dense_plausibility<N>(reference, a)).margin(1e-12));
    }
    for (std::size_t h = 0; h < N; ++h)
        CHECK(m.pignistic(static_cast<typename numbered_frame<N>::hypothesis>(h)) ==
              Approx(dense_pignistic<N>(reference, h)).margin(1e-12));
}

/// The combination against the reference's unnormalised sums: the conflict K is the sum on the
/// empty set; the rest, divided by 1 - K, is the combination. No sum off the empty set: total
/// conflict, which must be the result's error. Returns 1 for a total conflict.
template <std::size_t N>
int check_combination(const result<combination<full_mass<N>>>& combined, dense<N> sums) {
    const double conflict = sums[0];
    sums[0] = 0;
    double agreement = 0;
    for (double v : sums) agreement += v;
    if (agreement == 0.0) {
        CHECK_THAT(combined.message(), Catch::Contains("total conflict"));
        return 1;
    }
    REQUIRE(combined.has_value());
    CHECK(combined->conflict == Approx(conflict).margin(1e-12));
    for (auto& v : sums) v /= 1.0 - conflict;
    check_against<N>(combined->combined, sums);
    return 0;
}

/// Random triples of mass functions: pairwise and three-way combinations against Eq. 7.25 summed
/// densely over all 2^N x 2^N (x 2^N) pairs (triples) of subsets.
template <std::size_t N>
void compare_with_dense(std::mt19937& rng, int trials) {
    constexpr std::size_t subsets = std::size_t{1} << N;
    int total_conflicts = 0;
    for (int trial = 0; trial < trials; ++trial) {
        std::array<dense<N>, 3> d{};
        const std::array<full_mass<N>, 3> m{random_mass<N>(rng, d[0]), random_mass<N>(rng, d[1]), random_mass<N>(rng, d[2])};
        for (int i = 0; i < 3; ++i) check_against<N>(m[i], d[i]);

        dense<N> pair{}, triple{};
        for (std::size_t x = 0; x < subsets; ++x)
            for (std::size_t y = 0; y < subsets; ++y) {
                pair[x & y] += d[0][x] * d[1][y];
                for (std::size_t z = 0; z < subsets; ++z) triple[x & y & z] += d[0][x] * d[1][y] * d[2][z];
            }
        CHECK(dempster_conflict(m[0], m[1]) == Approx(pair[0]).margin(1e-12));
        total_conflicts += check_combination<N>(try_dempster_combine(m[0], m[1]), pair);
        total_conflicts += check_combination<N>(try_dempster_combine(m), triple);
    }
    INFO("N = " << N << ": " << total_conflicts << " total conflicts in " << trials << " trials");
    CHECK(total_conflicts < trials);
}

}  // namespace

TEST_CASE("dempster_combine agrees with a dense brute force over all 2^N subsets", "[dempster]") {
    std::mt19937 rng(20170707);
    compare_with_dense<3>(rng, 200);
    compare_with_dense<4>(rng, 200);
    compare_with_dense<5>(rng, 100);
    compare_with_dense<6>(rng, 50);
}
