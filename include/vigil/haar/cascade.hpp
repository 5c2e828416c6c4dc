// A boosted cascade of weak classifiers (Sect. 4.2.3, Fig. 4.17) in the data model of OpenCV's
// cv::CascadeClassifier: stages with thresholds, each a sum of decision trees (usually stumps)
// over Haar-like or LBP features. A cascade is a plain value; load it from OpenCV XML with
// vigil/haar/load.hpp or compile it in with tools/cascade_to_header.
#pragma once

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

    [[nodiscard]] int subset_words() const noexcept { return (categories + 31) / 32; }
    [[nodiscard]] bool empty() const noexcept { return stages.empty(); }
    [[nodiscard]] int feature_count() const noexcept {
        return static_cast<int>(kind == feature_kind::haar ? haar_features.size() : lbp_features.size());
    }
    /// True when every tree is a single node (a stump), OpenCV's maxNodesPerTree == 1.
    [[nodiscard]] bool stump_based() const noexcept {
        for (const auto& t : trees)
            if (t.node_count != 1) return false;
        return !trees.empty();
    }
    friend bool operator==(const cascade&, const cascade&) = default;
};

/// The error (prefixed with `source`) unless the cascade is consistent: a positive
/// window, at least one stage, every index in range, every tree with node_count + 1 leaves and
/// branches inside the tree that only go forward (so a tree walk ends), every feature rectangle
/// inside the window, finite numbers.
inline result<void> try_validate(const cascade& c, const std::string& source = "cascade") {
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
inline void validate(const cascade& c, const std::string& source = "cascade") { try_validate(c, source).value(); }

/// A cascade from constant tables, as tools/cascade_to_header writes them (a cascade compiled
/// into the program, no XML parser at run time). Validated; throws vigil::error when inconsistent.
inline cascade cascade_from_tables(feature_kind kind, extent<int> window, int categories,
                                   std::span<const cascade_stage> stages, std::span<const weak_tree> trees,
                                   std::span<const tree_node> nodes, std::span<const float> leaves,
                                   std::span<const std::int32_t> subsets, std::span<const haar_feature> haar,
                                   std::span<const lbp_feature> lbp) {
    cascade c;
    c.kind = kind;
    c.window = window;
    c.categories = categories;
    c.stages.assign(stages.begin(), stages.end());
    c.trees.assign(trees.begin(), trees.end());
    c.nodes.assign(nodes.begin(), nodes.end());
    c.leaves.assign(leaves.begin(), leaves.end());
    c.subsets.assign(subsets.begin(), subsets.end());
    c.haar_features.assign(haar.begin(), haar.end());
    c.lbp_features.assign(lbp.begin(), lbp.end());
    validate(c, "cascade_from_tables");
    return c;
}

}  // namespace vigil::inline VIGIL_ABI
