// Gaussian mixture models fitted by expectation-maximisation, Sect. 4.3.2 (after Bishop): the mixture
// density of Eq. 4.34/4.39, responsibilities Eq. 4.40/4.49, the M-step of Eq. 4.50-4.53 and the
// log-likelihood of Eq. 4.41/4.54 as convergence measure. Needs Eigen (its vectors and matrices
// are the interface). The Cholesky factors, triangular solves and the M-step sums are plain loops
// over Eigen's storage: Eigen's LLT, triangular-matrix solve and matrix products cost seconds of
// compile time in every translation unit (their blocked kernels), for matrices that are D x D with
// D a handful here.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/learn/kmeans.hpp"

namespace vigil::inline VIGIL_ABI {

/// One mixture component N(x | mean, covariance) with mixing coefficient pi_k = weight (Eq. 4.35).
struct gaussian_component {
    double weight = 0;
    Eigen::VectorXd mean;
    Eigen::MatrixXd covariance;
};

struct gmm_options {
    int max_iterations = 500;  ///< EM iterations (E-step + M-step) at most
    /// Step 4 (Evaluation): converged when the log-likelihood Eq. 4.54 per sample changes by less than this.
    double tolerance = 1e-8;
    /// Added to the diagonal of every covariance after each M-step (Sigma_k + r I): keeps Sigma_k
    /// positive definite when a component sits on collinear or repeated samples. 0 = plain Eq. 4.51
    /// (a singular covariance then throws vigil::error).
    double regularisation = 1e-6;
    /// Step 1 (Initialisation): k-means (these options, k-means++ by default) gives every sample a
    /// component; weights, means and covariances are those of the k-means clusters.
    kmeans_options initialisation = [] {
        kmeans_options o;
        o.init = kmeans_init::plus_plus;
        return o;
    }();
};

/// A Gaussian mixture (Eq. 4.34); after fit_gmm also the EM report.
class gaussian_mixture {
public:
    gaussian_mixture() = default;
    /// Fails (vigil::error) for no components, inconsistent sizes, weights not summing to 1 (within
    /// 1e-9) or outside [0, 1], or a covariance that is not symmetric positive definite; try_make
    /// returns that error instead.
    explicit gaussian_mixture(std::vector<gaussian_component> components) : components_(std::move(components)) {
        prepare();
    }
    /// The mixture, or the error the constructor would fail with.
    [[nodiscard]] static result<gaussian_mixture> try_make(std::vector<gaussian_component> components) {
        gaussian_mixture g;
        g.components_ = std::move(components);
        if (auto ok = g.try_prepare(); !ok) return ok.error();
        return g;
    }

    [[nodiscard]] const std::vector<gaussian_component>& components() const noexcept { return components_; }
    [[nodiscard]] std::size_t size() const noexcept { return components_.size(); }
    [[nodiscard]] Eigen::Index dimension() const noexcept {
        return components_.empty() ? 0 : components_.front().mean.size();
    }

