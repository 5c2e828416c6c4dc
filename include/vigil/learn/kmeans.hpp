// k-means clustering, Sect. 4.3.1: the Lloyd-Forgy iteration (Steps 1-4, Eq. 4.18-4.22) with
// random data items (Forgy) or k-means++ seeding as Step 1, or caller-given initial means.
#pragma once

#include <algorithm>
#include <cmath>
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

/// Step 1 of Sect. 4.3.1: how the k initial means are chosen.
enum class kmeans_init {
    forgy,      ///< k distinct data items drawn uniformly at random (the book's "select randomly ... in the set of all data items")
    plus_plus,  ///< k-means++ (Arthur & Vassilvitskii 2007): each further item drawn with probability ~ squared distance to the nearest chosen mean
};

struct kmeans_options {
    kmeans_init init = kmeans_init::forgy;
    /// Upper bound on the number of assignment steps (the book's t).
    int max_iterations = 100;
    /// Step 4's "significant change": besides stopping when no assignment changes, stop when no mean
    /// moved farther than this (Euclidean). 0 = only the no-change rule.
    double tolerance = 0.0;
    /// Seed of the random choices of Step 1 (std::mt19937_64): same seed, same clustering.
    std::uint64_t seed = 0x6b6d65616e73ULL;
};

/// Samples are row-major: sample i is samples[i*dimension .. (i+1)*dimension).
struct kmeans_result {
    std::size_t dimension = 0;
    std::vector<double> centres;  ///< k x dimension, the means of the clusters given by `labels` (Eq. 4.22)
    std::vector<int> labels;      ///< cluster index in [0, k) of every sample
    int iterations = 0;           ///< assignment steps done (Table 4.1 example: 3)
    bool converged = false;       ///< stopped by Step 4 (no change / shift <= tolerance), not by max_iterations
    double compactness = 0;       ///< Eq. 4.19, sum of squared distances of the samples to their means

    [[nodiscard]] std::size_t k() const noexcept { return dimension ? centres.size() / dimension : 0; }
    [[nodiscard]] std::span<const double> centre(std::size_t i) const {
        return std::span<const double>(centres).subspan(i * dimension, dimension);
    }
};

namespace detail {

/// The number of samples of `dimension` values in `samples`, or the error for data that is not
/// a non-empty whole number of finite samples.
inline result<std::size_t> kmeans_count(std::span<const double> samples, std::size_t dimension, const char* what) {
    if (dimension == 0) return error(std::string(what) + ": dimension 0, expected at least 1 value per sample");
    if (samples.empty()) return error(std::string(what) + ": no samples (empty data)");
    if (samples.size() % dimension != 0)
        return error(std::string(what) + ": " + std::to_string(samples.size()) +
                     " values are not a multiple of the dimension " + std::to_string(dimension));
    for (std::size_t i = 0; i < samples.size(); ++i)
        if (!std::isfinite(samples[i]))
            return error(std::string(what) + ": value " + std::to_string(i % dimension) + " of sample " +
                         std::to_string(i / dimension) + " is not finite (NaN or infinity)");
    return samples.size() / dimension;
}
inline std::size_t kmeans_check(std::span<const double> samples, std::size_t dimension, const char* what) {
    return kmeans_count(samples, dimension, what).value();
}
/// k clusters for n samples: 1 <= k <= n, else the error.
inline result<void> kmeans_cluster_count(std::size_t k, std::size_t n) {
    if (k == 0) return error("kmeans: k = 0 clusters requested, expected at least 1");
    if (k > n)
        return error("kmeans: k = " + std::to_string(k) + " clusters requested for " + std::to_string(n) +
                     " samples; k must be at most the number of samples");
    return {};
}

inline double kmeans_squared_distance(const double* a, const double* b, std::size_t dimension) noexcept {
    double s = 0;
    for (std::size_t j = 0; j < dimension; ++j) {
        const double d = a[j] - b[j];
        s += d * d;
    }
    return s;
}

}  // namespace detail

/// The book's distance matrix D_t (Eq. 4.23): entry [i*n + x] is the Euclidean distance (Eq. 4.18)
/// of sample x to mean i; k rows of n values.
[[nodiscard]] inline std::vector<double> distance_matrix(std::span<const double> samples, std::size_t dimension,
                                                         std::span<const double> centres) {
    const std::size_t n = detail::kmeans_check(samples, dimension, "distance_matrix");
    const std::size_t k = detail::kmeans_check(centres, dimension, "distance_matrix (centres)");
    std::vector<double> d(k * n);
    for (std::size_t i = 0; i < k; ++i)
        for (std::size_t x = 0; x < n; ++x)
            d[i * n + x] = std::sqrt(detail::kmeans_squared_distance(&samples[x * dimension], &centres[i * dimension], dimension));
    return d;
}

