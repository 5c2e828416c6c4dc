// Performance analysis of detectors and classifiers (Sect. 4.1): precision and recall rates
// (Eq. 4.1), the overlap ratio test of Eq. 4.2 with the book's threshold t = 0.80, one-to-one
// matching of detections to ground truth, precision-recall and ROC curves as data.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <numeric>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/geometry.hpp"

namespace vigil::inline VIGIL_ABI {

/// Sect. 4.1: "we consider t = 0.80 as a strict measure to confirm a detection D as contributing
/// to TP". The PASCAL VOC convention is 0.5.
inline constexpr double book_overlap_threshold = 0.80;

/// TP, FP and FN of a detector on a set of frames (TN is not countable for detection, Sect. 4.1).
struct detection_counts {
    std::size_t true_positives = 0;
    std::size_t false_positives = 0;
    std::size_t false_negatives = 0;

    /// PR = TP / (TP + FP), Eq. 4.1; 1 when there are no detections at all (nothing wrong claimed).
    [[nodiscard]] constexpr double precision() const noexcept {
        const std::size_t n = true_positives + false_positives;
        return n ? static_cast<double>(true_positives) / static_cast<double>(n) : 1.0;
    }
    /// RR = TP / (TP + FN), Eq. 4.1; 1 when there is no ground truth (nothing to find).
    [[nodiscard]] constexpr double recall() const noexcept {
        const std::size_t n = true_positives + false_negatives;
        return n ? static_cast<double>(true_positives) / static_cast<double>(n) : 1.0;
    }
    constexpr detection_counts& operator+=(const detection_counts& o) noexcept {
        true_positives += o.true_positives;
        false_positives += o.false_positives;
        false_negatives += o.false_negatives;
        return *this;
    }
    friend constexpr bool operator==(const detection_counts&, const detection_counts&) = default;
};

/// Eq. 4.1 on counts; the same conventions as detection_counts for empty denominators.
[[nodiscard]] constexpr double precision_rate(std::size_t tp, std::size_t fp) noexcept {
    return detection_counts{tp, fp, 0}.precision();
}
[[nodiscard]] constexpr double recall_rate(std::size_t tp, std::size_t fn) noexcept {
    return detection_counts{tp, 0, fn}.recall();
}

/// Eq. 4.2: a detection D confirms a ground-truth box T when a_o = A(D ∩ T) / A(D ∪ T) >= t.
template <class T>
[[nodiscard]] constexpr bool overlaps_enough(const rect<T>& detection, const rect<T>& truth,
                                             double threshold = book_overlap_threshold) noexcept {
    return overlap_ratio(detection, truth) >= threshold;
}

/// A pair of detection index and ground-truth index with their overlap ratio.
struct detection_match {
    std::size_t detection = 0;
    std::size_t truth = 0;
    double overlap = 0;
    friend constexpr bool operator==(const detection_match&, const detection_match&) = default;
};

struct match_result {
    std::vector<detection_match> matches;             // TP, in the order they were made
    std::vector<std::size_t> unmatched_detections;    // FP, ascending
    std::vector<std::size_t> unmatched_truths;        // FN, ascending
    [[nodiscard]] detection_counts counts() const noexcept {
        return {matches.size(), unmatched_detections.size(), unmatched_truths.size()};
    }
};

namespace detail {
inline void require_overlap_threshold(double t, const char* what) {
    if (!(t > 0.0 && t <= 1.0))
        fail(std::string(what) + ": overlap threshold " + std::to_string(t) + " must lie in (0, 1]");
}
}  // namespace detail

/// One-to-one matching of detections to ground truth, greedy by best overlap: all pairs with
/// overlap ratio >= threshold (Eq. 4.2) are taken in order of decreasing overlap (ties: lower
/// detection index, then lower truth index) and a pair is kept when neither of its boxes is
/// matched yet. Each truth box confirms at most one detection, so a second detection of the same
/// object is a false positive. Throws vigil::error for a threshold outside (0, 1].
template <class T>
[[nodiscard]] match_result match_detections(std::span<const rect<T>> detections, std::span<const rect<T>> truths,
                                            double threshold = book_overlap_threshold) {
    detail::require_overlap_threshold(threshold, "match_detections");
    std::vector<detection_match> candidates;
    for (std::size_t d = 0; d < detections.size(); ++d)
        for (std::size_t t = 0; t < truths.size(); ++t) {
            const double a = overlap_ratio(detections[d], truths[t]);
            if (a >= threshold) candidates.push_back({d, t, a});
        }
    std::sort(candidates.begin(), candidates.end(), [](const detection_match& a, const detection_match& b) {
        if (a.overlap != b.overlap) return a.overlap > b.overlap;
        return std::tie(a.detection, a.truth) < std::tie(b.detection, b.truth);
    });
    std::vector<char> detection_used(detections.size(), 0), truth_used(truths.size(), 0);
    match_result result;
    for (const detection_match& m : candidates) {
        if (detection_used[m.detection] || truth_used[m.truth]) continue;
        detection_used[m.detection] = truth_used[m.truth] = 1;
        result.matches.push_back(m);
    }
    for (std::size_t d = 0; d < detections.size(); ++d)
        if (!detection_used[d]) result.unmatched_detections.push_back(d);
    for (std::size_t t = 0; t < truths.size(); ++t)
        if (!truth_used[t]) result.unmatched_truths.push_back(t);
    return result;
}
template <class T>
[[nodiscard]] match_result match_detections(const std::vector<rect<T>>& detections, const std::vector<rect<T>>& truths,
                                            double threshold = book_overlap_threshold) {
    return match_detections(std::span<const rect<T>>(detections), std::span<const rect<T>>(truths), threshold);
}

/// A detection with the detector's confidence (larger = more confident).
template <class T = int>
struct scored_detection {
    rect<T> box{};
    double score = 0;
};

/// The detections and ground truth of one frame (image).
template <class T = int>
struct frame_result {
    std::vector<scored_detection<T>> detections;
    std::vector<rect<T>> truths;
};

/// One point of a precision-recall curve: the detections with score >= threshold, matched frame
/// by frame with match_detections.
struct pr_point {
    double threshold = 0;
    detection_counts counts;
    [[nodiscard]] double precision() const noexcept { return counts.precision(); }
    [[nodiscard]] double recall() const noexcept { return counts.recall(); }
};

/// Precision-recall curve over a set of frames: one point per distinct detection score, from the
/// highest score (fewest detections) down to the lowest (all detections). The false-positive
/// count of each point against its recall is the book's detection ROC curve (Sect. 4.1, "FP and
/// PR rates on its axes"). Matching is recomputed per threshold, so the cost is
/// O(distinct scores * detections * truths). Throws vigil::error for a NaN score or a threshold
/// outside (0, 1].
template <class T>
[[nodiscard]] std::vector<pr_point> precision_recall_curve(std::span<const frame_result<T>> frames,
                                                           double overlap_threshold = book_overlap_threshold) {
    detail::require_overlap_threshold(overlap_threshold, "precision_recall_curve");
    std::vector<double> scores;
    for (const auto& f : frames)
        for (const auto& d : f.detections) {
            if (std::isnan(d.score)) fail("precision_recall_curve: a detection has a NaN score");
            scores.push_back(d.score);
        }
    std::sort(scores.begin(), scores.end(), std::greater<>());
    scores.erase(std::unique(scores.begin(), scores.end()), scores.end());
    std::vector<pr_point> curve;
    std::vector<rect<T>> kept;
    for (const double s : scores) {
        pr_point p{s, {}};
        for (const auto& f : frames) {
            kept.clear();
            for (const auto& d : f.detections)
                if (d.score >= s) kept.push_back(d.box);
            p.counts += match_detections(std::span<const rect<T>>(kept), std::span<const rect<T>>(f.truths),
                                         overlap_threshold)
                            .counts();
        }
        curve.push_back(p);
    }
    return curve;
}
template <class T>
[[nodiscard]] std::vector<pr_point> precision_recall_curve(const std::vector<frame_result<T>>& frames,
                                                           double overlap_threshold = book_overlap_threshold) {
    return precision_recall_curve(std::span<const frame_result<T>>(frames), overlap_threshold);
}

/// Average precision: the area under the precision-recall step curve, sum over the points of
/// (R_i - R_{i-1}) P_i with R_0 = 0 (no interpolation).
[[nodiscard]] inline double average_precision(std::span<const pr_point> curve) noexcept {
    double area = 0, previous_recall = 0;
    for (const pr_point& p : curve) {
        area += (p.recall() - previous_recall) * p.precision();
        previous_recall = p.recall();
    }
    return area;
}
[[nodiscard]] inline double average_precision(const std::vector<pr_point>& curve) noexcept {
    return average_precision(std::span<const pr_point>(curve));
}

/// One point of a classifier's ROC curve: true- and false-positive rates of "score >= threshold".
struct roc_point {
    double threshold = 0;
    double true_positive_rate = 0;
    double false_positive_rate = 0;
};

/// ROC curve of a binary classifier (samples with a score and a label, true = positive): starts
/// at (0, 0) with threshold +infinity, then one point per distinct score in decreasing order,
/// ending at (1, 1). Equal scores move along a diagonal (ties are not broken). Throws
/// vigil::error for different lengths, NaN scores, or no positive or no negative sample.
[[nodiscard]] inline std::vector<roc_point> roc_curve(std::span<const double> scores, std::span<const bool> labels) {
    if (scores.size() != labels.size())
        fail("roc_curve: " + std::to_string(scores.size()) + " scores but " + std::to_string(labels.size()) + " labels");
    std::size_t positives = 0;
    for (std::size_t i = 0; i < scores.size(); ++i) {
        if (std::isnan(scores[i])) fail("roc_curve: score " + std::to_string(i) + " is NaN");
        positives += labels[i];
    }
    const std::size_t negatives = scores.size() - positives;
    if (positives == 0 || negatives == 0)
        fail("roc_curve: needs at least one positive and one negative sample, got " + std::to_string(positives) +
             " and " + std::to_string(negatives));
    std::vector<std::size_t> order(scores.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });
    std::vector<roc_point> curve{{std::numeric_limits<double>::infinity(), 0.0, 0.0}};
    std::size_t tp = 0, fp = 0;
    for (std::size_t k = 0; k < order.size();) {
        const double s = scores[order[k]];
        for (; k < order.size() && scores[order[k]] == s; ++k) (labels[order[k]] ? tp : fp) += 1;
        curve.push_back({s, static_cast<double>(tp) / static_cast<double>(positives),
                         static_cast<double>(fp) / static_cast<double>(negatives)});
    }
    return curve;
}
[[nodiscard]] inline std::vector<roc_point> roc_curve(const std::vector<double>& scores, const std::vector<bool>& labels) {
    std::vector<char> copy(labels.begin(), labels.end());
    std::unique_ptr<bool[]> flags(new bool[copy.size()]);
    for (std::size_t i = 0; i < copy.size(); ++i) flags[i] = copy[i] != 0;
    return roc_curve(std::span<const double>(scores), std::span<const bool>(flags.get(), copy.size()));
}

/// Area under a ROC curve by the trapezoidal rule (equals the probability that a random positive
/// scores above a random negative, ties counting one half).
[[nodiscard]] inline double area_under_curve(std::span<const roc_point> curve) noexcept {
    double area = 0;
    for (std::size_t i = 1; i < curve.size(); ++i)
        area += (curve[i].false_positive_rate - curve[i - 1].false_positive_rate) *
                (curve[i].true_positive_rate + curve[i - 1].true_positive_rate) / 2;
    return area;
}
[[nodiscard]] inline double area_under_curve(const std::vector<roc_point>& curve) noexcept {
    return area_under_curve(std::span<const roc_point>(curve));
}

}  // namespace vigil::inline VIGIL_ABI
