// vigil/fusion/fuzzy/detail/inference.hpp — the Mamdani steps shared by the compile-time and the
// run-time engines: firing (Eq. 8.17), implication, aggregation (Sect. 8.4.2), defuzzification.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <initializer_list>

#include "vigil/core/config.hpp"
#include "vigil/fusion/fuzzy/defuzzifier.hpp"
#include "vigil/fusion/fuzzy/membership.hpp"
#include "vigil/fusion/fuzzy/norms.hpp"
#include "vigil/fusion/fuzzy/output_settings.hpp"

namespace vigil::inline VIGIL_ABI::fuzzy::detail {

/// One fired rule's consequent: output term index and activation degree (weight x antecedent).
struct activation {
    std::size_t term = 0;
    double degree = 0;
};

/// fuzzylite fires a rule when its degree exceeds 0 by more than the comparison tolerance.
constexpr bool fires(double degree) { return greater(degree, 0.0, comparison_tolerance); }

/// Whether an engine rejects crisp input `x` of a variable with range [minimum, maximum]: NaN
/// always, a value outside the range under out_of_range::error. Both engines check every input so
/// before fuzzifying any, and word the error by detail::input_error (messages.hpp).
constexpr bool rejected(double x, double minimum, double maximum, out_of_range policy) {
    return is_nan(x) || (policy == out_of_range::error && (x < minimum || x > maximum));
}

/// The value an accepted input is fuzzified at: clamped to the range under out_of_range::clamp.
constexpr double fuzzified_at(double x, double minimum, double maximum, out_of_range policy) {
    if (policy == out_of_range::clamp && (x < minimum || x > maximum)) return x < minimum ? minimum : maximum;
    return x;
}

/// Whether max-aggregation of rule-by-rule implications equals implication with the largest
/// degree per term: true for minimum, product and bounded difference (monotone, exact in
/// floating point), so those engines aggregate one clipped set per term, not one per rule.
constexpr bool collapsible(s_norm aggregation, t_norm /*every supported implication*/) {
    return aggregation == s_norm::maximum;
}

/// Merges activations of the same term (keeping the largest degree), in place; returns the count.
constexpr std::size_t collapse(activation* acts, std::size_t n) {
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
        std::size_t j = 0;
        while (j < m && acts[j].term != acts[i].term) ++j;
        if (j == m) acts[m++] = acts[i];
        else if (acts[i].degree > acts[j].degree) acts[j].degree = acts[i].degree;
    }
    return m;
}

/// The aggregated output set mu_C(x) of Eq. 8.17: aggregation over the activations of
/// implication(mu_term(x), degree), starting from 0, in activation order (as fuzzylite).
struct aggregated_set {
    const membership_function* terms;
    const activation* acts;
    std::size_t count;
    t_norm implication;
    s_norm aggregation;

    constexpr double operator()(double x) const {
        double mu = 0.0;
        if (aggregation == s_norm::maximum && implication == t_norm::minimum) {  // the book's engine
            for (std::size_t k = 0; k < count; ++k) {
                const double m = terms[acts[k].term](x);
                const double clipped = m < acts[k].degree ? m : acts[k].degree;
                mu = clipped > mu ? clipped : mu;
            }
            return mu;
        }
        for (std::size_t k = 0; k < count; ++k)
            mu = apply(aggregation, mu, apply(implication, terms[acts[k].term](x), acts[k].degree));
        return mu;
    }
};

template <class F>
constexpr void with_shape(shape k, F&& f) {
    switch (k) {
        case shape::triangle: f.template operator()<shape::triangle>(); break;
        case shape::trapezoid: f.template operator()<shape::trapezoid>(); break;
        case shape::left_trapezoid: f.template operator()<shape::left_trapezoid>(); break;
        case shape::right_trapezoid: f.template operator()<shape::right_trapezoid>(); break;
        case shape::ramp: f.template operator()<shape::ramp>(); break;
        case shape::rectangle: f.template operator()<shape::rectangle>(); break;
        case shape::singleton: f.template operator()<shape::singleton>(); break;
        case shape::gaussian: f.template operator()<shape::gaussian>(); break;
        case shape::sigmoid: f.template operator()<shape::sigmoid>(); break;
        case shape::bell: f.template operator()<shape::bell>(); break;
        case shape::pi_shape: f.template operator()<shape::pi_shape>(); break;
        case shape::s_shape: f.template operator()<shape::s_shape>(); break;
        case shape::z_shape: f.template operator()<shape::z_shape>(); break;
        case shape::sigmoid_difference: f.template operator()<shape::sigmoid_difference>(); break;
    }
}

