// The linear support vector machine of Sect. 4.2.1: the hyperplane w.x + b = 0 (Eq. 4.3-4.4) that
// minimises the error function of Eq. 4.9,
//     E(w, b) = (1/m) sum_i max{0, 1 - y_i (w.x_i + b)} + lambda |w|^2,
// by dual coordinate descent (Hsieh, Chang, Lin, Keerthi, Sundararajan, ICML 2008; the L1-loss
// solver of LIBLINEAR). Deterministic: the coordinate order of each pass is a permutation drawn
// from a fixed-seed std::mt19937_64 (or the plain order 0..m-1).
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/learn/detail/random.hpp"

namespace vigil::inline VIGIL_ABI {

/// Parameters of the solver. The dual of Eq. 4.9 is solved with C = 1 / (2 lambda m): dividing
/// Eq. 4.9 by 2 lambda gives LIBLINEAR's (1/2)|w|^2 + C sum_i hinge_i.
///
/// The offset b: the solver treats it as one more weight w_b on a constant feature of value
/// `bias_feature` (b = bias_feature * w_b). This adds lambda (b / bias_feature)^2 to Eq. 4.9;
/// a larger bias_feature penalises b less (Eq. 4.9 exactly in the limit) but converges more slowly.
/// bias_feature = 0 fixes b = 0.
struct svm_options {
    double lambda = 1e-4;        ///< Eq. 4.9's weight of the margin term lambda |w|^2, > 0
    double bias_feature = 1.0;   ///< see above; >= 0
    /// Convergence: stop when, over one pass through all samples, the largest minus the smallest
    /// projected gradient of the dual is below this (LIBLINEAR's criterion; it uses 0.1).
    double tolerance = 1e-3;
    int max_passes = 1000;       ///< upper bound on passes through the samples
    bool shuffle = true;         ///< a fresh permutation per pass (faster convergence) or the fixed order 0..m-1
    bool shrinking = true;       ///< skip variables stuck at a bound (Hsieh et al. 2008, Sect. 3.2); same optimum
    std::uint64_t seed = 0x73766dULL;
};

/// A trained linear SVM: classify with the sign of w.x + b.
class linear_svm {
public:
    linear_svm() = default;
    linear_svm(std::vector<double> weights, double bias) : w_(std::move(weights)), b_(bias) {}

    [[nodiscard]] std::span<const double> weights() const noexcept { return w_; }
    [[nodiscard]] double bias() const noexcept { return b_; }
    [[nodiscard]] std::size_t dimension() const noexcept { return w_.size(); }

    /// w.x + b (Eq. 4.4). Throws vigil::error when x has the wrong dimension.
    template <class T>
    [[nodiscard]] double decision(std::span<const T> x) const {
        if (x.size() != w_.size())
            fail("linear_svm::decision: sample has " + std::to_string(x.size()) + " values, the model " +
                 std::to_string(w_.size()));
        double s = b_;
        for (std::size_t j = 0; j < x.size(); ++j) s += w_[j] * static_cast<double>(x[j]);
        return s;
    }
    template <class T>
    [[nodiscard]] double decision(const std::vector<T>& x) const { return decision(std::span<const T>(x)); }

    /// +1 when w.x + b >= 0, else -1 (the two open half-spaces of Sect. 4.2.1; the plane itself goes to +1).
    template <class T>
    [[nodiscard]] int predict(std::span<const T> x) const { return decision(x) >= 0 ? 1 : -1; }
    template <class T>
    [[nodiscard]] int predict(const std::vector<T>& x) const { return predict(std::span<const T>(x)); }

    /// |w| (Eq. 4.5).
    [[nodiscard]] double norm() const noexcept {
        double s = 0;
        for (double v : w_) s += v * v;
        return std::sqrt(s);
    }
    /// Width of the margin between w.x + b = -1 and w.x + b = +1: 2 / |w| (Eq. 4.5-4.6, d1 = d2 = 1 / |w|).
    /// Infinity for w = 0.
    [[nodiscard]] double margin() const noexcept {
        const double n = norm();
        return n > 0 ? 2.0 / n : std::numeric_limits<double>::infinity();
    }
    /// Signed Euclidean distance of x to the hyperplane w.x + b = 0. Throws vigil::error for w = 0.
    template <class T>
    [[nodiscard]] double distance(std::span<const T> x) const {
        const double n = norm();
        if (!(n > 0)) fail("linear_svm::distance: w = 0, there is no hyperplane");
        return decision(x) / n;
    }

