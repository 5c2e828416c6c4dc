// Multi-scale detection with a cascade (Sect. 4.2.3, 5.5.1, 7.3) with the semantics of
// cv::CascadeClassifier::detectMultiScale in OpenCV 4.6: the same image pyramid (scales
// multiplied in double, stored as float, each level resized with INTER_LINEAR_EXACT), the same
// step rule (2 pixels below scale 2, 1 from there, and a skipped position after a window rejected
// by the first stage), the same variance normalisation and float/double arithmetic, and
// cv::groupRectangles with eps 0.2. For the same parameters the result is the same set of
// rectangles as OpenCV's, computed deterministically, optionally on several std::threads.
//
// The book's parameters: the minimum search-window size (SWS) is `min_size`, the scale factor
// (SF) `scale_factor` and the minimum number of neighbours (MNN) `min_neighbors`.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/detail/simd.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/geometry.hpp"
#include "vigil/core/image_view.hpp"
#include "vigil/core/integral.hpp"
#include "vigil/core/pixel.hpp"
#include "vigil/core/resize.hpp"
#include "vigil/haar/cascade.hpp"
#include "vigil/haar/detail/scan_avx2.hpp"
#include "vigil/haar/detail/scan_portable.hpp"
#include "vigil/haar/feature.hpp"
#include "vigil/haar/group.hpp"

namespace vigil::inline VIGIL_ABI {

struct detect_params {
    double scale_factor = 1.1;    // SF: the window grows by this factor per pyramid level (> 1)
    int min_neighbors = 3;        // MNN: clusters need more than this many raw detections; <= 0 keeps all raw windows
    extent<int> min_size{};       // SWS: smallest object (window) size; 0 = the cascade's window
    extent<int> max_size{};       // largest object size; 0 = the image size
    std::optional<rect<int>> roi; // search only here (results in image coordinates, clipped to the ROI)
    int threads = 1;              // worker threads; 0 = std::thread::hardware_concurrency()
    bool simd = true;             // AVX2 row scanner where the CPU has it (same result; false for tests)
};

/// One detected object: its box, the number of raw windows grouped into it, and its score: the
/// last stage's sum, the largest over the grouped windows (what detectMultiScale3 reports as
/// levelWeights; every detection has passed all stages, its reject level is the stage count).
struct detection {
    rect<int> box;
    int neighbors = 0;
    double score = 0;
    friend constexpr bool operator==(const detection&, const detection&) = default;
};

/// The outcome of running the cascade on one window: whether all stages passed, the last stage
/// evaluated (the rejecting one, or the last stage when passed) and that stage's sum. A window
/// whose variance normalisation fails (flat or too dark) is rejected before stage 0 (`stage` -1).
struct window_result {
    bool passed = false;
    int stage = -1;
    double stage_sum = 0;
};

namespace detail::cascade_engine {
struct workspace;  // what a detector keeps between calls (defined with the engine below)
struct workspace_deleter {
    VIGIL_ENGINE void operator()(workspace* w) const noexcept;
};
}  // namespace detail::cascade_engine

/// A cascade with the memory its detection needs, for a stream of frames (a video loop): the
/// cascade compiled for the planes' row stride (compiled again only when a frame needs a larger
/// stride or plane), the pyramid levels, the scaled image, the integral planes, the raw windows and
/// the grouping scratch are kept between calls and grow only when a frame is larger than any
/// before, so that with `threads` 1 a loop over frames of one size allocates nothing after the
/// first (DESIGN.md, "No allocation per frame"). The results are those of the free function
/// `detect` and never depend on the calls before. With `threads` > 1 each call starts and joins
/// its worker threads (std::thread, which allocates); the planes of the workers are kept.
///
/// The detector views its cascade (a `cascade`, or a `cascade_view` of tables in ROM), which must
/// outlive it unchanged; one detector serves one caller at a time (one per stream or thread).
/// Copying a detector copies the view and starts with an empty workspace.
class detector {
public:
    explicit detector(const cascade_view& c) noexcept : cascade_(c) {}
    detector(cascade&&) = delete;  // a temporary cascade would not outlive the detector
    detector(const detector& other) noexcept : cascade_(other.cascade_) {}
    detector& operator=(const detector& other) noexcept {
        if (this != &other) cascade_ = other.cascade_, work_.reset();
        return *this;
    }
    detector(detector&&) noexcept = default;
    detector& operator=(detector&&) noexcept = default;
    ~detector() = default;