/// The first sample index whose x_i = minimum + (i + 0.5) dx may be >= v (conservative: earlier).
constexpr int first_sample_at_or_after(double v, double minimum, double dx, int n) {
    const double t = (v - minimum) / dx - 0.5;
    if (!(t > 1.0)) return 0;  // also NaN, -inf
    if (t >= n) return n;
    return static_cast<int>(t) - 1;
}
/// One past the last sample index whose x_i may be <= v (conservative: later).
constexpr int end_sample_at_or_before(double v, double minimum, double dx, int n) {
    const double t = (v - minimum) / dx - 0.5;
    if (!(t < n - 2.0)) return n;  // also NaN, +inf
    if (t < -1.0) return 0;
    return static_cast<int>(t < 0 ? 0 : t) + 2;
}

/// Whether v is a positive power of two whose reciprocal is a normal double (then a / v and
/// a * (1 / v) are the same real number, so equal after rounding, for every a).
constexpr bool is_power_of_two(double v) {
    if (!(v > 0x1p-1022 && v < 0x1p1022)) return false;
    return (std::bit_cast<std::uint64_t>(v) & 0x000fffffffffffffull) == 0;
}

/// fuzzylite's running sums of the centroid (Eq. 8.18) over the samples y[i - offset] at
/// x_i = minimum + (i + 0.5) dx, i in [begin, end), in its order and with its expressions, so
/// that the sums are bit-identical to fuzzylite's. Samples outside [begin, end) must be 0: they
/// add exactly nothing (0 y x_i is +-0), so the caller passes only the range a term touched.
constexpr void centroid_sums(const double* y, int offset, int begin, int end, double minimum, double dx,
                             double& centroid_sum, double& area) {
    double middle = begin + 0.5;  // i + 0.5, exact
    for (int i = begin; i < end; ++i, middle += 1.0) {
        const double x = minimum + middle * dx;
        const double v = y[i - offset];
        centroid_sum += v * x;
        area += v;
    }
}