    // Training report.
    int passes = 0;              ///< passes through the samples done
    bool converged = false;      ///< the tolerance was met before max_passes
    double violation = 0;        ///< max - min projected gradient in the last pass

private:
    std::vector<double> w_;
    double b_ = 0;
};

namespace detail {
/// The number of labelled samples, or the error for data that is not a non-empty whole number
/// of finite samples with one +1/-1 label each.
template <class T>
result<std::size_t> svm_count(std::span<const T> samples, std::size_t dimension, std::span<const int> labels,
                              const char* what) {
    if (dimension == 0) return error(std::string(what) + ": dimension 0, expected at least 1 feature");
    if (samples.empty()) return error(std::string(what) + ": no samples (empty data)");
    if (samples.size() % dimension != 0)
        return error(std::string(what) + ": " + std::to_string(samples.size()) +
                     " values are not a multiple of the dimension " + std::to_string(dimension));
    const std::size_t m = samples.size() / dimension;
    if (labels.size() != m)
        return error(std::string(what) + ": " + std::to_string(labels.size()) + " labels for " + std::to_string(m) + " samples");
    for (std::size_t i = 0; i < m; ++i)
        if (labels[i] != 1 && labels[i] != -1)
            return error(std::string(what) + ": label " + std::to_string(labels[i]) + " of sample " + std::to_string(i) +
                         ", expected +1 or -1");
    for (std::size_t i = 0; i < samples.size(); ++i)
        if (!std::isfinite(static_cast<double>(samples[i])))
            return error(std::string(what) + ": feature " + std::to_string(i % dimension) + " of sample " +
                         std::to_string(i / dimension) + " is not finite (NaN or infinity)");
    return m;
}
template <class T>
std::size_t svm_check(std::span<const T> samples, std::size_t dimension, std::span<const int> labels, const char* what) {
    return svm_count(samples, dimension, labels, what).value();
}
}  // namespace detail

/// Eq. 4.9 for the model on the given samples (row-major, m x dimension; labels +1/-1).
template <std::floating_point T>
[[nodiscard]] double svm_error(const linear_svm& model, std::span<const T> samples, std::size_t dimension,
                               std::span<const int> labels, double lambda) {
    const std::size_t m = detail::svm_check(samples, dimension, labels, "svm_error");
    if (model.dimension() != dimension) fail("svm_error: model dimension differs from the samples'");
    double hinge = 0;
    for (std::size_t i = 0; i < m; ++i)
        hinge += std::max(0.0, 1.0 - labels[i] * model.decision(samples.subspan(i * dimension, dimension)));
    const double n = model.norm();
    return hinge / static_cast<double>(m) + lambda * n * n;
}

/// Trains on m samples (row-major, m x dimension) with labels +1 / -1. The model, or the error
/// for empty data, a size mismatch, labels other than +-1, non-finite features, bad options, or
/// only one class present.
template <std::floating_point T>
[[nodiscard]] result<linear_svm> try_train_linear_svm(std::span<const T> samples, std::size_t dimension,
                                                      std::span<const int> labels, const svm_options& options = {}) {
    const auto count = detail::svm_count(samples, dimension, labels, "train_linear_svm");
    if (!count) return count.error();
    const std::size_t m = *count;
    if (!(options.lambda > 0) || !std::isfinite(options.lambda))
        return error("train_linear_svm: lambda must be positive and finite");
    if (!(options.bias_feature >= 0) || !std::isfinite(options.bias_feature))
        return error("train_linear_svm: bias_feature must be >= 0");
    if (!(options.tolerance > 0)) return error("train_linear_svm: tolerance must be positive");
    if (options.max_passes < 1) return error("train_linear_svm: max_passes must be at least 1");
    const bool has_pos = std::find(labels.begin(), labels.end(), 1) != labels.end();
    const bool has_neg = std::find(labels.begin(), labels.end(), -1) != labels.end();
    if (!has_pos || !has_neg) return error("train_linear_svm: all labels are equal, both classes (+1 and -1) are needed");

    const double C = 1.0 / (2.0 * options.lambda * static_cast<double>(m));
    const double B = options.bias_feature;
    std::vector<double> w(dimension, 0.0), alpha(m, 0.0), q(m);
    double wb = 0;  // weight of the constant feature
    for (std::size_t i = 0; i < m; ++i) {
        double s = B * B;
        for (std::size_t j = 0; j < dimension; ++j) {
            const double v = static_cast<double>(samples[i * dimension + j]);
            s += v * v;
        }
        q[i] = s;  // Q_ii = |x_i|^2 + B^2
    }
    std::vector<std::size_t> order(m);
    std::iota(order.begin(), order.end(), std::size_t{0});
    detail::learn_random random(options.seed);
    auto dot = [&](const T* x) {  // w.x with four partial sums (fixed order: deterministic)
        double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
        std::size_t j = 0;
        for (; j + 4 <= dimension; j += 4) {
            s0 += w[j] * static_cast<double>(x[j]);
            s1 += w[j + 1] * static_cast<double>(x[j + 1]);
            s2 += w[j + 2] * static_cast<double>(x[j + 2]);
            s3 += w[j + 3] * static_cast<double>(x[j + 3]);
        }
        for (; j < dimension; ++j) s0 += w[j] * static_cast<double>(x[j]);
        return (s0 + s1) + (s2 + s3);
    };

    // Shrinking (Hsieh et al., Sect. 3.2): a variable at a bound whose gradient points outside the
    // box by more than the last pass's extreme projected gradients is left out of the following
    // passes; before stopping, every variable is checked again on the full set.
    constexpr double inf = std::numeric_limits<double>::infinity();
    double pg_max_old = inf, pg_min_old = -inf;
    std::size_t active = m;
    linear_svm model;
    for (int pass = 1; pass <= options.max_passes; ++pass) {
        if (options.shuffle)
            for (std::size_t i = active; i > 1; --i) std::swap(order[i - 1], order[random.index(i)]);
        double pg_max = -inf, pg_min = inf;
        for (std::size_t s = 0; s < active; ++s) {
            const std::size_t i = order[s];
            if (q[i] <= 0) continue;  // an all-zero sample without bias feature carries no information
            const T* x = &samples[i * dimension];
            const double y = labels[i];
            const double g = y * (dot(x) + wb * B) - 1.0;  // gradient of the dual in alpha_i
            double pg = 0;                                  // projected gradient
            if (alpha[i] <= 0) {
                if (options.shrinking && g > pg_max_old) {
                    std::swap(order[s], order[--active]);
                    --s;
                    continue;
                }
                pg = std::min(g, 0.0);
            } else if (alpha[i] >= C) {
                if (options.shrinking && g < pg_min_old) {
                    std::swap(order[s], order[--active]);
                    --s;
                    continue;
                }
                pg = std::max(g, 0.0);
            } else {
                pg = g;
            }
            pg_max = std::max(pg_max, pg);
            pg_min = std::min(pg_min, pg);
            if (std::abs(pg) > 1e-12) {
                const double old = alpha[i];
                alpha[i] = std::min(std::max(old - g / q[i], 0.0), C);
                const double step = (alpha[i] - old) * y;
                for (std::size_t j = 0; j < dimension; ++j) w[j] += step * static_cast<double>(x[j]);
                wb += step * B;
            }
        }
        model.passes = pass;
        model.violation = active ? pg_max - pg_min : 0.0;
        if (model.violation < options.tolerance) {
            if (active == m) {
                model.converged = true;
                break;
            }
            active = m;  // verify on all samples
            pg_max_old = inf;
            pg_min_old = -inf;
            continue;
        }
        pg_max_old = pg_max > 0 ? pg_max : inf;
        pg_min_old = pg_min < 0 ? pg_min : -inf;
    }
    linear_svm out(std::move(w), wb * B);
    out.passes = model.passes;
    out.converged = model.converged;
    out.violation = model.violation;
    return out;
}

/// try_train_linear_svm's model; fails with its error.
template <std::floating_point T>
[[nodiscard]] linear_svm train_linear_svm(std::span<const T> samples, std::size_t dimension, std::span<const int> labels,
                                          const svm_options& options = {}) {
    return try_train_linear_svm(samples, dimension, labels, options).value();
}

template <std::floating_point T>
[[nodiscard]] result<linear_svm> try_train_linear_svm(const std::vector<T>& samples, std::size_t dimension,
                                                      const std::vector<int>& labels, const svm_options& options = {}) {
    return try_train_linear_svm(std::span<const T>(samples), dimension, std::span<const int>(labels), options);
}
template <std::floating_point T>
[[nodiscard]] linear_svm train_linear_svm(const std::vector<T>& samples, std::size_t dimension,
                                          const std::vector<int>& labels, const svm_options& options = {}) {
    return train_linear_svm(std::span<const T>(samples), dimension, std::span<const int>(labels), options);
}

}  // namespace vigil::inline VIGIL_ABI
