// A boosted cascade of weak classifiers (Sect. 4.2.3, Fig. 4.17) in the data model of OpenCV's
// cv::CascadeClassifier: stages with thresholds, each a sum of decision trees (usually stumps)
// over Haar-like or LBP features. A cascade is a plain value; load it from OpenCV XML with
// vigil/haar/load.hpp. A cascade_view is the same tables without owning them: a view of a loaded
// cascade, or of the constexpr tables tools/cascade_to_header writes (a cascade in ROM).
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/geometry.hpp"
#include "vigil/haar/feature.hpp"

namespace vigil::inline VIGIL_ABI {

enum class feature_kind { haar, lbp };

/// A node of a decision tree. Haar trees compare the normalised feature value with `threshold`;
/// LBP trees test the feature's 8-bit code against the node's 256-bit category subset. The branch
/// taken is `left` when the value is below the threshold (or the code is in the subset), else
/// `right`; a branch > 0 is the index of the next node within the same tree, a branch <= 0 is the
/// leaf -branch of the tree (OpenCV's encoding).
struct tree_node {
    int feature = 0;
    float threshold = 0;
    int left = 0;
    int right = 0;
    friend constexpr bool operator==(const tree_node&, const tree_node&) = default;
};

/// A weak classifier (one tree): nodes [first_node, first_node + node_count) and leaves
/// [first_leaf, first_leaf + node_count + 1).
struct weak_tree {
    int first_node = 0;
    int node_count = 0;
    int first_leaf = 0;
    friend constexpr bool operator==(const weak_tree&, const weak_tree&) = default;
};

/// A stage: the trees [first_tree, first_tree + tree_count); a window passes when the sum of their
/// leaf values is >= threshold. `threshold` is stored as OpenCV uses it: the file's value as float
/// minus 1e-5f (the THRESHOLD_EPS of cv::CascadeClassifier).
struct cascade_stage {
    int first_tree = 0;
    int tree_count = 0;
    float threshold = 0;
    friend constexpr bool operator==(const cascade_stage&, const cascade_stage&) = default;
};

/// The value OpenCV subtracts from every stage threshold when loading a cascade.
inline constexpr float stage_threshold_epsilon = 1e-5f;

struct cascade_view;

struct cascade {
    feature_kind kind = feature_kind::haar;
    extent<int> window{};                  // the training window, the smallest detection
    int categories = 0;                    // LBP: 256 categories (subset_words = 8 per node)
    std::vector<cascade_stage> stages;
    std::vector<weak_tree> trees;
    std::vector<tree_node> nodes;
    std::vector<float> leaves;
    std::vector<std::int32_t> subsets;     // LBP: subset_words() ints per node, bit c of the set = code c
    std::vector<haar_feature> haar_features;
    std::vector<lbp_feature> lbp_features;

    /// The view of these tables (valid while the cascade lives unchanged): a cascade goes wherever
    /// a cascade_view does.
    operator cascade_view() const noexcept;  // NOLINT(google-explicit-constructor)
    // The queries of cascade_view, defined there once.
    [[nodiscard]] int subset_words() const noexcept;
    [[nodiscard]] bool empty() const noexcept;
    [[nodiscard]] int feature_count() const noexcept;
    [[nodiscard]] bool stump_based() const noexcept;
    friend bool operator==(const cascade&, const cascade&) = default;
};

/// A cascade that does not own its tables: spans over them, such as the `constexpr` arrays that
/// tools/cascade_to_header writes, so that a cascade can live in ROM and run without a heap.
/// detect, evaluate_window and validate take a view; a `cascade` converts to one. Copying a view
/// copies ten spans, never the tables.
struct cascade_view {
    feature_kind kind = feature_kind::haar;
    extent<int> window{};
    int categories = 0;
    std::span<const cascade_stage> stages;
    std::span<const weak_tree> trees;
    std::span<const tree_node> nodes;
    std::span<const float> leaves;
    std::span<const std::int32_t> subsets;
    std::span<const haar_feature> haar_features;
    std::span<const lbp_feature> lbp_features;