    /// ln N(x | mu_k, Sigma_k), Eq. 4.33.
    [[nodiscard]] double log_gaussian(std::size_t k, const Eigen::VectorXd& x) const {
        check_x(x, "gaussian_mixture::log_gaussian");
        return log_gaussian_unchecked(k, x);
    }
    /// ln p(x) of Eq. 4.39, by log-sum-exp.
    [[nodiscard]] double log_density(const Eigen::VectorXd& x) const {
        check_x(x, "gaussian_mixture::log_density");
        Eigen::VectorXd l = log_joint(x);
        return log_sum_exp(l);
    }
    /// gamma(z_k) = p(z_k = 1 | x), Eq. 4.40.
    [[nodiscard]] Eigen::VectorXd responsibilities(const Eigen::VectorXd& x) const {
        double log_p = 0;
        return responsibilities(x, log_p);
    }
    /// Eq. 4.40, and ln p(x) (Eq. 4.39) into `log_p` from the same terms.
    [[nodiscard]] Eigen::VectorXd responsibilities(const Eigen::VectorXd& x, double& log_p) const {
        check_x(x, "gaussian_mixture::responsibilities");
        Eigen::VectorXd l = log_joint(x);
        log_p = log_sum_exp(l);
        for (Eigen::Index k = 0; k < l.size(); ++k) l[k] = std::exp(l[k] - log_p);
        return l;
    }
    /// Eq. 4.41: sum over the rows of `samples` (N x D) of ln p(x_n).
    [[nodiscard]] double log_likelihood(const Eigen::MatrixXd& samples) const {
        if (samples.cols() != dimension())
            fail("gaussian_mixture::log_likelihood: samples have " + std::to_string(samples.cols()) +
                 " columns, the mixture " + std::to_string(dimension()));
        double s = 0;
        Eigen::VectorXd x(samples.cols());
        for (Eigen::Index n = 0; n < samples.rows(); ++n) {
            for (Eigen::Index j = 0; j < x.size(); ++j) x[j] = samples(n, j);
            Eigen::VectorXd l = log_joint(x);
            s += log_sum_exp(l);
        }
        return s;
    }

    // EM report (set by fit_gmm).
    int iterations = 0;                   ///< M-steps done
    bool converged = false;               ///< tolerance met before max_iterations
    std::vector<double> log_likelihoods;  ///< Eq. 4.54 after Step 1 and after every M-step

private:
    void check_x(const Eigen::VectorXd& x, const char* what) const {
        if (components_.empty()) fail(std::string(what) + ": empty mixture");
        if (x.size() != dimension())
            fail(std::string(what) + ": x has " + std::to_string(x.size()) + " values, the mixture " +
                 std::to_string(dimension()));
    }
    /// |L_k^-1 (x - mu_k)|^2, the Mahalanobis term of Eq. 4.33, by forward substitution.
    double mahalanobis2(std::size_t k, const Eigen::VectorXd& x) const {
        const Eigen::MatrixXd& l = factors_[k];
        Eigen::VectorXd z = x - components_[k].mean;
        for (Eigen::Index i = 0; i < z.size(); ++i) {  // L z = x - mu, column by column
            z[i] /= l(i, i);
            for (Eigen::Index r = i + 1; r < z.size(); ++r) z[r] -= z[i] * l(r, i);
        }
        double s = 0;
        for (Eigen::Index i = 0; i < z.size(); ++i) s += z[i] * z[i];
        return s;
    }
    double log_gaussian_unchecked(std::size_t k, const Eigen::VectorXd& x) const {
        const double log_2pi = std::log(2 * std::numbers::pi);
        return -0.5 * (mahalanobis2(k, x) + (static_cast<double>(x.size()) * log_2pi + log_det_[k]));
    }
    Eigen::VectorXd log_joint(const Eigen::VectorXd& x) const {
        Eigen::VectorXd l(static_cast<Eigen::Index>(components_.size()));
        for (std::size_t k = 0; k < components_.size(); ++k)
            l[static_cast<Eigen::Index>(k)] = components_[k].weight > 0
                                                  ? std::log(components_[k].weight) + log_gaussian_unchecked(k, x)
                                                  : -std::numeric_limits<double>::infinity();
        return l;
    }
    static double log_sum_exp(const Eigen::VectorXd& l) {
        const double m = l.maxCoeff();
        if (!std::isfinite(m)) return m;
        return m + std::log((l.array() - m).exp().sum());
    }

public:
    /// Row n, column k of `out` (N x K) = ln pi_k + ln N(x_n | mu_k, Sigma_k) for the rows x_n of
    /// `samples`, all samples of a component at once (-infinity for weight 0).
    void log_joint_all(const Eigen::MatrixXd& samples, Eigen::MatrixXd& out) const {
        const Eigen::Index N = samples.rows(), D = samples.cols();
        out.resize(N, static_cast<Eigen::Index>(components_.size()));
        const double log_2pi = std::log(2 * std::numbers::pi);
        Eigen::MatrixXd z(N, D);  // row n: L_k^-1 (x_n - mu_k), solved for all samples at once
        for (std::size_t k = 0; k < components_.size(); ++k) {
            const auto col = static_cast<Eigen::Index>(k);
            if (!(components_[k].weight > 0)) {
                out.col(col).setConstant(-std::numeric_limits<double>::infinity());
                continue;
            }
            const Eigen::MatrixXd& l = factors_[k];
            for (Eigen::Index i = 0; i < D; ++i)
                for (Eigen::Index n = 0; n < N; ++n) z(n, i) = samples(n, i) - components_[k].mean[i];
            for (Eigen::Index i = 0; i < D; ++i) {  // the solve of mahalanobis2, samples innermost
                for (Eigen::Index n = 0; n < N; ++n) z(n, i) /= l(i, i);
                for (Eigen::Index r = i + 1; r < D; ++r)
                    for (Eigen::Index n = 0; n < N; ++n) z(n, r) -= z(n, i) * l(r, i);
            }
            const double log_weight = std::log(components_[k].weight);
            for (Eigen::Index n = 0; n < N; ++n) {
                double m = 0;
                for (Eigen::Index i = 0; i < D; ++i) m += z(n, i) * z(n, i);
                out(n, col) = -0.5 * (m + static_cast<double>(D) * log_2pi + log_det_[k]) + log_weight;
            }
        }
    }

