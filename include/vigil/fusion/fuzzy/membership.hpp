// vigil/fusion/fuzzy/membership.hpp — membership functions (book Sect. 8.3, Eq. 8.4-8.9), all
// constexpr, as one value type `membership_function` with a factory per shape.
//
// Every shape returns values in [0, height] (height 1 unless given: the book uses normal fuzzy
// sets only). A NaN argument gives NaN. Comparisons inside piecewise shapes use fuzzylite 6's
// tolerance (`comparison_tolerance`, 1e-6): a point closer than that to a corner counts as the
// corner, so values agree with fuzzylite's terms of the same name to the last bit at run time.
// Invalid parameters (a > b in a triangle, a zero standard deviation, NaN) are a broken
// precondition of the factories, whose arguments are written in code: they fail (vigil::fail:
// throw vigil::error, or the failure handler without exceptions); inside a constant expression
// that is a compile error. Parameters read from data (FLL) are checked first by the same test,
// detail::parameter_error, and reported as an error result.
#pragma once

#include <initializer_list>
#include <string_view>

#include "vigil/core/error.hpp"
#include "vigil/fusion/fuzzy/detail/math.hpp"

namespace vigil::inline VIGIL_ABI::fuzzy {

/// Two values closer than this compare equal in membership functions and maximum defuzzifiers
/// (fuzzylite 6's `fuzzylite::macheps()` default).
inline constexpr double comparison_tolerance = 1e-6;

enum class shape : unsigned char {
    triangle,            // p = a, b, c
    trapezoid,           // p = a, b, c, d
    left_trapezoid,      // p = plateau_end, foot      (a left shoulder)
    right_trapezoid,     // p = foot, plateau_start    (a right shoulder)
    ramp,                // p = start, end
    rectangle,           // p = start, end
    singleton,           // p = value
    gaussian,            // p = mean, standard_deviation
    sigmoid,             // p = inflection, slope
    bell,                // p = center, width, slope
    pi_shape,            // p = bottom_left, top_left, top_right, bottom_right
    s_shape,             // p = start, end
    z_shape,             // p = start, end
    sigmoid_difference,  // p = left, rising, falling, right
};

/// fuzzylite's class name of a shape (the FLL `term:` keyword), or vigil's own name for the two
/// shapes fuzzylite lacks under that name (Singleton; the trapezoids export as Ramp).
constexpr std::string_view fll_name(shape s) {
    switch (s) {
        case shape::triangle: return "Triangle";
        case shape::trapezoid: return "Trapezoid";
        case shape::left_trapezoid: return "Ramp";
        case shape::right_trapezoid: return "Ramp";
        case shape::ramp: return "Ramp";
        case shape::rectangle: return "Rectangle";
        case shape::singleton: return "Singleton";
        case shape::gaussian: return "Gaussian";
        case shape::sigmoid: return "Sigmoid";
        case shape::bell: return "Bell";
        case shape::pi_shape: return "PiShape";
        case shape::s_shape: return "SShape";
        case shape::z_shape: return "ZShape";
        case shape::sigmoid_difference: return "SigmoidDifference";
    }
    return "?";
}

/// A membership function mu: R -> [0, height]. Build one with the factories below.
struct membership_function {
    shape kind = shape::triangle;
    double p[4] = {0, 0, 0, 0};
    double height = 1.0;

    /// Number of parameters of the shape (entries of p used).
    constexpr int parameter_count() const {
        switch (kind) {
            case shape::singleton: return 1;
            case shape::triangle:
            case shape::bell: return 3;
            case shape::trapezoid:
            case shape::pi_shape:
            case shape::sigmoid_difference: return 4;
            default: return 2;
        }
    }

