// vigil/fusion/fuzzy/to_engine.hpp — the run-time engine equal to a compile-time one, e.g. to
// write it as FLL (to_fll(to_engine(e))) or to tune it at run time.
#pragma once

#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/fusion/fuzzy/engine.hpp"
#include "vigil/fusion/fuzzy/rule.hpp"
#include "vigil/fusion/fuzzy/static_engine.hpp"

namespace vigil::inline VIGIL_ABI::fuzzy {

namespace detail {
template <class E, class Tag>
void emit(const is_expr<Tag>& x, std::vector<rule_spec::node>& out);
template <class E, class X>
void emit(const not_expr<X>& x, std::vector<rule_spec::node>& out);
template <class E, class L, class R>
void emit(const and_expr<L, R>& x, std::vector<rule_spec::node>& out);
template <class E, class L, class R>
void emit(const or_expr<L, R>& x, std::vector<rule_spec::node>& out);

template <class E, class Tag>
void emit(const is_expr<Tag>& x, std::vector<rule_spec::node>& out) {
    out.push_back({rule_spec::op::proposition, E::template input_index<Tag>, x.term});
}
template <class E, class X>
void emit(const not_expr<X>& x, std::vector<rule_spec::node>& out) {
    emit<E>(x.operand, out);
    out.push_back({rule_spec::op::negate, 0, 0});
}
template <class E, class L, class R>
void emit(const and_expr<L, R>& x, std::vector<rule_spec::node>& out) {
    emit<E>(x.left, out);
    emit<E>(x.right, out);
    out.push_back({rule_spec::op::conjunction, 0, 0});
}
template <class E, class L, class R>
void emit(const or_expr<L, R>& x, std::vector<rule_spec::node>& out) {
    emit<E>(x.left, out);
    emit<E>(x.right, out);
    out.push_back({rule_spec::op::disjunction, 0, 0});
}
template <class V>
std::vector<named_term> terms_of(const V& v) {
    std::vector<named_term> t;
    for (const auto& x : v.terms) t.push_back({std::string(x.name), x.function});
    return t;
}
}  // namespace detail

/// The run-time engine of `s`. Cannot fail: everything engine::try_validate checks, the static
/// engine's type and constructor have checked (the final validate() states that invariant).
template <class In, class Out, class R>
engine to_engine(const static_engine<In, Out, R>& s, std::string name = "engine") {
    using E = static_engine<In, Out, R>;
    engine e;
    e.name = std::move(name);
    std::apply([&](const auto&... v) { (e.inputs.push_back({std::string(v.name), v.minimum, v.maximum, detail::terms_of(v), v.range_policy}), ...); },
               s.input_variables);
    std::apply([&](const auto&... v) { (e.outputs.push_back({std::string(v.name), v.minimum, v.maximum, detail::terms_of(v), v.settings}), ...); },
               s.output_variables);
    rule_block_spec block;
    block.name = "rules";
    block.operators = s.operators;
    std::apply(
        [&](const auto&... group) {
            auto one = [&](const auto& g) {
                using traits = detail::rule_group_traits<std::remove_cvref_t<decltype(g)>>;
                const auto* first = traits::begin(g);
                for (std::size_t i = 0; i < traits::size; ++i) {
                    rule_spec r;
                    detail::emit<E>(first[i].condition, r.antecedent);
                    using rule_type = typename traits::rule_type;
                    r.consequents.push_back({E::template output_index<typename rule_type::output_tag>, first[i].term});
                    r.weight = first[i].weight;
                    block.rules.push_back(std::move(r));
                }
            };
            (one(group), ...);
        },
        s.rule_groups);
    e.rule_blocks.push_back(std::move(block));
    e.validate();
    return e;
}

}  // namespace vigil::inline VIGIL_ABI::fuzzy