    /// Recomputes the Cholesky factors after the components were changed; fails as the constructor.
    void prepare() { try_prepare().value(); }
    /// prepare() that returns its error.
    result<void> try_prepare() {
        if (components_.empty()) return error("gaussian_mixture: no components");
        const Eigen::Index d = components_.front().mean.size();
        if (d == 0) return error("gaussian_mixture: dimension 0");
        double total = 0;
        factors_.clear();
        log_det_.clear();
        for (std::size_t k = 0; k < components_.size(); ++k) {
            const auto& c = components_[k];
            const std::string name = "gaussian_mixture: component " + std::to_string(k);
            if (c.mean.size() != d || c.covariance.rows() != d || c.covariance.cols() != d)
                return error(name + " has sizes inconsistent with dimension " + std::to_string(d));
            if (!(c.weight >= 0 && c.weight <= 1)) return error(name + ": weight outside [0, 1] (Eq. 4.35)");
            bool finite = true;
            double asymmetry = 0, size = 0;  // |C - C^T|^2 and |C|^2, Eigen's isApprox(C^T, 1e-9)
            for (Eigen::Index j = 0; j < d; ++j) {
                finite = finite && std::isfinite(c.mean[j]);
                for (Eigen::Index i = 0; i < d; ++i) {
                    finite = finite && std::isfinite(c.covariance(i, j));
                    asymmetry += (c.covariance(i, j) - c.covariance(j, i)) * (c.covariance(i, j) - c.covariance(j, i));
                    size += c.covariance(i, j) * c.covariance(i, j);
                }
            }
            if (!finite) return error(name + ": mean or covariance not finite");
            if (!(asymmetry <= 1e-9 * 1e-9 * size)) return error(name + ": covariance is not symmetric");
            total += c.weight;
            Eigen::MatrixXd l;
            if (!cholesky(c.covariance, l))
                return error(name + ": covariance is singular or not positive definite (raise gmm_options::regularisation)");
            double log_det = 0;
            for (Eigen::Index i = 0; i < d; ++i) log_det += 2 * std::log(l(i, i));
            factors_.push_back(std::move(l));
            log_det_.push_back(log_det);
        }
        if (std::abs(total - 1) > 1e-9)
            return error("gaussian_mixture: weights sum to " + std::to_string(total) + ", not 1 (Eq. 4.35)");
        return {};
    }

private:
    /// The lower factor L of a = L L^T from the lower triangle of a (the loops of Eigen's
    /// unblocked LLT); false when a pivot is not positive (or not a number).
    static bool cholesky(const Eigen::MatrixXd& a, Eigen::MatrixXd& l) {
        const Eigen::Index d = a.rows();
        l = Eigen::MatrixXd::Zero(d, d);
        for (Eigen::Index k = 0; k < d; ++k) {
            double s = 0;
            for (Eigen::Index j = 0; j < k; ++j) s += l(k, j) * l(k, j);
            const double x = a(k, k) - s;
            if (!(x > 0)) return false;
            l(k, k) = std::sqrt(x);
            for (Eigen::Index r = k + 1; r < d; ++r) {
                double t = 0;
                for (Eigen::Index j = 0; j < k; ++j) t += l(r, j) * l(k, j);
                l(r, k) = (a(r, k) - t) / l(k, k);
            }
        }
        return true;
    }