    /// Detects into `out` (cleared first, its capacity kept): what vigil::detect returns.
    VIGIL_ENGINE void detect(image_view<const gray8> image, const detect_params& params, std::vector<detection>& out);
    /// The same, returning a new list.
    [[nodiscard]] std::vector<detection> detect(image_view<const gray8> image, const detect_params& params = {}) {
        std::vector<detection> out;
        detect(image, params, out);
        return out;
    }
    [[nodiscard]] const cascade_view& source() const noexcept { return cascade_; }

private:
    cascade_view cascade_;
    std::unique_ptr<detail::cascade_engine::workspace, detail::cascade_engine::workspace_deleter> work_;
};

// The entry points (documented at their definitions): inline and defined below header-only; with
// VIGIL_SEPARATE_COMPILATION only declared here and compiled once (docs/building.md).
[[nodiscard]] VIGIL_ENGINE std::vector<detection> detect(const cascade_view& c, image_view<const gray8> image,
                                                         const detect_params& params = {});
[[nodiscard]] VIGIL_ENGINE window_result evaluate_window(const cascade_view& c, image_view<const gray8> image, point<int> at);

#if VIGIL_DEFINE_ENGINES

namespace detail::cascade_engine {

inline int round_float(float v) { return static_cast<int>(std::nearbyint(v)); }
inline int round_double(double v) { return static_cast<int>(std::nearbyint(v)); }

struct level {
    float factor = 1;
    extent<int> size{};     // the resized image
    extent<int> working{};  // window positions: x < working.width, y < working.height
    extent<int> window{};   // the window size in the original image
    int step = 2;
};

/// OpenCV 4.6's pyramid: factor multiplied in double, stored as float; window sizes rounded.
/// Into `levels` (cleared first, its capacity kept).
inline void pyramid(extent<int> win, extent<int> image, const detect_params& p, std::vector<level>& levels) {
    extent<int> max_size = p.max_size;
    if (max_size.width == 0 || max_size.height == 0) max_size = image;
    levels.clear();
    for (double factor = 1;; factor *= p.scale_factor) {
        const extent<int> w{round_double(win.width * factor), round_double(win.height * factor)};
        if (w.width > max_size.width || w.height > max_size.height || w.width > image.width || w.height > image.height) break;
        if (w.width < p.min_size.width || w.height < p.min_size.height) continue;
        level l;
        l.factor = static_cast<float>(factor);
        l.size = {round_float(static_cast<float>(image.width) / l.factor), round_float(static_cast<float>(image.height) / l.factor)};
        l.step = l.factor >= 2.f ? 1 : 2;
        l.working = {std::max(l.size.width + 1 - win.width, 0), std::max(l.size.height + 1 - win.height, 0)};
        l.window = {round_float(static_cast<float>(win.width) * l.factor), round_float(static_cast<float>(win.height) * l.factor)};
        levels.push_back(l);
        if (levels.size() > 100000) fail("detect: scale_factor too close to 1, more than 100000 pyramid levels");
    }
}

/// Resizes `v` to at least n elements; never shrinks it (so that a smaller level or frame neither
/// frees nor, growing back, zero-fills what the larger one used).
template <class T>
void grow(std::vector<T>& v, std::size_t n) {
    if (v.size() < n) v.resize(n);
}

// Integral planes of one pyramid level, all with the same row stride: the upright sum, the squared
// sum and, when needed, the tilted sum, uint32 (mod 2^32, like OpenCV's CV_32S planes; window
// differences taken mod 2^32 are exact), computed by the kernels of vigil/core/integral.hpp.
struct planes {
    std::vector<std::uint32_t> data;
    std::vector<std::uint32_t> split;  // data split by parity (SIMD scanner at step 2)
    std::vector<gray8> scaled;
    std::ptrdiff_t stride = 0, plane = 0;
    // The kernels' own scratch memory, kept with the planes (a detector's calls allocate nothing).
    detail::resize_exact_scratch resize;
    std::vector<std::int64_t> squares;
    std::array<std::vector<std::uint32_t>, 3> tilted_rows;
};

// A feature compiled for one row stride: the offsets of its rectangles' corners (top-left,
// top-right, bottom-left, bottom-right) from a window's top-left entry, and its weights.
struct rect_offsets {
    std::int32_t o[3][4]{};
    float w[3]{};
};
struct haar_stump {
    rect_offsets f;
    float threshold = 0;
    double left = 0, right = 0;
};
struct lbp_offsets {
    std::int32_t o[16]{};  // the 4x4 corners of the 3x3 blocks, row by row
};
struct lbp_stump {
    lbp_offsets f;
    std::uint32_t subset[8]{};
    double left = 0, right = 0;
};
// A node of a tree cascade with its feature inline; left and right as in tree_node (> 0: the next
// node of the tree, <= 0: minus the leaf).
struct haar_node {
    rect_offsets f;
    float threshold = 0;
    std::int32_t left = 0, right = 0;
};
struct lbp_node {
    lbp_offsets f;
    std::uint32_t subset[8]{};
    std::int32_t left = 0, right = 0;
};

/// What the scanners read, in one plane layout: the corners of the variance window (shrunk by one
/// pixel) in the sum and squared-sum planes, and every stump (stump cascades, one per tree) or
/// every node (tree cascades, in the cascade's node order) with its feature inline.
struct node_table {
    std::int32_t norm[4]{}, norm_sq[4]{};
    std::vector<haar_stump> haar;
    std::vector<lbp_stump> lbp;
    std::vector<haar_node> haar_nodes;
    std::vector<lbp_node> lbp_nodes;
};

/// The cascade with every feature turned into offsets for one row stride.
struct program {
    cascade_view source;
    std::ptrdiff_t stride = 0, plane = 0;
    bool tilted = false, stumps = false;
    double norm_area = 0;
    std::vector<rect_offsets> haar;  // per feature, for tree cascades
    std::vector<lbp_offsets> lbp;
    std::vector<double> stage_threshold;
    std::vector<double> leaves;  // the leaf values as the stage sums add them (tree cascades)
    // Whether the eight-lane scanners run this cascade: stumps, or trees whose branches all lead to
    // a later node of the tree (OpenCV's node order, which every cascade file has), so that one
    // pass over the nodes in order moves every lane from its root to its leaf.
    bool lanes = false;
    node_table plain;  // offsets into the planes
    // For the eight-lane scanners at step 2: the same offsets into the planes split by column parity
    // (even entries, then odd ones: `split_half` entries each), so that the windows x, x + 2, ...,
    // x + 14 read eight consecutive entries.
    node_table split;
    std::ptrdiff_t buffer = 0, split_half = 0;
};

/// The planes' entry count (with the SIMD slack), even.
inline std::ptrdiff_t buffer_size(const cascade_view& c, bool tilted, std::ptrdiff_t plane) {
    const std::ptrdiff_t n = c.kind == feature_kind::haar ? (tilted ? 3 : 2) : 1;
    return plane * n + 64;
}
inline std::int32_t split_offset(std::int32_t o, std::ptrdiff_t half) {
    return static_cast<std::int32_t>((o & 1) * half + (o >> 1));
}

inline program compile(const cascade_view& c, std::ptrdiff_t stride, std::ptrdiff_t plane) {
    program p;
    p.source = c;
    p.stride = stride;
    p.plane = plane;
    p.stumps = c.stump_based();
    const auto at = [&](int x, int y) { return static_cast<std::int32_t>(y * stride + x); };
    for (const auto& s : c.stages) p.stage_threshold.push_back(static_cast<double>(s.threshold));
    if (c.kind == feature_kind::haar) {
        const rect<int> n{1, 1, c.window.width - 2, c.window.height - 2};
        const std::int32_t norm[4] = {at(n.x, n.y), at(n.x + n.width, n.y), at(n.x, n.y + n.height),
                                      at(n.x + n.width, n.y + n.height)};
        for (int k = 0; k < 4; ++k) {
            p.plain.norm[k] = norm[k];
            p.plain.norm_sq[k] = static_cast<std::int32_t>(norm[k] + plane);
        }
        p.norm_area = static_cast<double>(n.width * n.height);
        for (const auto& f : c.haar_features) {
            p.tilted = p.tilted || f.tilted;
            rect_offsets r;
            for (int i = 0; i < f.count; ++i) {
                const auto& b = f.rects[static_cast<std::size_t>(i)].box;
                r.w[i] = f.rects[static_cast<std::size_t>(i)].weight;
                if (f.tilted) {
                    const auto t = static_cast<std::int32_t>(2 * plane);
                    r.o[i][0] = t + at(b.x, b.y), r.o[i][1] = t + at(b.x - b.height, b.y + b.height);
                    r.o[i][2] = t + at(b.x + b.width, b.y + b.width);
                    r.o[i][3] = t + at(b.x + b.width - b.height, b.y + b.width + b.height);
                } else {
                    r.o[i][0] = at(b.x, b.y), r.o[i][1] = at(b.x + b.width, b.y);
                    r.o[i][2] = at(b.x, b.y + b.height), r.o[i][3] = at(b.x + b.width, b.y + b.height);
                }
            }
            p.haar.push_back(r);
        }
        if (p.stumps)
            for (const weak_tree& t : c.trees) {
                const auto& node = c.nodes[static_cast<std::size_t>(t.first_node)];
                const auto leaf = static_cast<std::size_t>(t.first_leaf);
                p.plain.haar.push_back({p.haar[static_cast<std::size_t>(node.feature)], node.threshold,
                                        static_cast<double>(c.leaves[leaf]), static_cast<double>(c.leaves[leaf + 1])});
            }
        else
            for (const tree_node& n : c.nodes)
                p.plain.haar_nodes.push_back({p.haar[static_cast<std::size_t>(n.feature)], n.threshold, n.left, n.right});
    } else {
        for (const auto& f : c.lbp_features) {
            lbp_offsets r;
            for (int j = 0; j < 4; ++j)
                for (int i = 0; i < 4; ++i) r.o[j * 4 + i] = at(f.block.x + i * f.block.width, f.block.y + j * f.block.height);
            p.lbp.push_back(r);
        }
        // The node's subset, 8 words (256 codes; words past the cascade's subset_words stay 0).
        const auto words = static_cast<std::size_t>(c.subset_words()), used = std::min<std::size_t>(words, 8);
        const auto subset_of = [&c, words, used](std::size_t n, std::uint32_t* out) {
            for (std::size_t k = 0; k < used; ++k) out[k] = static_cast<std::uint32_t>(c.subsets[n * words + k]);
        };
        if (p.stumps)
            for (const weak_tree& t : c.trees) {
                const auto n = static_cast<std::size_t>(t.first_node);
                const auto leaf = static_cast<std::size_t>(t.first_leaf);
                lbp_stump s;
                s.f = p.lbp[static_cast<std::size_t>(c.nodes[n].feature)];
                subset_of(n, s.subset);
                s.left = static_cast<double>(c.leaves[leaf]);
                s.right = static_cast<double>(c.leaves[leaf + 1]);
                p.plain.lbp.push_back(s);
            }
        else
            for (std::size_t n = 0; n < c.nodes.size(); ++n) {
                lbp_node node;
                node.f = p.lbp[static_cast<std::size_t>(c.nodes[n].feature)];
                subset_of(n, node.subset);
                node.left = c.nodes[n].left;
                node.right = c.nodes[n].right;
                p.plain.lbp_nodes.push_back(node);
            }
    }
    for (const float v : c.leaves) p.leaves.push_back(static_cast<double>(v));
    p.lanes = true;
    for (const weak_tree& t : c.trees)
        for (int j = 0; j < t.node_count; ++j) {
            const tree_node& n = c.nodes[static_cast<std::size_t>(t.first_node + j)];
            for (const int branch : {n.left, n.right})
                if (branch > 0 ? (branch <= j || branch >= t.node_count) : -branch > t.node_count) p.lanes = false;
        }
    p.buffer = buffer_size(c, p.tilted, plane);
    p.split_half = p.buffer / 2;
    p.split = p.plain;
    const auto to_split = [&](std::int32_t& o) { o = split_offset(o, p.split_half); };
    for (auto& o : p.split.norm) to_split(o);
    for (auto& o : p.split.norm_sq) to_split(o);
    for (haar_stump& st : p.split.haar)
        for (auto& r : st.f.o)
            for (auto& o : r) to_split(o);
    for (lbp_stump& st : p.split.lbp)
        for (auto& o : st.f.o) to_split(o);
    for (haar_node& n : p.split.haar_nodes)
        for (auto& r : n.f.o)
            for (auto& o : r) to_split(o);
    for (lbp_node& n : p.split.lbp_nodes)
        for (auto& o : n.f.o) to_split(o);
    return p;
}

// ---- the arithmetic of one window, or of eight (detail/scan_avx2.hpp) ----------------------------
// Written once as templates over the lane type W: one_window below (plain numbers), or
// avx2::eight_windows (eight lanes of the same arithmetic). The feature values themselves are
// those of feature.hpp (haar_feature_value, lbp_feature_code).

/// One window: the one whose top-left integral entry is w.
struct one_window {
    const std::uint32_t* w;
    using floats = float;
    using doubles = double;
    using ints = int;
    [[nodiscard]] std::uint32_t entry(std::int32_t o) const noexcept { return w[o]; }
};
[[nodiscard]] constexpr std::int32_t to_signed(std::uint32_t v) noexcept { return static_cast<std::int32_t>(v); }
[[nodiscard]] constexpr double to_double(std::int32_t v) noexcept { return static_cast<double>(v); }
[[nodiscard]] constexpr double to_double(std::uint32_t v) noexcept { return static_cast<double>(v); }
[[nodiscard]] constexpr double to_double(float v) noexcept { return static_cast<double>(v); }
[[nodiscard]] constexpr float to_float(double v) noexcept { return static_cast<float>(v); }
[[nodiscard]] inline double root_of_at_least_one(double v) noexcept { return std::sqrt(std::max(v, 1.0)); }
[[nodiscard]] constexpr double select(bool set, double if_set, double otherwise) noexcept { return set ? if_set : otherwise; }
/// Whether the LBP code (0..255) is in the 256-bit set `subset`: bit code % 32 of word code / 32.
[[nodiscard]] constexpr bool in_subset(int code, const std::uint32_t* subset) noexcept {
    return (subset[code >> 5] & (1u << (code & 31))) != 0;
}

/// The sum over the rectangle whose corners lie at offsets o[0..3] from the window (Eq. 3.5), mod 2^32.
template <class W>
[[nodiscard, gnu::always_inline]] inline auto box_sum(const W& at, const std::int32_t* o) {
    return at.entry(o[0]) - at.entry(o[1]) - at.entry(o[2]) + at.entry(o[3]);
}

/// box(i) = the sum over rectangle i of a compiled Haar feature, as OpenCV's int.
template <class W>
struct haar_boxes {
    const W& at;
    const std::int32_t (*o)[4];
    [[nodiscard, gnu::always_inline]] auto operator()(int i) const { return to_signed(box_sum(at, o[i])); }
};

/// block(i, j) = the sum over block (i, j) of a compiled LBP feature (o: its 4x4 corners, row by
/// row; a corner shared by several blocks is one load once the compiler has merged them).
template <class W>
struct lbp_blocks {
    const W& at;
    const std::int32_t* o;
    [[nodiscard, gnu::always_inline]] auto operator()(int i, int j) const {
        const int k = 4 * j + i;
        return to_signed(at.entry(o[k]) - at.entry(o[k + 1]) - at.entry(o[k + 4]) + at.entry(o[k + 5]));
    }
};

/// cv::HaarEvaluator::setWindow's variance normalisation at the window(s) `at`: over the window
/// shrunk by one pixel (corners `norm` in the sum plane, `norm_sq` in the squared one),
/// nf = area * sqsum - sum^2 in double, each product rounded on its own; the features are scaled
/// by factor = (float)(1 / sqrt(nf)), and a window passes when nf > 0 and area * factor < 0.1
/// (OpenCV 4's test against flat windows). Returns the factor and whether each window passed.
/// nf is integer-valued (products of integers, rounded to doubles, which are integers from 2^53
/// on), so where it is positive it is >= 1 and the max(nf, 1) of root_of_at_least_one changes
/// nothing; where it is not, the window fails and the 1 only keeps the division defined.
template <class W>
[[nodiscard, gnu::always_inline]] inline auto variance_normalisation(const program& p, const W& at, const std::int32_t* norm,
                                                                     const std::int32_t* norm_sq) {
    const auto sum = to_double(to_signed(box_sum(at, norm)));
    const auto nf = unfused(p.norm_area * to_double(box_sum(at, norm_sq))) - unfused(sum * sum);
    const auto factor = to_float(1.0 / root_of_at_least_one(nf));
    return std::pair{factor, (nf > 0.0) & (p.norm_area * to_double(factor) < 0.1)};
}

/// The stage sum of the stumps [first, first + n) of a Haar cascade: each adds its left leaf when
/// the normalised feature value is below its threshold, else its right leaf, in double and in
/// file order as OpenCV adds them (the disassembly shows cvtss2sd/addsd).
template <class W>
[[nodiscard, gnu::always_inline]] inline auto haar_stump_sum(const haar_stump* st, int n, const W& at,
                                                             const typename W::floats& nf) {
    typename W::doubles t{};
    for (int i = 0; i < n; ++i, ++st)
        t = t + select(haar_feature_value(st->f.w, haar_boxes<W>{at, st->f.o}) * nf < st->threshold, st->left, st->right);
    return t;
}

/// The same for LBP stumps: the left leaf when the feature's code is in the stump's subset.
template <class W>
[[nodiscard, gnu::always_inline]] inline auto lbp_stump_sum(const lbp_stump* st, int n, const W& at) {
    typename W::doubles t{};
    for (int i = 0; i < n; ++i, ++st)
        t = t + select(in_subset(lbp_feature_code(lbp_blocks<W>{at, st->f.o}), st->subset), st->left, st->right);
    return t;
}

/// The sum of stage si of a stump cascade (its stumps are its trees, one each, in `table`).
template <class W>
[[nodiscard, gnu::always_inline]] inline auto stump_stage_sum(const program& p, const node_table& table, std::size_t si,
                                                              const W& at, const typename W::floats& nf) {
    const cascade_stage& stage = p.source.stages[si];
    const auto first = static_cast<std::size_t>(stage.first_tree);
    return p.source.kind == feature_kind::haar ? haar_stump_sum(table.haar.data() + first, stage.tree_count, at, nf)
                                               : lbp_stump_sum(table.lbp.data() + first, stage.tree_count, at);
}

/// A tree node's test at the window(s): left when the normalised Haar value is below the node's
/// threshold, or when the LBP code is in the node's subset.
template <class W>
[[nodiscard, gnu::always_inline]] inline auto goes_left(const haar_node& n, const W& at, const typename W::floats& nf) {
    return haar_feature_value(n.f.w, haar_boxes<W>{at, n.f.o}) * nf < n.threshold;
}
template <class W>
[[nodiscard, gnu::always_inline]] inline auto goes_left(const lbp_node& n, const W& at, const typename W::floats&) {
    return in_subset(lbp_feature_code(lbp_blocks<W>{at, n.f.o}), n.subset);
}

/// The sum of the trees [0, n) of `trees` for all lanes at once: each lane keeps the index of its
/// node in the tree, every node is visited once in order (branches lead to later nodes,
/// program::lanes) and evaluated when some lane is at it, the lanes there move to its left or
/// right branch; at the end each lane's index is minus its leaf, whose value is added to the
/// double sum as the one-window walk of run_trees adds it.
template <class W, class Node>
[[nodiscard, gnu::always_inline]] inline auto tree_sum(const Node* nodes, const weak_tree* trees, int n, const double* leaves,
                                                       const W& at, const typename W::floats& nf) {
    typename W::doubles t{};
    for (int k = 0; k < n; ++k) {
        const weak_tree& tree = trees[k];
        const Node* node = nodes + tree.first_node;
        typename W::ints index{};  // every lane at the root
        for (int j = 0; j < tree.node_count; ++j) {
            const auto here = index == j;
            if (none(here)) continue;
            index = select(here, select(goes_left(node[j], at, nf), node[j].left, node[j].right), index);
        }
        const double* leaf = leaves + tree.first_leaf;
        auto value = select(index == 0, leaf[0], leaf[1]);
        for (int j = 2; j <= tree.node_count; ++j) value = select(index == -j, leaf[j], value);
        t = t + value;
    }
    return t;
}

/// The sum of stage si of a tree cascade whose nodes are in `table`.
template <class W>
[[nodiscard, gnu::always_inline]] inline auto tree_stage_sum(const program& p, const node_table& table, std::size_t si,
                                                             const W& at, const typename W::floats& nf) {
    const cascade_stage& stage = p.source.stages[si];
    const weak_tree* trees = p.source.trees.data() + stage.first_tree;
    return p.source.kind == feature_kind::haar
               ? tree_sum(table.haar_nodes.data(), trees, stage.tree_count, p.leaves.data(), at, nf)
               : tree_sum(table.lbp_nodes.data(), trees, stage.tree_count, p.leaves.data(), at, nf);
}

/// The stage loop of Fig. 4.17 for a stump cascade at one window, stages [si, end): returns the
/// stage that rejects the window (its sum is below the stage threshold), or the stage count when
/// all pass; `sum` receives the last stage sum.
inline std::size_t run_stumps(const program& p, const one_window& at, float nf, std::size_t si, double& sum) {
    for (; si < p.source.stages.size(); ++si) {
        sum = stump_stage_sum(p, p.plain, si, at, nf);
        if (sum < p.stage_threshold[si]) return si;
    }
    return si;
}

/// The same for a tree cascade: each tree is walked from its root, going left when the node's
/// test holds (normalised value below the threshold; LBP code in the node's subset), and adds the
/// leaf it ends in.
inline std::size_t run_trees(const program& p, const one_window& at, float nf, std::size_t first_stage, double& sum) {
    const cascade_view& c = p.source;
    const auto words = static_cast<std::size_t>(c.subset_words());
    const auto* subsets = reinterpret_cast<const std::uint32_t*>(c.subsets.data());  // may alias: int32 and uint32
    const auto goes_left = [&](std::size_t ni) {
        const auto f = static_cast<std::size_t>(c.nodes[ni].feature);
        if (c.kind == feature_kind::haar)
            return haar_feature_value(p.haar[f].w, haar_boxes<one_window>{at, p.haar[f].o}) * nf < c.nodes[ni].threshold;
        return in_subset(lbp_feature_code(lbp_blocks<one_window>{at, p.lbp[f].o}), subsets + ni * words);
    };
    for (std::size_t s = first_stage; s < c.stages.size(); ++s) {
        double t = 0;
        const auto& stage = c.stages[s];
        for (int k = 0; k < stage.tree_count; ++k) {
            const auto& tree = c.trees[static_cast<std::size_t>(stage.first_tree + k)];
            int idx = 0;
            do {
                const auto ni = static_cast<std::size_t>(tree.first_node + idx);
                idx = goes_left(ni) ? c.nodes[ni].left : c.nodes[ni].right;
            } while (idx > 0);
            t += static_cast<double>(c.leaves[static_cast<std::size_t>(tree.first_leaf - idx)]);
        }
        sum = t;
        if (t < p.stage_threshold[s]) return s;
    }
    return c.stages.size();
}

/// Runs the cascade at the window whose top-left integral entry is `w`. Returns OpenCV's runAt
/// code: 1 passed, -k rejected at stage k (0 for stage 0), -1 also for a failed variance test
/// (`variance_failed` tells the two apart); `sum` receives the last stage sum.
inline int run(const program& p, const std::uint32_t* w, double& sum, bool& variance_failed) {
    const one_window at{w};
    variance_failed = false;
    float nf = 1.f;
    if (p.source.kind == feature_kind::haar) {
        const auto [factor, passed] = variance_normalisation(p, at, p.plain.norm, p.plain.norm_sq);
        if (!passed) {
            variance_failed = true;
            return -1;
        }
        nf = factor;
    }
    const std::size_t stage = p.stumps ? run_stumps(p, at, nf, 0, sum) : run_trees(p, at, nf, 0, sum);
    return stage == p.source.stages.size() ? 1 : -static_cast<int>(stage);
}

/// Resizes `image` to the level and fills the integral planes (stride p.stride) with the kernels
/// of vigil/core/integral.hpp; with `split`, also the planes split by column parity.
inline void prepare(const program& p, image_view<const gray8> image, const level& l, planes& buf, bool split = false) {
    const int w = l.size.width, h = l.size.height;
    grow(buf.scaled, static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    const image_view<gray8> scaled(buf.scaled.data(), w, h);
    detail::resize_linear_exact(image, scaled, detail::resize_kernel::automatic, buf.resize);
    buf.stride = p.stride;
    buf.plane = p.plane;
    // 64 entries of slack: the SIMD scanner loads up to 15 entries past the last window's corner.
    grow(buf.data, static_cast<std::size_t>(p.buffer));
    const auto plane = [&](std::ptrdiff_t k) {  // sum 0, squared sum 1, tilted sum 2
        return image_view<std::uint32_t>(buf.data.data() + k * p.plane, w + 1, h + 1, element_stride(p.stride));
    };
    const image_view<const gray8> source = scaled;
    if (p.source.kind == feature_kind::haar)
        detail::integral_sum_sqsum(source, plane(0), plane(1), detail::simd_path::automatic, &buf.squares);
    else integral(source, plane(0));
    if (p.tilted) detail::tilted_integral(source, plane(2), detail::simd_path::automatic, &buf.tilted_rows);
    if (split) {
        grow(buf.split, static_cast<std::size_t>(p.buffer));
        // Only the rows this level uses, plus the scanner's slack, in every plane.
        const std::ptrdiff_t half = p.split_half, s = p.stride;
        const std::ptrdiff_t used = (h + 1) * s + 64;
        const std::ptrdiff_t count = p.source.kind == feature_kind::haar ? (p.tilted ? 3 : 2) : 1;
        for (std::ptrdiff_t k = 0; k < count; ++k) {
            const std::ptrdiff_t from = k * p.plane / 2, to = std::min(half, (k * p.plane + used) / 2 + 1);
            for (std::ptrdiff_t i = from; i < to; ++i) {
                buf.split[static_cast<std::size_t>(i)] = buf.data[static_cast<std::size_t>(2 * i)];
                buf.split[static_cast<std::size_t>(half + i)] = buf.data[static_cast<std::size_t>(2 * i + 1)];
            }
        }
    }
}

struct raw_list {
    std::vector<rect<int>> boxes;
    std::vector<double> scores;
};

/// Appends the window at (x, y) of level l (in image coordinates) with its last stage sum.
inline void accept(raw_list& out, const level& l, int x, int y, double sum) {
    out.boxes.push_back({round_float(static_cast<float>(x) * l.factor), round_float(static_cast<float>(y) * l.factor),
                         l.window.width, l.window.height});
    out.scores.push_back(sum);
}

/// Scans rows [y0, y1) of a prepared level and appends the accepted windows, in OpenCV's order.
inline void scan(const program& p, const planes& buf, const level& l, int y0, int y1, raw_list& out) {
    const std::uint32_t* base = buf.data.data();
    double sum = 0;
    bool flat = false;
    for (int y = y0; y < y1; y += l.step) {
        const std::uint32_t* row = base + y * p.stride;
        for (int x = 0; x < l.working.width; x += l.step) {
            const int result = run(p, row + x, sum, flat);
            if (result > 0) accept(out, l, x, y, sum);
            if (result == 0) x += l.step;
        }
    }
}

/// The stage sum of stage si for the lanes `at`, stump or tree cascade.
template <class W>
[[nodiscard, gnu::always_inline]] inline auto stage_sum(const program& p, const node_table& table, std::size_t si, const W& at,
                                                        const typename W::floats& nf) {
    if (p.stumps) return stump_stage_sum(p, table, si, at, nf);
    return tree_stage_sum(p, table, si, at, nf);
}

/// The stages [si, end) at one window, stump or tree cascade (run_stumps, run_trees).
inline std::size_t run_from(const program& p, const one_window& at, float nf, std::size_t si, double& sum) {
    return p.stumps ? run_stumps(p, at, nf, si, sum) : run_trees(p, at, nf, si, sum);
}

/// scan() for eight positions per step, on the lanes W (avx2::eight_windows,
/// portable::eight_windows): the same templates as the one-window path, lane by lane. OpenCV's
/// skip rule (the position after a window rejected by the first stage is not evaluated) is
/// resolved lane by lane after stage 0; later stages run while any lane lives, the last lane on
/// its own through the one-window path (same arithmetic, less work). always_inline: expanded
/// inside the scanner that carries W's target (scan_avx2) before W's operations are inlined.
template <class W>
[[gnu::always_inline]] inline void scan_lanes(const program& p, const planes& buf, const level& l, raw_list& out) {
    const int step = l.step, width = l.working.width;
    const std::size_t stages = p.source.stages.size();
    const bool split = step == 2;
    const node_table& table = split ? p.split : p.plain;
    const std::uint32_t* base = split ? buf.split.data() : buf.data.data();
    double final_sum[8];
    float factors[8];
    for (int y = 0; y < l.working.height; y += step) {
        int x = 0;
        while (x < width) {
            const std::ptrdiff_t entry = y * p.stride + x;  // even when split (x and the stride are)
            const W at{base + (split ? entry / 2 : entry)};
            const int count = std::min(8, (width - x + step - 1) / step);
            const unsigned valid = (1u << count) - 1u;
            typename W::floats nf = W::floats_of(1.f);
            unsigned var_ok = valid;
            if (p.source.kind == feature_kind::haar) {
                const auto [factor, passed] = variance_normalisation(p, at, table.norm, table.norm_sq);
                nf = factor;
                var_ok = valid & passed;
            }
            auto t = stage_sum(p, table, 0, at, nf);
            const unsigned rejected0 = t < p.stage_threshold[0];
            // OpenCV's order: a window rejected by stage 0 makes the next position skipped.
            unsigned alive = 0;
            bool evaluate = true;
            for (int k = 0; k < count; ++k) {
                if (!evaluate) {
                    evaluate = true;
                    continue;
                }
                const unsigned bitk = 1u << k;
                if (!(var_ok & bitk)) evaluate = true;        // variance test failed: result -1
                else if (rejected0 & bitk) evaluate = false;  // result 0: skip the next position
                else alive |= bitk;
            }
            for (std::size_t si = 1; si < stages && alive; ++si) {
                if (__builtin_popcount(alive) <= 1) {
                    store(nf, factors);
                    for (int k = 0; k < count; ++k)
                        if (alive & (1u << k)) {
                            const one_window one{buf.data.data() + y * p.stride + x + k * step};
                            if (run_from(p, one, factors[k], si, final_sum[k]) < stages) alive &= ~(1u << k);
                        }
                    break;
                }
                t = stage_sum(p, table, si, at, nf);
                alive &= ~(t < p.stage_threshold[si]);
                if (si + 1 == stages) store(t, final_sum);
            }
            if (stages == 1) store(t, final_sum);
            for (int k = 0; alive && k < count; ++k)
                if (alive & (1u << k)) accept(out, l, x + k * step, y, final_sum[k]);
            x += count * step + (evaluate ? 0 : step);
        }
    }
}

#if VIGIL_SIMD_X86
/// The eight-lane scanner on AVX2 (detail/scan_avx2.hpp).
[[VIGIL_TARGET_AVX2]] inline void scan_avx2(const program& p, const planes& buf, const level& l, raw_list& out) {
    scan_lanes<avx2::eight_windows>(p, buf, l, out);
}
#endif
#if VIGIL_PORTABLE_LANES
/// The eight-lane scanner in the baseline instruction set (detail/scan_portable.hpp).
inline void scan_portable(const program& p, const planes& buf, const level& l, raw_list& out) {
    scan_lanes<portable::eight_windows>(p, buf, l, out);
}
#endif

/// Which scanner runs: eight lanes on AVX2, eight lanes in portable vector code, or one window
/// at a time (trees whose nodes are not in OpenCV's order; compilers without vector extensions).
enum class scan_path { one_window, portable, avx2 };

/// The scanner for a program: AVX2 where asked (`simd`) and the CPU has it, else the portable lanes.
inline scan_path choose_path(const program& p, bool simd) {
    if (!p.lanes) return scan_path::one_window;
    if (simd && cpu_has_avx2()) return scan_path::avx2;
    return VIGIL_PORTABLE_LANES ? scan_path::portable : scan_path::one_window;
}

/// Scans a prepared level with the chosen scanner.
inline void scan_rows(const program& p, const planes& buf, const level& l, raw_list& out, scan_path path) {
#if VIGIL_SIMD_X86
    if (path == scan_path::avx2) return scan_avx2(p, buf, l, out);
#endif
#if VIGIL_PORTABLE_LANES
    if (path == scan_path::portable) return scan_portable(p, buf, l, out);
#endif
    (void)path;
    scan(p, buf, l, 0, l.working.height, out);
}

inline image_view<const gray8> checked_input(const cascade_view& c, image_view<const gray8> image, const detect_params& p) {
    if (c.empty()) fail("detect: the cascade is empty");
    require_non_empty(image, "detect");
    if (!(p.scale_factor > 1.0)) fail("detect: scale_factor must be > 1, got " + std::to_string(p.scale_factor));
    if (p.threads < 0) fail("detect: threads must be >= 0");
    if (p.min_size.width < 0 || p.min_size.height < 0 || p.max_size.width < 0 || p.max_size.height < 0)
        fail("detect: negative min_size or max_size");
    if (p.roi) {
        require_inside(*p.roi, image.bounds(), "detect: roi");
        if (p.roi->empty()) fail("detect: the roi is empty");
        return sub(image, *p.roi);
    }
    return image;
}

/// What a vigil::detector keeps between calls. Every buffer only grows; none of its contents
/// carries over into a result (each level's planes and lists are written before they are read).
struct workspace {
    program prog;
    bool compiled = false;
    std::vector<level> levels;
    planes buf;                         // one thread
    std::vector<planes> worker_planes;  // threads > 1: one set per worker
    std::vector<raw_list> found;        // threads > 1: one list per level
    std::vector<std::size_t> order;
    raw_list raw;
    group_workspace group;
    std::vector<grouped_rect> grouped;
};

VIGIL_ENGINE void workspace_deleter::operator()(workspace* w) const noexcept { delete w; }

/// All raw windows (before grouping) into w.raw, in OpenCV's single-threaded order: level by
/// level, row by row.
inline void raw_windows(workspace& w, const cascade_view& c, image_view<const gray8> image, const detect_params& params) {
    pyramid(c.window, image.size(), params, w.levels);
    w.raw.boxes.clear();
    w.raw.scores.clear();
    if (w.levels.empty()) return;
    // The planes' layout: a row stride (even, for the split planes) and a plane size that fit the
    // largest level; kept while the frames fit in it, so that the cascade is compiled again only
    // when a frame is larger than any before (or a new cascade).
    const std::ptrdiff_t stride = (w.levels.front().size.width + 2) & ~std::ptrdiff_t{1};
    const std::ptrdiff_t plane = stride * (w.levels.front().size.height + 1);
    if (!w.compiled || stride > w.prog.stride || plane > w.prog.plane) {
        const std::ptrdiff_t s = w.compiled ? std::max(stride, w.prog.stride) : stride;
        const std::ptrdiff_t rows = w.compiled ? std::max(plane / stride, w.prog.plane / w.prog.stride) : plane / stride;
        w.prog = compile(c, s, s * rows);
        w.compiled = true;
    }
    const program& prog = w.prog;
    const scan_path path = choose_path(prog, params.simd);
    const bool lanes = path != scan_path::one_window;
    const int threads = params.threads == 0 ? static_cast<int>(std::max(1u, std::thread::hardware_concurrency())) : params.threads;
    if (threads <= 1) {
        for (const auto& l : w.levels) {
            prepare(prog, image, l, w.buf, lanes && l.step == 2);
            scan_rows(prog, w.buf, l, w.raw, path);
        }
        return;
    }
    // Parallel: one task per level (resize, integrals, scan), the costliest levels first; each
    // worker keeps one set of planes and each level writes its own list, joined in level order,
    // so the result is the single-threaded one.
    const std::vector<level>& levels = w.levels;
    w.order.resize(levels.size());
    for (std::size_t i = 0; i < w.order.size(); ++i) w.order[i] = i;
    // Four times the windows plus the pixels, in integers (no floating point, nothing to contract).
    const auto cost = [&levels](std::size_t i) {
        const auto& l = levels[i];
        const auto windows = std::int64_t{4} * l.working.width * l.working.height / (l.step * l.step);
        return windows + std::int64_t{l.size.width} * l.size.height;
    };
    std::stable_sort(w.order.begin(), w.order.end(), [&cost](std::size_t a, std::size_t b) { return cost(a) > cost(b); });
    grow(w.found, levels.size());
    for (std::size_t i = 0; i < levels.size(); ++i) w.found[i].boxes.clear(), w.found[i].scores.clear();
    const int n = std::min<int>(threads, static_cast<int>(levels.size()));
    grow(w.worker_planes, static_cast<std::size_t>(n));
    std::atomic<std::size_t> next{0};
    const auto worker = [&w, &levels, &prog, &next, image, path, lanes](std::size_t id) {
        planes& buf = w.worker_planes[id];
        for (std::size_t t = next++; t < w.order.size(); t = next++) {
            const level& l = levels[w.order[t]];
            prepare(prog, image, l, buf, lanes && l.step == 2);
            scan_rows(prog, buf, l, w.found[w.order[t]], path);
        }
    };
    std::vector<std::thread> pool;
    for (int i = 1; i < n; ++i) pool.emplace_back(worker, static_cast<std::size_t>(i));
    worker(0);
    for (auto& th : pool) th.join();
    for (std::size_t i = 0; i < levels.size(); ++i) {
        const raw_list& f = w.found[i];
        w.raw.boxes.insert(w.raw.boxes.end(), f.boxes.begin(), f.boxes.end());
        w.raw.scores.insert(w.raw.scores.end(), f.scores.begin(), f.scores.end());
    }
}

}  // namespace detail::cascade_engine

/// Detects objects like cv::CascadeClassifier::detectMultiScale, keeping its memory for the next
/// call (see the class). Throws what vigil::detect throws; `out` is then empty.
VIGIL_ENGINE void detector::detect(image_view<const gray8> image, const detect_params& params, std::vector<detection>& out) {
    using namespace detail::cascade_engine;
    out.clear();
    const image_view<const gray8> view = checked_input(cascade_, image, params);
    if (!work_) work_.reset(new workspace);
    workspace& w = *work_;
    raw_windows(w, cascade_, view, params);
    group_rectangles(w.raw.boxes, params.min_neighbors, group_eps, w.raw.scores, w.group, w.grouped);
    const rect<int> bounds = view.bounds();
    const point<int> origin = params.roi ? point<int>{params.roi->x, params.roi->y} : point<int>{};
    for (const auto& g : w.grouped) {
        const rect<int> r = intersection(g.box, bounds);  // cv::CascadeClassifier's clipObjects
        if (r.area() > 0) out.push_back({{r.x + origin.x, r.y + origin.y, r.width, r.height}, g.neighbors, g.score});
    }
}

/// Detects objects like cv::CascadeClassifier::detectMultiScale(image, objects, numDetections,
/// scale_factor, min_neighbors, 0, min_size, max_size) in OpenCV 4.6 and returns them with their
/// neighbour counts and the scores of detectMultiScale3 (outputRejectLevels = true), clipped to
/// the image (or ROI). A window larger than the image (or max_size
/// smaller than the cascade window) gives an empty result. Throws vigil::error for an empty image
/// or cascade, scale_factor <= 1, negative sizes or threads, or an ROI outside the image.
/// const and stateless: safe to call from many threads on one cascade. Takes a loaded `cascade`
/// or a cascade_view (a compiled-in cascade, tools/cascade_to_header) alike. Each call allocates
/// its buffers anew; a program that detects frame after frame keeps a vigil::detector instead.
VIGIL_ENGINE std::vector<detection> detect(const cascade_view& c, image_view<const gray8> image, const detect_params& params) {
    detector once(c);
    return once.detect(image, params);
}

/// The cascade at one window position of `image` at scale 1 (ROC curves, Sect. 5.5): computes
/// the integral of the window's neighbourhood and evaluates every stage up to the rejecting one.
/// Throws vigil::error when the window does not fit inside the image.
VIGIL_ENGINE window_result evaluate_window(const cascade_view& c, image_view<const gray8> image, point<int> at) {
    if (c.empty()) fail("evaluate_window: the cascade is empty");
    const rect<int> win{at.x, at.y, c.window.width, c.window.height};
    require_inside(win, image.bounds(), "evaluate_window");
    const image_view<const gray8> part = sub(image, win);
    using namespace detail::cascade_engine;
    const std::ptrdiff_t stride = part.width() + 1, plane = stride * (part.height() + 1);
    const program prog = compile(c, stride, plane);
    planes buf;
    level l;
    l.size = part.size();
    prepare(prog, part, l, buf);
    double sum = 0;
    bool flat = false;
    const int r = run(prog, buf.data.data(), sum, flat);
    if (flat) return {false, -1, 0};
    if (r > 0) return {true, static_cast<int>(c.stages.size()) - 1, sum};
    return {false, -r, sum};
}

#endif  // VIGIL_DEFINE_ENGINES

}  // namespace vigil::inline VIGIL_ABI
