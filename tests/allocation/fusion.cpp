// Fuzzy evaluation in a loop allocates nothing once its workspace is sized: the run-time engine's
// evaluate(crisp, ws) (the convenience form, returning a view of the workspace) and the
// three-argument form, for the book's 45 rules (centroid), with a bisector, and for an FLL engine
// that aggregates by algebraic sum (no merging per term: the activation lists); the compile-time
// engine allocates never. Values are checked against fuzzylite's outputs (fuzzy_reference.hpp).
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <string>
#include <vector>
#include <vigil/fusion/fuzzy/collision_risk.hpp>
#include <vigil/fusion/fuzzy/fll.hpp>
#include <vigil/fusion/fuzzy/to_engine.hpp>

#include "../fusion/fuzzy_reference.hpp"
#include "../fusion/fuzzylite_peer.hpp"
#include "counting_new.hpp"

namespace fz = vigil::fuzzy;
namespace cr = vigil::fuzzy::collision_risk;

TEST_CASE("allocation: the counter counts") {
    const std::size_t before = vigil_test::allocations();
    std::vector<double> v(100, 1.0);
    const std::size_t after = vigil_test::allocations();
    CHECK(after - before == 1);  // the vector's buffer
    CHECK(v[99] == 1.0);
}

TEST_CASE("allocation: runtime_engine::evaluate(crisp, ws) allocates nothing after the first call") {
    const fz::runtime_engine e(fz::parse_fll(fz::to_fll(fz::to_engine(cr::three_input_engine, "risk45"))));
    fz::runtime_engine::workspace ws;
    const std::vector<double> first{0.0, 50.0, 0.0};
    const std::size_t unsized = vigil_test::allocations();
    (void)e.evaluate(first, ws);  // sizes the workspace
    CHECK(vigil_test::allocations() > unsized);  // the first call did allocate (the counter sees it)
    std::array<double, 3> values{};
    const std::size_t before = vigil_test::allocations();
    for (std::size_t k = 0; k < std::size(vigil_test::book_risk_points); ++k) {
        const auto& point = vigil_test::book_risk_points[k];
        values[k] = e.evaluate(point.input, ws)[0];
    }
    const std::size_t after = vigil_test::allocations();
    CHECK(after == before);
    for (std::size_t k = 0; k < std::size(vigil_test::book_risk_points); ++k)
        CHECK(values[k] == Approx(vigil_test::book_risk_points[k].fuzzylite_risk).margin(1e-12));
}

TEST_CASE("allocation: a workspace from make_workspace() allocates nothing from the first call, every form") {
    fz::runtime_engine e(fz::to_engine(cr::three_input_engine, "risk45"));
    for (const auto d : {fz::centroid(100), fz::bisector(1000), fz::mean_of_maximum(100)}) {
        e.set_defuzzifier(d);
        auto ws = e.make_workspace();
        std::vector<double> out(1, std::nan(""));
        double checksum = 0;
        const std::size_t before = vigil_test::allocations();
        for (const auto& point : vigil_test::book_risk_points) {
            checksum += e.evaluate(point.input, ws)[0];
            e.evaluate(point.input, out, ws);
            checksum += out[0];
            checksum += e.try_evaluate(point.input, ws).value()[0];
        }
        const std::size_t after = vigil_test::allocations();
        INFO(fz::fll_name(d.kind) << " " << d.resolution);
        CHECK(after == before);
        CHECK(std::isfinite(checksum));
    }
}

TEST_CASE("allocation: an engine without merging per term (algebraic sum), second evaluation") {
    const std::string text = vigil_test::fusion_data("shapes.fll");
    REQUIRE(!text.empty());
    const fz::runtime_engine e(fz::parse_fll(text, "shapes.fll"));
    fz::runtime_engine::workspace ws;
    (void)e.evaluate(std::vector<double>{0.5, 0.5}, ws);
    std::vector<double> in(2);
    double checksum = 0;
    const std::size_t before = vigil_test::allocations();
    for (int i = 0; i < 50; ++i) {
        in[0] = -6 + 0.25 * i;
        in[1] = 0.02 * i;
        for (double v : e.evaluate(in, ws)) checksum += std::isnan(v) ? 0 : v;
    }
    const std::size_t after = vigil_test::allocations();
    CHECK(after == before);
    CHECK(std::isfinite(checksum));
}

TEST_CASE("allocation: static_engine::evaluate allocates never") {
    const std::size_t before = vigil_test::allocations();
    double sum = 0;
    for (const auto& point : vigil_test::book_risk_points) sum += cr::three_input_engine.evaluate(point.input)[0];
    const std::size_t after = vigil_test::allocations();
    CHECK(after == before);
    CHECK(std::isfinite(sum));
}