    std::vector<gaussian_component> components_;
    std::vector<Eigen::MatrixXd> factors_;  ///< the lower Cholesky factor of each covariance
    std::vector<double> log_det_;
};

namespace detail {
/// sum_n a[n] b[n] in four interleaved partial sums (as a matrix product's kernel does: faster
/// than one chain of dependent additions, and the same for every call).
inline double gmm_dot(const double* a, const double* b, Eigen::Index n) noexcept {
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    Eigen::Index i = 0;
    for (; i + 4 <= n; i += 4) {
        s0 += a[i] * b[i];
        s1 += a[i + 1] * b[i + 1];
        s2 += a[i + 2] * b[i + 2];
        s3 += a[i + 3] * b[i + 3];
    }
    for (; i < n; ++i) s0 += a[i] * b[i];
    return (s0 + s1) + (s2 + s3);
}

inline result<void> gmm_check(const Eigen::MatrixXd& samples, const char* what) {
    if (samples.rows() == 0 || samples.cols() == 0)
        return error(std::string(what) + ": no samples (empty data, " + std::to_string(samples.rows()) + "x" +
                     std::to_string(samples.cols()) + ")");
    for (Eigen::Index n = 0; n < samples.rows(); ++n)
        for (Eigen::Index j = 0; j < samples.cols(); ++j)
            if (!std::isfinite(samples(n, j)))
                return error(std::string(what) + ": value " + std::to_string(j) + " of sample " + std::to_string(n) +
                             " is not finite (NaN or infinity)");
    return {};
}
}  // namespace detail

/// EM (Steps 2-4 of Sect. 4.3.2) from the given initial mixture, on the rows of `samples` (N x D).
/// A component whose responsibilities all vanish (N_k = 0) keeps its mean and covariance and gets
/// weight 0. The fitted mixture, or the error for empty or non-finite data, a dimension mismatch,
/// bad options, or a covariance that becomes singular when options.regularisation = 0.
[[nodiscard]] inline result<gaussian_mixture> try_fit_gmm(const Eigen::MatrixXd& samples, gaussian_mixture start,
                                                          const gmm_options& options = {}) {
    if (auto ok = detail::gmm_check(samples, "fit_gmm"); !ok) return ok.error();
    if (samples.cols() != start.dimension())
        return error("fit_gmm: samples have " + std::to_string(samples.cols()) + " columns, the initial mixture " +
                     std::to_string(start.dimension()));
    if (options.max_iterations < 1) return error("fit_gmm: max_iterations must be at least 1");
    if (!(options.tolerance >= 0) || !(options.regularisation >= 0))
        return error("fit_gmm: tolerance and regularisation must be >= 0");
    const Eigen::Index N = samples.rows(), D = samples.cols();
    const auto K = static_cast<Eigen::Index>(start.size());
    gaussian_mixture g = std::move(start);
    Eigen::MatrixXd gamma(N, K);

    auto e_step = [&] {  // Eq. 4.49 into gamma; returns Eq. 4.54
        g.log_joint_all(samples, gamma);  // ln pi_k + ln N(x_n | mu_k, Sigma_k)
        double ll = 0;
        for (Eigen::Index n = 0; n < N; ++n) {  // log-sum-exp over the row
            double m = gamma(n, 0);
            for (Eigen::Index k = 1; k < K; ++k) m = std::max(m, gamma(n, k));
            double sum = std::exp(gamma(n, 0) - m);
            for (Eigen::Index k = 1; k < K; ++k) sum += std::exp(gamma(n, k) - m);
            const double log_p = m + std::log(sum);
            for (Eigen::Index k = 0; k < K; ++k) gamma(n, k) = std::exp(gamma(n, k) - log_p);
            ll += log_p;
        }
        return ll;
    };
    double ll = e_step();
    g.log_likelihoods.push_back(ll);
    std::vector<gaussian_component> next = g.components();
    Eigen::MatrixXd centred, weighted;  // M-step scratch, N x D
    for (int it = 1; it <= options.max_iterations; ++it) {
        // M-step, Eq. 4.50-4.53.
        for (Eigen::Index k = 0; k < K; ++k) {
            auto& c = next[static_cast<std::size_t>(k)];
            const double Nk = gamma.col(k).sum();  // Eq. 4.53
            if (!(Nk > 0)) {
                c.weight = 0;
                continue;
            }
            for (Eigen::Index j = 0; j < D; ++j)  // Eq. 4.50
                c.mean[j] = detail::gmm_dot(samples.col(j).data(), gamma.col(k).data(), N) / Nk;
            centred.resize(N, D);  // Eq. 4.51: sum_n gamma_nk (x_n - mu_k)(x_n - mu_k)^T
            weighted.resize(N, D);
            for (Eigen::Index j = 0; j < D; ++j)
                for (Eigen::Index n = 0; n < N; ++n) {
                    centred(n, j) = samples(n, j) - c.mean[j];
                    weighted(n, j) = centred(n, j) * gamma(n, k);
                }
            c.covariance.resize(D, D);
            for (Eigen::Index j = 0; j < D; ++j)
                for (Eigen::Index i = 0; i < D; ++i)
                    c.covariance(i, j) = detail::gmm_dot(centred.col(i).data(), weighted.col(j).data(), N);
            for (Eigen::Index j = 0; j < D; ++j)
                for (Eigen::Index i = 0; i <= j; ++i) {  // / Nk, symmetric exactly, + r I
                    const double v = 0.5 * (c.covariance(i, j) / Nk + c.covariance(j, i) / Nk);
                    c.covariance(i, j) = c.covariance(j, i) = v;
                }
            for (Eigen::Index i = 0; i < D; ++i) c.covariance(i, i) += options.regularisation;
            c.weight = Nk / static_cast<double>(N);  // Eq. 4.52
        }
        double total = 0;
        for (const auto& c : next) total += c.weight;
        for (auto& c : next) c.weight /= total;  // exact sum 1 despite rounding
        const auto log_likelihoods = std::move(g.log_likelihoods);
        auto made = gaussian_mixture::try_make(next);  // fails for a singular covariance
        if (!made) return made.error();
        g = std::move(*made);
        g.log_likelihoods = log_likelihoods;
        g.iterations = it;
        const double updated = e_step();  // Step 4, Eq. 4.54
        g.log_likelihoods.push_back(updated);
        const bool done = std::abs(updated - ll) <= options.tolerance * static_cast<double>(N);
        ll = updated;
        if (done) {
            g.converged = true;
            break;
        }
    }
    return g;
}

/// try_fit_gmm's mixture; fails with its error.
[[nodiscard]] inline gaussian_mixture fit_gmm(const Eigen::MatrixXd& samples, gaussian_mixture start,
                                              const gmm_options& options = {}) {
    return try_fit_gmm(samples, std::move(start), options).value();
}

/// Step 1 by k-means, then EM: a K-component mixture for the rows of `samples` (N x D), or the
/// error for K < 1, K > N, and as the other overload.
[[nodiscard]] inline result<gaussian_mixture> try_fit_gmm(const Eigen::MatrixXd& samples, std::size_t K,
                                                          const gmm_options& options = {}) {
    if (auto ok = detail::gmm_check(samples, "fit_gmm"); !ok) return ok.error();
    const Eigen::Index N = samples.rows(), D = samples.cols();
    if (K == 0) return error("fit_gmm: K = 0 components requested, expected at least 1");
    if (K > static_cast<std::size_t>(N))
        return error("fit_gmm: K = " + std::to_string(K) + " components requested for " + std::to_string(N) +
                     " samples; K must be at most the number of samples");
    std::vector<double> rows(static_cast<std::size_t>(N * D));
    for (Eigen::Index n = 0; n < N; ++n)
        for (Eigen::Index j = 0; j < D; ++j) rows[static_cast<std::size_t>(n * D + j)] = samples(n, j);
    const auto clusters = try_kmeans(rows, static_cast<std::size_t>(D), K, options.initialisation);
    if (!clusters) return clusters.error();  // bad k-means options
    const kmeans_result& km = *clusters;
    std::vector<gaussian_component> start(K);
    std::vector<double> counts(K, 0.0);
    // out += (x_n - mean)(x_n - mean)^T
    const auto add_scatter = [&](Eigen::Index n, const Eigen::VectorXd& mean, Eigen::MatrixXd& out) {
        for (Eigen::Index j = 0; j < D; ++j)
            for (Eigen::Index i = 0; i < D; ++i) out(i, j) += (samples(n, i) - mean[i]) * (samples(n, j) - mean[j]);
    };
    for (std::size_t k = 0; k < K; ++k) {
        start[k].mean = Eigen::Map<const Eigen::VectorXd>(km.centre(k).data(), D);
        start[k].covariance.setZero(D, D);
    }
    for (Eigen::Index n = 0; n < N; ++n) {
        const auto k = static_cast<std::size_t>(km.labels[static_cast<std::size_t>(n)]);
        add_scatter(n, start[k].mean, start[k].covariance);
        counts[k] += 1;
    }
    // A cluster of one sample (or of equal samples) has a zero covariance: it gets the covariance
    // of all the data instead, so that EM can start.
    Eigen::VectorXd mean_all = Eigen::VectorXd::Zero(D);
    for (Eigen::Index j = 0; j < D; ++j) {
        for (Eigen::Index n = 0; n < N; ++n) mean_all[j] += samples(n, j);
        mean_all[j] /= static_cast<double>(N);
    }
    Eigen::MatrixXd all = Eigen::MatrixXd::Zero(D, D);
    for (Eigen::Index n = 0; n < N; ++n) add_scatter(n, mean_all, all);
    all /= static_cast<double>(N);
    for (std::size_t k = 0; k < K; ++k) {
        start[k].weight = counts[k] / static_cast<double>(N);
        if (counts[k] > 0) start[k].covariance /= counts[k];
        if (counts[k] < 2) start[k].covariance = all;
        for (Eigen::Index i = 0; i < D; ++i) start[k].covariance(i, i) += options.regularisation;
    }
    auto mixture = gaussian_mixture::try_make(std::move(start));
    if (!mixture) return mixture.error();
    return try_fit_gmm(samples, std::move(*mixture), options);
}

/// try_fit_gmm's mixture; fails with its error.
[[nodiscard]] inline gaussian_mixture fit_gmm(const Eigen::MatrixXd& samples, std::size_t K, const gmm_options& options = {}) {
    return try_fit_gmm(samples, K, options).value();
}

}  // namespace vigil::inline VIGIL_ABI
