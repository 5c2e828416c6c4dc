// Grouping of raw detections into objects, as cv::groupRectangles does after the cascade (the
// book's minimum number of neighbours, MNN, Sect. 5.5.1): rectangles are similar when all four
// edges differ by at most eps * (min width + min height) / 2; the transitive closure of
// similarity forms clusters; a cluster with more than `min_neighbors` members becomes its average
// rectangle, unless it lies inside a stronger cluster.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <span>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/geometry.hpp"

namespace vigil::inline VIGIL_ABI {

/// OpenCV's GROUP_EPS for cascade detections.
inline constexpr double group_eps = 0.2;

/// cv::SimilarRects.
[[nodiscard]] inline bool similar_rects(const rect<int>& a, const rect<int>& b, double eps) noexcept {
    const double delta = eps * (std::min(a.width, b.width) + std::min(a.height, b.height)) * 0.5;
    return std::abs(a.x - b.x) <= delta && std::abs(a.y - b.y) <= delta &&
           std::abs(a.x + a.width - b.x - b.width) <= delta && std::abs(a.y + a.height - b.y - b.height) <= delta;
}

struct grouped_rect {
    rect<int> box;
    int neighbors = 0;  // cluster size
    double score = 0;   // the largest member score (detectMultiScale3's level weight), 0 without scores
};

/// The scratch memory of partition_rects and group_rectangles, kept by a caller that groups every
/// frame (vigil::detector does) so that grouping allocates nothing once it has seen the largest
/// list; the results never depend on what it held before.
struct group_workspace {
    std::vector<std::size_t> parent;
    std::vector<int> label, id, count;
    std::vector<rect<int>> sum, average;
    std::vector<double> best;
};

/// Cluster labels of the similarity graph's connected components, numbered 0, 1, ... in the order
/// in which each cluster's first member appears (as cv::partition numbers them), into `label`
/// (resized to rects.size()); returns the number of clusters.
inline int partition_rects(std::span<const rect<int>> rects, double eps, std::vector<int>& label, group_workspace& work) {
    const std::size_t n = rects.size();
    auto& parent = work.parent;
    parent.resize(n);
    std::iota(parent.begin(), parent.end(), std::size_t{0});
    const auto find = [&parent](std::size_t i) {
        while (parent[i] != i) i = parent[i] = parent[parent[i]];
        return i;
    };
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j)
            if (similar_rects(rects[i], rects[j], eps)) {
                const std::size_t a = find(i), b = find(j);
                if (a != b) parent[std::max(a, b)] = std::min(a, b);
            }
    label.resize(n);
    work.id.assign(n, -1);
    int next = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t root = find(i);
        if (work.id[root] < 0) work.id[root] = next++;
        label[i] = work.id[root];
    }
    return next;
}

/// The same, returning the labels (and the cluster count in `classes`).
[[nodiscard]] inline std::vector<int> partition_rects(const std::vector<rect<int>>& rects, double eps, int* classes = nullptr) {
    group_workspace work;
    std::vector<int> label;
    const int n = partition_rects(rects, eps, label, work);
    if (classes) *classes = n;
    return label;
}

namespace detail {
inline int round_to_int(float v) { return static_cast<int>(std::nearbyint(v)); }
inline int round_to_int(double v) { return static_cast<int>(std::nearbyint(v)); }
}  // namespace detail

/// cv::groupRectangles(rects, weights, group_threshold, eps) into `out` (cleared first, its
/// capacity kept), with the scratch memory of `work`: with group_threshold <= 0 every rectangle is
/// returned as it is, with 1 neighbour. With `scores` (empty, or one per rectangle, as the level
/// weights of cv::groupRectangles(rects, rejectLevels, levelWeights, ...) when all reject levels
/// are equal) each group also reports its members' largest score.
inline void group_rectangles(std::span<const rect<int>> rects, int group_threshold, double eps, std::span<const double> scores,
                             group_workspace& work, std::vector<grouped_rect>& out) {
    out.clear();
    const bool scored = !scores.empty();
    if (group_threshold <= 0 || rects.empty()) {
        for (std::size_t i = 0; i < rects.size(); ++i) out.push_back({rects[i], 1, scored ? scores[i] : 0.0});
        return;
    }
    const auto classes = static_cast<std::size_t>(partition_rects(rects, eps, work.label, work));
    const std::vector<int>& label = work.label;
    auto& sum = work.sum;
    auto& count = work.count;
    auto& best = work.best;
    sum.assign(classes, rect<int>{});
    count.assign(classes, 0);
    best.assign(classes, 0.0);
    for (std::size_t i = 0; i < rects.size(); ++i) {
        const auto k = static_cast<std::size_t>(label[i]);
        if (scored && (count[k] == 0 || scores[i] > best[k])) best[k] = scores[i];
        auto& s = sum[k];
        s.x += rects[i].x, s.y += rects[i].y, s.width += rects[i].width, s.height += rects[i].height;
        ++count[k];
    }
    // The average, with the float reciprocal and round-half-even of OpenCV's saturate_cast<int>.
    auto& avg = work.average;
    avg.resize(classes);
    for (std::size_t k = 0; k < classes; ++k) {
        const float s = 1.f / static_cast<float>(count[k]);
        const auto& r = sum[k];
        avg[k] = {detail::round_to_int(static_cast<float>(r.x) * s), detail::round_to_int(static_cast<float>(r.y) * s),
                  detail::round_to_int(static_cast<float>(r.width) * s), detail::round_to_int(static_cast<float>(r.height) * s)};
    }
    for (std::size_t i = 0; i < classes; ++i) {
        const rect<int>& r1 = avg[i];
        const int n1 = count[i];
        if (n1 <= group_threshold) continue;
        bool inside = false;
        // Drop a cluster lying inside a stronger one (small faces inside large faces).
        for (std::size_t j = 0; j < classes && !inside; ++j) {
            const int n2 = count[j];
            if (j == i || n2 <= group_threshold) continue;
            const rect<int>& r2 = avg[j];
            const int dx = detail::round_to_int(r2.width * eps), dy = detail::round_to_int(r2.height * eps);
            inside = r1.x >= r2.x - dx && r1.y >= r2.y - dy && r1.x + r1.width <= r2.x + r2.width + dx &&
                     r1.y + r1.height <= r2.y + r2.height + dy && (n2 > std::max(3, n1) || n1 < 3);
        }
        if (!inside) out.push_back({r1, n1, best[i]});
    }
}

/// cv::groupRectangles as above, returning the groups (a fresh workspace per call).
[[nodiscard]] inline std::vector<grouped_rect> group_rectangles(const std::vector<rect<int>>& rects, int group_threshold,
                                                               double eps = group_eps,
                                                               const std::vector<double>* scores = nullptr) {
    group_workspace work;
    std::vector<grouped_rect> out;
    group_rectangles(rects, group_threshold, eps, scores ? std::span<const double>(*scores) : std::span<const double>(), work, out);
    return out;
}

}  // namespace vigil::inline VIGIL_ABI
