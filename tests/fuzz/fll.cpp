// Fuzz target: the FLL reader of the run-time fuzzy engine, through both forms. try_parse_fll and
// parse_fll must agree (the same error message, or engines that write the same FLL); an engine that
// loads is validated and evaluated, by try_evaluate and evaluate, at the middle of every input
// range and at NaN, and the two forms must agree again. A disagreement aborts: the fuzzer reports it.
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>
#include <vigil/fusion/fuzzy/fll.hpp>

#include "../support/error_messages.hpp"
#include "fuzz_target.hpp"

namespace {

void require(bool agree) {
    if (!agree) std::abort();
}

/// Both forms of evaluate at `crisp`: the same message, or the same values (NaN equal to NaN).
void evaluate_both_ways(const vigil::fuzzy::engine& e, const std::vector<double>& crisp) {
    const auto tried = e.try_evaluate(crisp);
    std::vector<double> values;
    const std::string thrown = vigil_test::thrown_by([&] { return values = e.evaluate(crisp); });
    require(thrown == vigil_test::message_of(tried));
    if (!tried) return;
    require(values.size() == tried->size());
    for (std::size_t i = 0; i < values.size(); ++i)
        require(values[i] == (*tried)[i] || (values[i] != values[i] && (*tried)[i] != (*tried)[i]));
}

}  // namespace

VIGIL_FUZZ_TARGET({
    const auto tried = vigil::fuzzy::try_parse_fll(input, "fuzz input");
    vigil::fuzzy::engine e;
    const std::string thrown = vigil_test::thrown_by([&] { return e = vigil::fuzzy::parse_fll(input, "fuzz input"); });
    require(thrown == vigil_test::message_of(tried));
    if (!tried) return 0;
    require(vigil::fuzzy::to_fll(*tried) == vigil::fuzzy::to_fll(e));
    require(e.try_validate().has_value());  // parse_fll validates what it returns
    std::vector<double> crisp;
    for (const auto& in : e.inputs) crisp.push_back((in.minimum + in.maximum) / 2);
    evaluate_both_ways(e, crisp);
    crisp.assign(e.inputs.size(), std::numeric_limits<double>::quiet_NaN());
    evaluate_both_ways(e, crisp);
})