    constexpr double operator()(double x) const {
        switch (kind) {
            case shape::triangle: return evaluate<shape::triangle>(x);
            case shape::trapezoid: return evaluate<shape::trapezoid>(x);
            case shape::left_trapezoid: return evaluate<shape::left_trapezoid>(x);
            case shape::right_trapezoid: return evaluate<shape::right_trapezoid>(x);
            case shape::ramp: return evaluate<shape::ramp>(x);
            case shape::rectangle: return evaluate<shape::rectangle>(x);
            case shape::singleton: return evaluate<shape::singleton>(x);
            case shape::gaussian: return evaluate<shape::gaussian>(x);
            case shape::sigmoid: return evaluate<shape::sigmoid>(x);
            case shape::bell: return evaluate<shape::bell>(x);
            case shape::pi_shape: return evaluate<shape::pi_shape>(x);
            case shape::s_shape: return evaluate<shape::s_shape>(x);
            case shape::z_shape: return evaluate<shape::z_shape>(x);
            case shape::sigmoid_difference: return evaluate<shape::sigmoid_difference>(x);
        }
        return detail::nan;
    }

    /// The value for a shape known at compile time (S must equal kind), so that loops over the
    /// samples of one term run without dispatch.
    template <shape S>
    constexpr double evaluate(double x) const {
        using namespace detail;
        constexpr double tol = comparison_tolerance;
        if (is_nan(x)) return nan;
        const double h = height;
        if constexpr (S == shape::triangle) {  // Eq. 8.7, fuzzylite Triangle
            const double a = p[0], b = p[1], c = p[2];
            if (less(x, a, tol) || greater(x, c, tol)) return h * 0.0;
            if (near(x, b, tol)) return h * 1.0;
            if (less(x, b, tol)) {
                if (a == -inf) return h * 1.0;
                return h * (x - a) / (b - a);
            }
            if (c == inf) return h * 1.0;
            return h * (c - x) / (c - b);
        }
        if constexpr (S == shape::trapezoid) {  // fuzzylite Trapezoid
            const double a = p[0], b = p[1], c = p[2], d = p[3];
            if (less(x, a, tol) || greater(x, d, tol)) return h * 0.0;
            if (less(x, b, tol)) {
                if (a == -inf) return h * 1.0;
                const double r = (x - a) / (b - a);
                return h * (r < 1.0 ? r : 1.0);
            }
            if (less_equal(x, c, tol)) return h * 1.0;
            if (less(x, d, tol)) {
                if (d == inf) return h * 1.0;
                return h * (d - x) / (d - c);
            }
            if (d == inf) return h * 1.0;
            return h * 0.0;
        }
        if constexpr (S == shape::left_trapezoid) {  // Eq. 8.8: 1 up to p0, linear down to 0 at p1
            return ramp_value(p[1], p[0], x, h);
        }
        if constexpr (S == shape::right_trapezoid || S == shape::ramp) {  // Eq. 8.8: 0 up to p0, up to 1 at p1
            return ramp_value(p[0], p[1], x, h);
        }
        if constexpr (S == shape::rectangle) {
            if (greater_equal(x, p[0], tol) && less_equal(x, p[1], tol)) return h * 1.0;
            return h * 0.0;
        }
        if constexpr (S == shape::singleton) {  // Eq. 8.9: exactly at x*
            return x == p[0] ? h * 1.0 : h * 0.0;
        }
        if constexpr (S == shape::gaussian) {  // Eq. 8.4
            const double m = p[0], s = p[1];
            return h * detail::exp((-(x - m) * (x - m)) / (2.0 * s * s));
        }
        if constexpr (S == shape::sigmoid) {  // Eq. 8.5 (slope < 0, Z) and Eq. 8.6 (slope > 0, S)
            return h * 1.0 / (1.0 + detail::exp(-p[1] * (x - p[0])));
        }
        if constexpr (S == shape::bell) {
            return h * (1.0 / (1.0 + detail::pow(detail::abs((x - p[0]) / p[1]), 2.0 * p[2])));
        }
        if constexpr (S == shape::pi_shape) {
            const double bl = p[0], tl = p[1], tr = p[2], br = p[3];
            double s_part = 1.0;
            if (less_equal(x, bl, tol)) s_part = 0.0;
            else if (less_equal(x, 0.5 * (bl + tl), tol)) s_part = 2.0 * sq((x - bl) / (tl - bl));
            else if (less(x, tl, tol)) s_part = 1.0 - 2.0 * sq((x - tl) / (tl - bl));
            double z_part = 0.0;
            if (less_equal(x, tr, tol)) z_part = 1.0;
            else if (less_equal(x, 0.5 * (tr + br), tol)) z_part = 1.0 - 2.0 * sq((x - tr) / (br - tr));
            else if (less(x, br, tol)) z_part = 2.0 * sq((x - br) / (br - tr));
            return h * s_part * z_part;
        }
        if constexpr (S == shape::s_shape) {
            const double s = p[0], e = p[1];
            if (less_equal(x, s, tol)) return h * 0.0;
            if (less_equal(x, 0.5 * (s + e), tol)) return h * (2.0 * sq((x - s) / (e - s)));
            if (less(x, e, tol)) return h * (1.0 - 2.0 * sq((x - e) / (e - s)));
            return h * 1.0;
        }
        if constexpr (S == shape::z_shape) {
            const double s = p[0], e = p[1];
            if (less_equal(x, s, tol)) return h * 1.0;
            if (less_equal(x, 0.5 * (s + e), tol)) return h * (1.0 - 2.0 * sq((x - s) / (e - s)));
            if (less(x, e, tol)) return h * (2.0 * sq((x - e) / (e - s)));
            return h * 0.0;
        }
        if constexpr (S == shape::sigmoid_difference) {
            const double a = 1.0 / (1.0 + detail::exp(-p[1] * (x - p[0])));
            const double b = 1.0 / (1.0 + detail::exp(-p[2] * (x - p[3])));
            return h * detail::abs(a - b);
        }
        return nan;
    }