/// The centroid of Eq. 8.18 with fuzzylite's sampling, computed term by term over blocks of
/// samples: each activation is evaluated only on the samples of its support (elsewhere its
/// implication is exactly 0 and leaves the aggregate unchanged), with the shape dispatched once
/// per term, and the linear pieces of triangles, trapezoids and ramps found by a few tolerant
/// comparisons and then evaluated by membership_function's own expression, branch-free. The
/// aggregate at every sample is fuzzylite's value bit for bit and the sums are fuzzylite's
/// (centroid_sums): the result equals fuzzylite's.
constexpr double block_centroid(const membership_function* terms, const activation* acts, std::size_t count,
                                double minimum, double maximum, int n, t_norm implication, s_norm aggregation) {
    constexpr int block = 1024;
    const double dx = (maximum - minimum) / n;
    double area = 0, centroid_sum = 0;
    double buffer[block];  // samples [start, stop): zeroed per block, not 8 KiB per call
    const bool book = aggregation == s_norm::maximum && implication == t_norm::minimum;
    for (int start = 0; start < n; start += block) {
        const int stop = start + block < n ? start + block : n;
        for (int i = 0; i < stop - start; ++i) buffer[i] = 0.0;
        int touched_begin = stop, touched_end = start;  // samples outside stay 0 and add nothing
        for (std::size_t k = 0; k < count; ++k) {
            const membership_function& f = terms[acts[k].term];
            const double degree = acts[k].degree;
            double lo = 0, hi = 0;
            f.support(lo, hi);
            int i0 = first_sample_at_or_after(lo, minimum, dx, n), i1 = end_sample_at_or_before(hi, minimum, dx, n);
            i0 = i0 > start ? i0 : start;
            i1 = i1 < stop ? i1 : stop;
            if (i0 >= i1) continue;
            touched_begin = i0 < touched_begin ? i0 : touched_begin;
            touched_end = i1 > touched_end ? i1 : touched_end;
            // Adds implication(value(x_i), degree) into the buffer for i in [b, e).
            auto run = [&](int b, int e, auto value) {
                if (book) {
                    for (int i = b; i < e; ++i) {
                        const double m = value(minimum + (i + 0.5) * dx);
                        const double clipped = m < degree ? m : degree;  // nan_min(m, degree): degree is not NaN
                        double& y = buffer[i - start];
                        y = clipped > y ? clipped : y;
                    }
                } else {
                    for (int i = b; i < e; ++i) {
                        const double m = value(minimum + (i + 0.5) * dx);
                        double& y = buffer[i - start];
                        y = apply(aggregation, y, apply(implication, m, degree));
                    }
                }
            };
            // Piecewise-linear shapes: the piece a sample falls in (fuzzylite's tolerant tests, in
            // their order) is monotone in x, so the pieces split [i0, i1) into runs and each run
            // evaluates one branch-free expression, membership_function's own for that piece.
            // `hints` are the x where piece k ends (k = 0 .. count - 2); the exact end is found by
            // walking from the hint's sample, so a few evaluations of piece_of suffice.
            auto pieces = [&](int count_pieces, auto piece_of, auto value_in, std::initializer_list<double> hints) {
                int b = i0;
                const double* hint = hints.begin();
                for (int k = 0; k < count_pieces && b < i1; ++k) {
                    int g = i1;  // first index >= b with piece > k
                    if (k < count_pieces - 1) {
                        const double t = (hint[k] - minimum) / dx + 0.5;
                        g = !(t > b) ? b : (t >= i1 ? i1 : static_cast<int>(t));
                        while (g > b && piece_of(minimum + (g - 1 + 0.5) * dx) > k) --g;
                        while (g < i1 && piece_of(minimum + (g + 0.5) * dx) <= k) ++g;
                    }
                    if (g > b) value_in(k, b, g);
                    b = g;
                }
            };
            constexpr double tol = comparison_tolerance;
            const double h = f.height;
            // fuzzylite's tolerant comparisons (math.hpp) of a sample x, which is finite: then
            // near(x, v) is x == v || |x - v| < tol (its NaN clause cannot hold), fewer instructions.
            auto eq = [](double x, double v) { return x == v || abs(x - v) < tol; };
            auto lt = [&](double x, double v) { return !eq(x, v) && x < v; };
            auto gt = [&](double x, double v) { return !eq(x, v) && x > v; };
            auto le = [&](double x, double v) { return eq(x, v) || x < v; };
            auto ge = [&](double x, double v) { return eq(x, v) || x > v; };
            auto constant = [&](int from, int to, double v) { run(from, to, [v](double) { return v; }); };
            // run(from, to, numerator(x) / divisor), with fuzzylite's division, or, when the
            // divisor is a power of two, the multiplication by its reciprocal: the same real
            // number, correctly rounded both ways, so bit-identical (the book's output triangles
            // are a quarter of the range wide) and without a division per sample.
            auto linear = [&](int from, int to, auto numerator, double divisor) {
                if (is_power_of_two(divisor)) {
                    const double reciprocal = 1.0 / divisor;
                    run(from, to, [&](double x) { return numerator(x) * reciprocal; });
                } else {
                    run(from, to, [&](double x) { return numerator(x) / divisor; });
                }
            };
            switch (f.kind) {
                case shape::triangle: {  // membership_function::evaluate<shape::triangle>, piece by piece
                    const double a = f.p[0], bb = f.p[1], c = f.p[2];
                    pieces(
                        5,
                        [&](double x) {
                            if (lt(x, a)) return 0;
                            if (gt(x, c)) return 4;
                            if (eq(x, bb)) return 2;
                            if (lt(x, bb)) return 1;
                            return 3;
                        },
                        [&](int k, int from, int to) {
                            if (k == 1) {
                                if (a == -inf) constant(from, to, h * 1.0);
                                else linear(from, to, [&](double x) { return h * (x - a); }, bb - a);
                            } else if (k == 2) {
                                constant(from, to, h * 1.0);
                            } else if (k == 3) {
                                if (c == inf) constant(from, to, h * 1.0);
                                else linear(from, to, [&](double x) { return h * (c - x); }, c - bb);
                            }
                        },
                        {a - tol, bb - tol, bb + tol, c + tol});
                    break;
                }
                case shape::trapezoid: {  // membership_function::evaluate<shape::trapezoid>
                    const double a = f.p[0], bb = f.p[1], c = f.p[2], d = f.p[3];
                    pieces(
                        6,
                        [&](double x) {
                            if (lt(x, a)) return 0;
                            if (gt(x, d)) return 5;
                            if (lt(x, bb)) return 1;
                            if (le(x, c)) return 2;
                            if (lt(x, d)) return 3;
                            return 4;
                        },
                        [&](int k, int from, int to) {
                            if (k == 1) {
                                if (a == -inf) constant(from, to, h * 1.0);
                                else
                                    run(from, to, [&](double x) {
                                        const double r = (x - a) / (bb - a);
                                        return h * (r < 1.0 ? r : 1.0);
                                    });
                            } else if (k == 2 || (k >= 3 && d == inf)) {
                                constant(from, to, h * 1.0);
                            } else if (k == 3) {
                                linear(from, to, [&](double x) { return h * (d - x); }, d - c);
                            }
                        },
                        {a - tol, bb - tol, c + tol, d - tol, d + tol});
                    break;
                }
                case shape::left_trapezoid:
                case shape::right_trapezoid:
                case shape::ramp: {  // membership_function::ramp_value
                    const double st = f.kind == shape::left_trapezoid ? f.p[1] : f.p[0];
                    const double en = f.kind == shape::left_trapezoid ? f.p[0] : f.p[1];
                    if (near(st, en, tol)) break;  // 0 everywhere
                    if (less(st, en, tol)) {
                        pieces(
                            3,
                            [&](double x) { return le(x, st) ? 0 : ge(x, en) ? 2 : 1; },
                            [&](int k, int from, int to) {
                                if (k == 1) linear(from, to, [&](double x) { return h * (x - st); }, en - st);
                                else if (k == 2) constant(from, to, h * 1.0);
                            },
                            {st + tol, en - tol});
                    } else {
                        pieces(
                            3,
                            [&](double x) { return ge(x, st) ? 2 : le(x, en) ? 0 : 1; },
                            [&](int k, int from, int to) {
                                if (k == 0) constant(from, to, h * 1.0);
                                else if (k == 1) linear(from, to, [&](double x) { return h * (st - x); }, st - en);
                            },
                            {en + tol, st - tol});
                    }
                    break;
                }
                case shape::rectangle: {
                    const double st = f.p[0], en = f.p[1];
                    pieces(
                        3, [&](double x) { return !ge(x, st) ? 0 : !le(x, en) ? 2 : 1; },
                        [&](int k, int from, int to) {
                            if (k == 1) constant(from, to, h * 1.0);
                        },
                        {st - tol, en + tol});
                    break;
                }
                default:
                    with_shape(f.kind, [&]<shape S>() { run(i0, i1, [&](double x) { return f.template evaluate<S>(x); }); });
                    break;
            }
        }
        centroid_sums(buffer, start, touched_begin, touched_end, minimum, dx, centroid_sum, area);
    }
    if (area == 0) return nan;
    return centroid_sum / area;
}