    [[nodiscard]] constexpr int subset_words() const noexcept { return (categories + 31) / 32; }
    [[nodiscard]] constexpr bool empty() const noexcept { return stages.empty(); }
    [[nodiscard]] constexpr int feature_count() const noexcept {
        return static_cast<int>(kind == feature_kind::haar ? haar_features.size() : lbp_features.size());
    }
    /// True when every tree is a single node (a stump), OpenCV's maxNodesPerTree == 1.
    [[nodiscard]] constexpr bool stump_based() const noexcept {
        for (const auto& t : trees)
            if (t.node_count != 1) return false;
        return !trees.empty();
    }
    /// The same values in every table (wherever the tables are).
    friend constexpr bool operator==(const cascade_view& a, const cascade_view& b) {
        // An empty table of a ROM cascade is a span over nullptr: never handed to std::equal,
        // whose memcmp must not see a null pointer (g++ -Wnonnull).
        const auto same = [](auto x, auto y) { return x.size() == y.size() && (x.empty() || std::ranges::equal(x, y)); };
        return a.kind == b.kind && a.window == b.window && a.categories == b.categories && same(a.stages, b.stages) &&
               same(a.trees, b.trees) && same(a.nodes, b.nodes) && same(a.leaves, b.leaves) &&
               same(a.subsets, b.subsets) && same(a.haar_features, b.haar_features) &&
               same(a.lbp_features, b.lbp_features);
    }
};

inline cascade::operator cascade_view() const noexcept {
    return {kind, window, categories, stages, trees, nodes, leaves, subsets, haar_features, lbp_features};
}
inline int cascade::subset_words() const noexcept { return cascade_view(*this).subset_words(); }
inline bool cascade::empty() const noexcept { return cascade_view(*this).empty(); }
inline int cascade::feature_count() const noexcept { return cascade_view(*this).feature_count(); }
inline bool cascade::stump_based() const noexcept { return cascade_view(*this).stump_based(); }

/// The error (prefixed with `source`) unless the cascade is consistent: a positive
/// window, at least one stage, every index in range, every tree with node_count + 1 leaves and
/// branches inside the tree that only go forward (so a tree walk ends), every feature rectangle
/// inside the window, finite numbers.
inline result<void> try_validate(const cascade_view& c, const std::string& source = "cascade") {
    const auto bad = [&](const std::string& what) { return error(source + ": " + what); };
    if (c.window.width <= 0 || c.window.height <= 0)
        return bad("window " + std::to_string(c.window.width) + "x" + std::to_string(c.window.height) + " is not positive");
    if (c.stages.empty()) return bad("no stages");
    if (c.kind == feature_kind::lbp && c.categories != 256)
        return bad("an LBP cascade needs 256 categories, got " + std::to_string(c.categories));
    if (c.kind == feature_kind::haar && c.categories != 0)
        return bad("a Haar cascade has ordered features, got " + std::to_string(c.categories) + " categories");
    const int features = c.feature_count();
    if (features == 0) return bad("no features");
    std::size_t next_tree = 0;
    for (std::size_t s = 0; s < c.stages.size(); ++s) {
        const auto& st = c.stages[s];
        if (st.tree_count <= 0 || st.first_tree != static_cast<int>(next_tree) ||
            static_cast<std::size_t>(st.first_tree) + static_cast<std::size_t>(st.tree_count) > c.trees.size())
            return bad("stage " + std::to_string(s) + " has an invalid tree range");
        if (!(st.threshold == st.threshold)) return bad("stage " + std::to_string(s) + " threshold is not a number");
        next_tree += static_cast<std::size_t>(st.tree_count);
    }
    if (next_tree != c.trees.size()) return bad("trees not covered by the stages");
    std::size_t next_node = 0, next_leaf = 0;
    for (std::size_t t = 0; t < c.trees.size(); ++t) {
        const auto& tr = c.trees[t];
        const std::string name = "tree " + std::to_string(t);
        if (tr.node_count <= 0 || tr.first_node != static_cast<int>(next_node) || tr.first_leaf != static_cast<int>(next_leaf))
            return bad(name + " has an invalid node or leaf range");
        next_node += static_cast<std::size_t>(tr.node_count);
        next_leaf += static_cast<std::size_t>(tr.node_count) + 1;
        if (next_node > c.nodes.size() || next_leaf > c.leaves.size()) return bad(name + " runs past the node or leaf table");
        for (int n = 0; n < tr.node_count; ++n) {
            const auto& node = c.nodes[static_cast<std::size_t>(tr.first_node + n)];
            if (node.feature < 0 || node.feature >= features)
                return bad(name + " node " + std::to_string(n) + ": feature index " + std::to_string(node.feature) +
                    " is out of range (the cascade has " + std::to_string(features) + " features)");
            for (const int branch : {node.left, node.right}) {
                if (branch > 0 && branch >= tr.node_count)
                    return bad(name + " node " + std::to_string(n) + ": branch to node " + std::to_string(branch) +
                        " outside the tree of " + std::to_string(tr.node_count) + " nodes");
                // Children come after their parent (as every trainer writes them): this is what
                // makes the walk in detect() end, a branch back to a node would loop forever.
                if (branch > 0 && branch <= n)
                    return bad(name + " node " + std::to_string(n) + ": branch back to node " + std::to_string(branch) +
                        " (children must follow their parent)");
                if (branch <= 0 && branch < -tr.node_count)  // not -branch: INT_MIN cannot be negated
                    return bad(name + " node " + std::to_string(n) + ": leaf " + std::to_string(-static_cast<long long>(branch)) +
                        " outside the tree");
            }
            if (!(node.threshold == node.threshold)) return bad(name + " node threshold is not a number");
        }
    }
    if (next_node != c.nodes.size() || next_leaf != c.leaves.size()) return bad("nodes or leaves not covered by the trees");
    if (c.kind == feature_kind::lbp && c.subsets.size() != c.nodes.size() * static_cast<std::size_t>(c.subset_words()))
        return bad("LBP subsets: expected " + std::to_string(c.subset_words()) + " words per node");
    const rect<int> win{0, 0, c.window.width, c.window.height};
    for (std::size_t f = 0; f < c.haar_features.size(); ++f) {
        const auto& hf = c.haar_features[f];
        const std::string name = "feature " + std::to_string(f);
        if (hf.count < 2 || hf.count > 3) return bad(name + " has " + std::to_string(hf.count) + " rectangles, expected 2 or 3");
        for (int i = 0; i < hf.count; ++i) {
            const auto& r = hf.rects[static_cast<std::size_t>(i)].box;
            const bool inside = hf.tilted ? (r.width >= 0 && r.height >= 0 && r.y >= 0 && r.x - r.height >= 0 &&
                                             r.x + r.width <= win.width && r.y + r.width + r.height <= win.height)
                                          : (r.width >= 0 && r.height >= 0 && win.contains(r));
            if (!inside)
                return bad(name + " rectangle " + std::to_string(i) + " [" + std::to_string(r.x) + " " + std::to_string(r.y) +
                    " " + std::to_string(r.width) + " " + std::to_string(r.height) + "] leaves the " +
                    std::to_string(win.width) + "x" + std::to_string(win.height) + " window");
        }
    }
    for (std::size_t f = 0; f < c.lbp_features.size(); ++f) {
        const auto& b = c.lbp_features[f].block;
        if (b.width <= 0 || b.height <= 0 || !win.contains(rect<int>{b.x, b.y, 3 * b.width, 3 * b.height}))
            return bad("LBP feature " + std::to_string(f) + " leaves the window");
    }
    return {};
}

/// Fails with try_validate's error unless the cascade is consistent.
inline void validate(const cascade_view& c, const std::string& source = "cascade") { try_validate(c, source).value(); }

/// An owning copy of the tables of `v`, validated first, or the error when inconsistent, for code
/// that wants a `cascade` value. detect and evaluate_window take the view itself: a compiled-in
/// cascade needs no copy and no heap (tools/cascade_to_header).
inline result<cascade> try_cascade_from_tables(const cascade_view& v) {
    if (auto ok = try_validate(v, "cascade_from_tables"); !ok) return ok.error();
    cascade c;
    c.kind = v.kind;
    c.window = v.window;
    c.categories = v.categories;
    c.stages.assign(v.stages.begin(), v.stages.end());
    c.trees.assign(v.trees.begin(), v.trees.end());
    c.nodes.assign(v.nodes.begin(), v.nodes.end());
    c.leaves.assign(v.leaves.begin(), v.leaves.end());
    c.subsets.assign(v.subsets.begin(), v.subsets.end());
    c.haar_features.assign(v.haar_features.begin(), v.haar_features.end());
    c.lbp_features.assign(v.lbp_features.begin(), v.lbp_features.end());
    return c;
}
/// try_cascade_from_tables's cascade; fails with its error.
inline cascade cascade_from_tables(const cascade_view& v) { return try_cascade_from_tables(v).value(); }

/// The same from the tables one by one (the form of the headers tools/cascade_to_header wrote
/// before it wrote a cascade_view; kept for them).
inline cascade cascade_from_tables(feature_kind kind, extent<int> window, int categories,
                                   std::span<const cascade_stage> stages, std::span<const weak_tree> trees,
                                   std::span<const tree_node> nodes, std::span<const float> leaves,
                                   std::span<const std::int32_t> subsets, std::span<const haar_feature> haar,
                                   std::span<const lbp_feature> lbp) {
    return cascade_from_tables(cascade_view{kind, window, categories, stages, trees, nodes, leaves, subsets, haar, lbp});
}

}  // namespace vigil::inline VIGIL_ABI