    /// An interval outside which the function is exactly 0 (conservative by 2x the tolerance);
    /// lets defuzzifiers skip samples that cannot contribute.
    constexpr void support(double& lo, double& hi) const {
        using namespace detail;
        constexpr double m = 2 * comparison_tolerance;
        lo = -inf;
        hi = inf;
        if (height == 0) {
            lo = inf;
            hi = -inf;
            return;
        }
        switch (kind) {
            case shape::triangle: lo = p[0] - m; hi = p[2] + m; break;
            case shape::trapezoid:
                lo = p[0] - m;
                if (p[3] != inf) hi = p[3] + m;
                break;
            case shape::left_trapezoid: hi = p[1] + m; break;
            case shape::right_trapezoid: lo = p[0] - m; break;
            case shape::ramp:
                if (p[0] < p[1]) lo = p[0] - m;
                else if (p[0] > p[1]) hi = p[0] + m;
                break;
            case shape::rectangle: lo = p[0] - m; hi = p[1] + m; break;
            case shape::singleton: lo = p[0] - m; hi = p[0] + m; break;
            case shape::pi_shape: lo = p[0] - m; hi = p[3] + m; break;
            case shape::s_shape: lo = p[0] - m; break;
            case shape::z_shape: hi = p[1] + m; break;
            default: break;
        }
    }