/// Step 2 (Eq. 4.21): every sample goes to its nearest mean; on equal distances to the mean of the
/// smaller index, as the book says.
[[nodiscard]] inline std::vector<int> kmeans_assign(std::span<const double> samples, std::size_t dimension,
                                                    std::span<const double> centres) {
    const std::size_t n = detail::kmeans_check(samples, dimension, "kmeans_assign");
    const std::size_t k = detail::kmeans_check(centres, dimension, "kmeans_assign (centres)");
    std::vector<int> labels(n);
    for (std::size_t x = 0; x < n; ++x) {
        double best = std::numeric_limits<double>::infinity();
        int best_i = 0;
        for (std::size_t i = 0; i < k; ++i) {
            const double d = detail::kmeans_squared_distance(&samples[x * dimension], &centres[i * dimension], dimension);
            if (d < best) best = d, best_i = static_cast<int>(i);
        }
        labels[x] = best_i;
    }
    return labels;
}

/// Step 3 (Eq. 4.22): the mean of each cluster. A cluster that lost all its samples keeps its
/// previous mean `previous` (documented choice; the book does not treat empty clusters).
[[nodiscard]] inline std::vector<double> kmeans_update(std::span<const double> samples, std::size_t dimension,
                                                       std::span<const int> labels, std::span<const double> previous) {
    const std::size_t n = detail::kmeans_check(samples, dimension, "kmeans_update");
    const std::size_t k = detail::kmeans_check(previous, dimension, "kmeans_update (previous centres)");
    if (labels.size() != n)
        fail("kmeans_update: " + std::to_string(labels.size()) + " labels for " + std::to_string(n) + " samples");
    std::vector<double> sums(k * dimension, 0.0);
    std::vector<std::size_t> counts(k, 0);
    for (std::size_t x = 0; x < n; ++x) {
        if (labels[x] < 0 || static_cast<std::size_t>(labels[x]) >= k)
            fail("kmeans_update: label " + std::to_string(labels[x]) + " of sample " + std::to_string(x) +
                 " outside [0, " + std::to_string(k) + ")");
        const std::size_t i = static_cast<std::size_t>(labels[x]);
        ++counts[i];
        for (std::size_t j = 0; j < dimension; ++j) sums[i * dimension + j] += samples[x * dimension + j];
    }
    for (std::size_t i = 0; i < k; ++i)
        for (std::size_t j = 0; j < dimension; ++j)
            sums[i * dimension + j] = counts[i] ? sums[i * dimension + j] / static_cast<double>(counts[i])
                                                : previous[i * dimension + j];
    return sums;
}

/// Eq. 4.19: sum over clusters of the squared distances of their samples to their mean.
[[nodiscard]] inline double kmeans_compactness(std::span<const double> samples, std::size_t dimension,
                                               std::span<const double> centres, std::span<const int> labels) {
    const std::size_t n = detail::kmeans_check(samples, dimension, "kmeans_compactness");
    const std::size_t k = detail::kmeans_check(centres, dimension, "kmeans_compactness (centres)");
    if (labels.size() != n) fail("kmeans_compactness: label count differs from the sample count");
    double s = 0;
    for (std::size_t x = 0; x < n; ++x) {
        if (labels[x] < 0 || static_cast<std::size_t>(labels[x]) >= k) fail("kmeans_compactness: label out of range");
        s += detail::kmeans_squared_distance(&samples[x * dimension], &centres[static_cast<std::size_t>(labels[x]) * dimension],
                                      dimension);
    }
    return s;
}

/// Step 1: indices of the k data items that become the initial means.
[[nodiscard]] inline std::vector<std::size_t> kmeans_initial_indices(std::span<const double> samples,
                                                                     std::size_t dimension, std::size_t k,
                                                                     kmeans_init init, std::uint64_t seed) {
    const std::size_t n = detail::kmeans_check(samples, dimension, "kmeans");
    detail::kmeans_cluster_count(k, n).value();
    detail::learn_random random(seed);
    std::vector<std::size_t> chosen;
    chosen.reserve(k);
    if (init == kmeans_init::forgy) {
        // Partial Fisher-Yates shuffle: k distinct items.
        std::vector<std::size_t> order(n);
        std::iota(order.begin(), order.end(), std::size_t{0});
        for (std::size_t i = 0; i < k; ++i) {
            const std::size_t j = i + random.index(n - i);
            std::swap(order[i], order[j]);
            chosen.push_back(order[i]);
        }
        return chosen;
    }
    // k-means++: D^2 sampling.
    chosen.push_back(random.index(n));
    std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
    while (chosen.size() < k) {
        const double* last = &samples[chosen.back() * dimension];
        double total = 0;
        for (std::size_t x = 0; x < n; ++x) {
            const double d = detail::kmeans_squared_distance(&samples[x * dimension], last, dimension);
            if (d < nearest[x]) nearest[x] = d;
            total += nearest[x];
        }
        std::size_t pick = n;
        if (total > 0) {
            const double target = random.uniform() * total;
            double running = 0;
            for (std::size_t x = 0; x < n; ++x) {
                running += nearest[x];
                if (nearest[x] > 0 && running > target) {
                    pick = x;
                    break;
                }
            }
            if (pick == n)  // rounding: the last item with a positive weight
                for (std::size_t x = n; x-- > 0;)
                    if (nearest[x] > 0) {
                        pick = x;
                        break;
                    }
        } else {
            pick = random.index(n);  // all remaining items coincide with chosen means
        }
        chosen.push_back(pick);
    }
    return chosen;
}