struct output_value {
    double value;
    bool fired;
};

/// An output's value once defuzzified (`value`, if `fired`): when no rule fired, the previous
/// value if lock_previous and previous is not NaN, else default_value; clamped under lock_range.
constexpr output_value finish_output(bool fired, double value, const output_settings& s, double previous,
                                     double minimum, double maximum) {
    if (!fired) value = s.lock_previous && !is_nan(previous) ? previous : s.default_value;
    if (s.lock_range) value = value > maximum ? maximum : (value < minimum ? minimum : value);
    return {value, fired};
}

/// Defuzzifies one output from its activations (modified in place when collapsible). When no
/// rule fired: the previous value if lock_previous and previous is not NaN, else default_value.
constexpr output_value infer_output(const membership_function* terms, activation* acts, std::size_t count,
                                    double minimum, double maximum, const output_settings& s, t_norm implication,
                                    double previous) {
    double value = 0;
    const bool fired = count > 0;
    if (fired) {
        if (collapsible(s.aggregation, implication)) count = collapse(acts, count);
        if (s.defuzzification.kind == defuzzifier_kind::centroid && s.defuzzification.resolution >= 1 &&
            is_finite(minimum + maximum) && minimum < maximum)
            value = block_centroid(terms, acts, count, minimum, maximum, s.defuzzification.resolution, implication,
                                   s.aggregation);
        else
            value = defuzzify(aggregated_set{terms, acts, count, implication, s.aggregation}, minimum, maximum,
                              s.defuzzification);
    }
    return finish_output(fired, value, s, previous, minimum, maximum);
}

}  // namespace vigil::inline VIGIL_ABI::fuzzy::detail