    friend constexpr bool operator==(const membership_function&, const membership_function&) = default;

private:
    // fuzzylite writes std::pow(v, 2), which optimising compilers turn into v * v (exact).
    static constexpr double sq(double v) { return v * v; }
    // fuzzylite Ramp: rising when start < end, falling when start > end, 0 when start == end.
    static constexpr double ramp_value(double start, double end, double x, double h) {
        using namespace detail;
        constexpr double tol = comparison_tolerance;
        if (near(start, end, tol)) return h * 0.0;
        if (less(start, end, tol)) {
            if (less_equal(x, start, tol)) return h * 0.0;
            if (greater_equal(x, end, tol)) return h * 1.0;
            return h * (x - start) / (end - start);
        }
        if (greater_equal(x, start, tol)) return h * 0.0;
        if (less_equal(x, end, tol)) return h * 1.0;
        return h * (start - x) / (start - end);
    }
};

namespace detail {
/// Why `f`'s parameters make no membership function of its shape, or nullptr when they do: the one
/// check behind the factories below (which fail with it) and the FLL reader and engine::validate
/// (which return it as an error). The shape's own condition comes first, then NaN, then the height.
constexpr const char* parameter_error(const membership_function& f) {
    const double* p = f.p;
    const char* shape_error = nullptr;
    switch (f.kind) {
        case shape::triangle:
            if (!(p[0] <= p[1] && p[1] <= p[2])) shape_error = "fuzzy triangle: expected vertices a <= b <= c";
            break;
        case shape::trapezoid:
            if (!(p[0] <= p[1] && p[1] <= p[2] && p[2] <= p[3]))
                shape_error = "fuzzy trapezoid: expected vertices a <= b <= c <= d";
            break;
        case shape::left_trapezoid:
            if (!(p[0] < p[1])) shape_error = "fuzzy left_trapezoid: expected plateau_end < foot";
            break;
        case shape::right_trapezoid:
            if (!(p[0] < p[1])) shape_error = "fuzzy right_trapezoid: expected foot < plateau_start";
            break;
        case shape::rectangle:
            if (!(p[0] <= p[1])) shape_error = "fuzzy rectangle: expected start <= end";
            break;
        case shape::singleton:
            if (!is_finite(p[0])) shape_error = "fuzzy singleton: expected a finite value";
            break;
        case shape::gaussian:
            if (!(p[1] > 0)) shape_error = "fuzzy gaussian: expected standard_deviation > 0";
            break;
        case shape::sigmoid:
            if (!is_finite(p[1])) shape_error = "fuzzy sigmoid: expected a finite slope";
            break;
        case shape::bell:
            if (!(p[1] != 0)) shape_error = "fuzzy bell: expected width != 0";
            break;
        case shape::pi_shape:
            if (!(p[0] <= p[1] && p[1] <= p[2] && p[2] <= p[3]))
                shape_error = "fuzzy pi_shape: expected bottom_left <= top_left <= top_right <= bottom_right";
            break;
        case shape::s_shape:
            if (!(p[0] <= p[1])) shape_error = "fuzzy s_shape: expected start <= end";
            break;
        case shape::z_shape:
            if (!(p[0] <= p[1])) shape_error = "fuzzy z_shape: expected start <= end";
            break;
        case shape::ramp:
        case shape::sigmoid_difference: break;
    }
    if (shape_error) return shape_error;
    for (double v : {p[0], p[1], p[2], p[3], f.height})
        if (v != v) return "fuzzy membership function: a parameter is NaN, expected numbers";
    if (!(f.height >= 0 && f.height <= 1)) return "fuzzy membership function: height must be in [0, 1]";
    return nullptr;
}
/// The factories' parameters are written in code: invalid ones are a broken precondition, so
/// they fail (throw vigil::error; a compile error in a constant expression).
constexpr membership_function make(shape k, double a, double b = 0, double c = 0, double d = 0, double height = 1) {
    const membership_function f{k, {a, b, c, d}, height};
    if (const char* why = parameter_error(f)) fail(why);
    return f;
}
}  // namespace detail

/// Triangle (Eq. 8.7): 0 left of a, rising to 1 at b, falling to 0 at c. Needs a <= b <= c.
/// a == b or b == c give a vertical edge; a == b == c (zero width) is documented to act as a
/// singleton with fuzzylite's tolerance: 1 within 1e-6 of b, 0 elsewhere. a may be -inf and c
/// +inf (then the slope on that side is 1 everywhere).
constexpr membership_function triangle(double a, double b, double c, double height = 1) {
    return detail::make(shape::triangle, a, b, c, 0, height);
}
/// Trapezoid: 0 left of a, rising to 1 at b, 1 up to c, falling to 0 at d. Needs a <= b <= c <= d.
constexpr membership_function trapezoid(double a, double b, double c, double d, double height = 1) {
    return detail::make(shape::trapezoid, a, b, c, d, height);
}
/// Left trapezoid, the left shoulder of Eq. 8.8 ("very close"): 1 for x <= plateau_end, linear
/// down to 0 at foot, 0 beyond. Needs plateau_end < foot. (fuzzylite: Ramp foot plateau_end.)
constexpr membership_function left_trapezoid(double plateau_end, double foot, double height = 1) {
    return detail::make(shape::left_trapezoid, plateau_end, foot, 0, 0, height);
}
/// Right trapezoid, the right shoulder of Eq. 8.8 ("very far"): 0 for x <= foot, linear up to 1
/// at plateau_start, 1 beyond. Needs foot < plateau_start. (fuzzylite: Ramp foot plateau_start.)
constexpr membership_function right_trapezoid(double foot, double plateau_start, double height = 1) {
    return detail::make(shape::right_trapezoid, foot, plateau_start, 0, 0, height);
}
/// Ramp (fuzzylite's): linear from 0 at start to 1 at end; falling when start > end; 0 everywhere
/// when start == end.
constexpr membership_function ramp(double start, double end, double height = 1) {
    return detail::make(shape::ramp, start, end, 0, 0, height);
}
/// Rectangle: 1 on [start, end], 0 elsewhere. Needs start <= end.
constexpr membership_function rectangle(double start, double end, double height = 1) {
    return detail::make(shape::rectangle, start, end, 0, 0, height);
}
/// Singleton (Eq. 8.9): 1 exactly at value, 0 elsewhere (boolean inputs: eye closed, yawning...).
constexpr membership_function singleton(double value, double height = 1) {
    return detail::make(shape::singleton, value, 0, 0, 0, height);
}
/// Gaussian (Eq. 8.4): exp(-(x - mean)^2 / (2 standard_deviation^2)). The book calls
/// standard_deviation "sigma, the variance". Needs standard_deviation > 0.
constexpr membership_function gaussian(double mean, double standard_deviation, double height = 1) {
    return detail::make(shape::gaussian, mean, standard_deviation, 0, 0, height);
}
/// Sigmoid (fuzzylite's): 1 / (1 + exp(-slope (x - inflection))); increasing for slope > 0.
constexpr membership_function sigmoid(double inflection, double slope, double height = 1) {
    return detail::make(shape::sigmoid, inflection, slope, 0, 0, height);
}
/// Z-sigmoid (Eq. 8.5): 1 / (1 + exp((x - centre) sigma)), decreasing; sigma > 0 is the steepness
/// (1/sigma is the width of the transition). Stored as sigmoid(centre, -sigma).
constexpr membership_function z_sigmoid(double centre, double sigma, double height = 1) {
    if (!(sigma > 0)) fail("fuzzy z_sigmoid: expected sigma > 0");
    return sigmoid(centre, -sigma, height);
}
/// S-sigmoid (Eq. 8.6): 1 / (1 + exp((-x + centre) sigma)), increasing; sigma > 0.
constexpr membership_function s_sigmoid(double centre, double sigma, double height = 1) {
    if (!(sigma > 0)) fail("fuzzy s_sigmoid: expected sigma > 0");
    return sigmoid(centre, sigma, height);
}
/// Generalised bell: 1 / (1 + |(x - center) / width|^(2 slope)). Needs width != 0.
constexpr membership_function bell(double center, double width, double slope, double height = 1) {
    return detail::make(shape::bell, center, width, slope, 0, height);
}
/// Pi-shape: spline S-shape from bottom_left up to top_left, 1 to top_right, spline Z-shape down to
/// bottom_right (MATLAB pimf). Needs bottom_left <= top_left <= top_right <= bottom_right.
constexpr membership_function pi_shape(double bottom_left, double top_left, double top_right, double bottom_right,
                                       double height = 1) {
    return detail::make(shape::pi_shape, bottom_left, top_left, top_right, bottom_right, height);
}
/// Spline S-shape from 0 at start to 1 at end (MATLAB smf). Needs start <= end.
constexpr membership_function s_shape(double start, double end, double height = 1) {
    return detail::make(shape::s_shape, start, end, 0, 0, height);
}
/// Spline Z-shape from 1 at start to 0 at end (MATLAB zmf). Needs start <= end.
constexpr membership_function z_shape(double start, double end, double height = 1) {
    return detail::make(shape::z_shape, start, end, 0, 0, height);
}
/// |sigmoid(left, rising) - sigmoid(right, falling)|, fuzzylite's SigmoidDifference (MATLAB
/// dsigmf with inflections left, right and slopes rising, falling).
constexpr membership_function sigmoid_difference(double left, double rising, double falling, double right,
                                                 double height = 1) {
    return detail::make(shape::sigmoid_difference, left, rising, falling, right, height);
}

/// A named term of a linguistic variable ("left", "very close", ...).
struct term {
    std::string_view name;
    membership_function function;
};

}  // namespace vigil::inline VIGIL_ABI::fuzzy