/// Steps 2-4 from the given initial means (k = initial_centres.size() / dimension).
/// Stops when an assignment step changes no label (the book's G_t = G_{t-1}), when no mean moves
/// farther than options.tolerance, or after options.max_iterations assignment steps. The
/// clustering, or the error for data or centres that are empty, ragged or not finite, more
/// centres than samples, or bad options.
[[nodiscard]] inline result<kmeans_result> try_kmeans(std::span<const double> samples, std::size_t dimension,
                                                      std::span<const double> initial_centres,
                                                      const kmeans_options& options = {}) {
    const auto n = detail::kmeans_count(samples, dimension, "kmeans");
    if (!n) return n.error();
    const auto centre_count = detail::kmeans_count(initial_centres, dimension, "kmeans (initial centres)");
    if (!centre_count) return centre_count.error();
    const std::size_t k = *centre_count;
    if (auto ok = detail::kmeans_cluster_count(k, *n); !ok) return ok.error();
    if (options.max_iterations < 1)
        return error("kmeans: max_iterations = " + std::to_string(options.max_iterations) + ", expected at least 1");
    if (!(options.tolerance >= 0)) return error("kmeans: tolerance must be >= 0");

    kmeans_result r;
    r.dimension = dimension;
    r.centres.assign(initial_centres.begin(), initial_centres.end());
    for (int t = 1;; ++t) {
        std::vector<int> labels = kmeans_assign(samples, dimension, r.centres);  // Step 2
        r.iterations = t;
        if (t > 1 && labels == r.labels) {
            r.converged = true;
            break;
        }
        r.labels = std::move(labels);
        std::vector<double> next = kmeans_update(samples, dimension, r.labels, r.centres);  // Step 3
        double shift = 0;
        for (std::size_t i = 0; i < k; ++i)
            shift = std::max(shift, detail::kmeans_squared_distance(&next[i * dimension], &r.centres[i * dimension], dimension));
        r.centres = std::move(next);
        if (std::sqrt(shift) <= options.tolerance) {
            r.converged = true;
            break;
        }
        if (t >= options.max_iterations) break;
    }
    r.compactness = kmeans_compactness(samples, dimension, r.centres, r.labels);
    return r;
}

/// try_kmeans's clustering; fails with its error.
[[nodiscard]] inline kmeans_result kmeans(std::span<const double> samples, std::size_t dimension,
                                          std::span<const double> initial_centres, const kmeans_options& options = {}) {
    return try_kmeans(samples, dimension, initial_centres, options).value();
}

/// k-means with Step 1 by options.init and options.seed; errors as the other try_kmeans.
[[nodiscard]] inline result<kmeans_result> try_kmeans(std::span<const double> samples, std::size_t dimension,
                                                      std::size_t k, const kmeans_options& options = {}) {
    const auto n = detail::kmeans_count(samples, dimension, "kmeans");
    if (!n) return n.error();
    if (auto ok = detail::kmeans_cluster_count(k, *n); !ok) return ok.error();
    const std::vector<std::size_t> start = kmeans_initial_indices(samples, dimension, k, options.init, options.seed);
    std::vector<double> centres;
    centres.reserve(k * dimension);
    for (std::size_t i : start)
        centres.insert(centres.end(), samples.begin() + static_cast<std::ptrdiff_t>(i * dimension),
                       samples.begin() + static_cast<std::ptrdiff_t>((i + 1) * dimension));
    return try_kmeans(samples, dimension, std::span<const double>(centres), options);
}

/// try_kmeans's clustering; fails with its error.
[[nodiscard]] inline kmeans_result kmeans(std::span<const double> samples, std::size_t dimension, std::size_t k,
                                          const kmeans_options& options = {}) {
    return try_kmeans(samples, dimension, k, options).value();
}

}  // namespace vigil::inline VIGIL_ABI
