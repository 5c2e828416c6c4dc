// Gaussian mixture models fitted by expectation-maximisation, Sect. 4.3.2 (after Bishop): the mixture
// density of Eq. 4.34/4.39, responsibilities Eq. 4.40/4.49, the M-step of Eq. 4.50-4.53 and the
// log-likelihood of Eq. 4.41/4.54 as convergence measure. Needs Eigen (covariances, Cholesky).
#pragma once

#include <Eigen/Cholesky>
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
        Eigen::VectorXd x;
        for (Eigen::Index n = 0; n < samples.rows(); ++n) {
            x = samples.row(n).transpose();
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
    double log_gaussian_unchecked(std::size_t k, const Eigen::VectorXd& x) const {
        const Eigen::VectorXd z = factors_[k].matrixL().solve(x - components_[k].mean);
        return -0.5 * (static_cast<double>(x.size()) * std::log(2 * std::numbers::pi) + log_det_[k] + z.squaredNorm());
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
        for (std::size_t k = 0; k < components_.size(); ++k) {
            const auto col = static_cast<Eigen::Index>(k);
            if (!(components_[k].weight > 0)) {
                out.col(col).setConstant(-std::numeric_limits<double>::infinity());
                continue;
            }
            Eigen::MatrixXd z = (samples.rowwise() - components_[k].mean.transpose()).transpose();  // D x N
            factors_[k].matrixL().solveInPlace(z);
            out.col(col) = (-0.5 * (z.colwise().squaredNorm().array() + static_cast<double>(D) * log_2pi + log_det_[k]) +
                            std::log(components_[k].weight))
                               .transpose()
                               .matrix();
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
            if (!c.mean.allFinite() || !c.covariance.allFinite()) return error(name + ": mean or covariance not finite");
            if (!c.covariance.isApprox(c.covariance.transpose(), 1e-9))
                return error(name + ": covariance is not symmetric");
            total += c.weight;
            Eigen::LLT<Eigen::MatrixXd> llt(c.covariance);
            if (llt.info() != Eigen::Success || !(llt.matrixL().toDenseMatrix().diagonal().minCoeff() > 0))
                return error(name + ": covariance is singular or not positive definite (raise gmm_options::regularisation)");
            double log_det = 0;
            for (Eigen::Index i = 0; i < d; ++i) log_det += 2 * std::log(llt.matrixL().toDenseMatrix()(i, i));
            factors_.push_back(std::move(llt));
            log_det_.push_back(log_det);
        }
        if (std::abs(total - 1) > 1e-9)
            return error("gaussian_mixture: weights sum to " + std::to_string(total) + ", not 1 (Eq. 4.35)");
        return {};
    }

private:
    std::vector<gaussian_component> components_;
    std::vector<Eigen::LLT<Eigen::MatrixXd>> factors_;
    std::vector<double> log_det_;
};

namespace detail {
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
        for (Eigen::Index n = 0; n < N; ++n) {
            const double m = gamma.row(n).maxCoeff();
            const double log_p = m + std::log((gamma.row(n).array() - m).exp().sum());
            gamma.row(n) = (gamma.row(n).array() - log_p).exp().matrix();
            ll += log_p;
        }
        return ll;
    };
    double ll = e_step();
    g.log_likelihoods.push_back(ll);
    std::vector<gaussian_component> next = g.components();
    for (int it = 1; it <= options.max_iterations; ++it) {
        // M-step, Eq. 4.50-4.53.
        for (Eigen::Index k = 0; k < K; ++k) {
            auto& c = next[static_cast<std::size_t>(k)];
            const double Nk = gamma.col(k).sum();  // Eq. 4.53
            if (!(Nk > 0)) {
                c.weight = 0;
                continue;
            }
            c.mean = (samples.transpose() * gamma.col(k)) / Nk;  // Eq. 4.50
            const Eigen::MatrixXd centred = samples.rowwise() - c.mean.transpose();
            c.covariance = (centred.transpose() * (centred.array().colwise() * gamma.col(k).array()).matrix()) / Nk;  // Eq. 4.51
            c.covariance = 0.5 * (c.covariance + c.covariance.transpose()).eval();
            c.covariance += options.regularisation * Eigen::MatrixXd::Identity(D, D);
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
    for (std::size_t k = 0; k < K; ++k) {
        start[k].mean = Eigen::Map<const Eigen::VectorXd>(km.centre(k).data(), D);
        start[k].covariance = Eigen::MatrixXd::Zero(D, D);
    }
    for (Eigen::Index n = 0; n < N; ++n) {
        const auto k = static_cast<std::size_t>(km.labels[static_cast<std::size_t>(n)]);
        const Eigen::VectorXd d = samples.row(n).transpose() - start[k].mean;
        start[k].covariance += d * d.transpose();
        counts[k] += 1;
    }
    // A cluster of one sample (or of equal samples) has a zero covariance: it gets the covariance
    // of all the data instead, so that EM can start.
    Eigen::MatrixXd all = Eigen::MatrixXd::Zero(D, D);
    const Eigen::VectorXd mean_all = samples.colwise().mean().transpose();
    for (Eigen::Index n = 0; n < N; ++n) {
        const Eigen::VectorXd d = samples.row(n).transpose() - mean_all;
        all += d * d.transpose();
    }
    all /= static_cast<double>(N);
    for (std::size_t k = 0; k < K; ++k) {
        start[k].weight = counts[k] / static_cast<double>(N);
        if (counts[k] > 0) start[k].covariance /= counts[k];
        if (counts[k] < 2) start[k].covariance = all;
        start[k].covariance += options.regularisation * Eigen::MatrixXd::Identity(D, D);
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
