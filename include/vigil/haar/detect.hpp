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
#include <atomic>
#include <cmath>
#include <cstdint>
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
inline std::vector<level> pyramid(extent<int> win, extent<int> image, const detect_params& p) {
    extent<int> max_size = p.max_size;
    if (max_size.width == 0 || max_size.height == 0) max_size = image;
    std::vector<level> levels;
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
    return levels;
}

// Integral planes of one pyramid level, all with the same row stride: the upright sum, the squared
// sum and, when needed, the tilted sum, uint32 (mod 2^32, like OpenCV's CV_32S planes; window
// differences taken mod 2^32 are exact), computed by the kernels of vigil/core/integral.hpp.
struct planes {
    std::vector<std::uint32_t> data;
    std::vector<std::uint32_t> split;  // data split by parity (SIMD scanner at step 2)
    std::vector<gray8> scaled;
    std::ptrdiff_t stride = 0, plane = 0;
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

/// What the stump scanners read, in one plane layout: the corners of the variance window (shrunk
/// by one pixel) in the sum and squared-sum planes, and every stump with its feature inline.
struct stump_table {
    std::int32_t norm[4]{}, norm_sq[4]{};
    std::vector<haar_stump> haar;
    std::vector<lbp_stump> lbp;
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
    stump_table plain;  // offsets into the planes
    // For the SIMD scanner at step 2: the same offsets into the planes split by column parity
    // (even entries, then odd ones: `split_half` entries each), so that the windows x, x + 2, ...,
    // x + 14 read eight consecutive entries.
    stump_table split;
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
    } else {
        for (const auto& f : c.lbp_features) {
            lbp_offsets r;
            for (int j = 0; j < 4; ++j)
                for (int i = 0; i < 4; ++i) r.o[j * 4 + i] = at(f.block.x + i * f.block.width, f.block.y + j * f.block.height);
            p.lbp.push_back(r);
        }
        if (p.stumps)
            for (const weak_tree& t : c.trees) {
                const auto n = static_cast<std::size_t>(t.first_node);
                const auto leaf = static_cast<std::size_t>(t.first_leaf);
                lbp_stump s;
                s.f = p.lbp[static_cast<std::size_t>(c.nodes[n].feature)];
                for (std::size_t k = 0; k < 8; ++k) s.subset[k] = static_cast<std::uint32_t>(c.subsets[n * 8 + k]);
                s.left = static_cast<double>(c.leaves[leaf]);
                s.right = static_cast<double>(c.leaves[leaf + 1]);
                p.plain.lbp.push_back(s);
            }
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

/// The sum of stage si of a stump cascade, its stumps from `first` in `table` (advanced past them).
template <class W>
[[nodiscard, gnu::always_inline]] inline auto stump_stage_sum(const program& p, const stump_table& table, std::size_t si,
                                                              std::size_t& first, const W& at,
                                                              const typename W::floats& nf) {
    const int n = p.source.stages[si].tree_count;
    const auto t = p.source.kind == feature_kind::haar ? haar_stump_sum(table.haar.data() + first, n, at, nf)
                                                       : lbp_stump_sum(table.lbp.data() + first, n, at);
    first += static_cast<std::size_t>(n);
    return t;
}

/// The stage loop of Fig. 4.17 for a stump cascade at one window, stages [si, end) with their
/// stumps from `first`: returns the stage that rejects the window (its sum is below the stage
/// threshold), or the stage count when all pass; `sum` receives the last stage sum.
inline std::size_t run_stumps(const program& p, const one_window& at, float nf, std::size_t si, std::size_t first,
                              double& sum) {
    for (; si < p.source.stages.size(); ++si) {
        sum = stump_stage_sum(p, p.plain, si, first, at, nf);
        if (sum < p.stage_threshold[si]) return si;
    }
    return si;
}

/// The same for a tree cascade: each tree is walked from its root, going left when the node's
/// test holds (normalised value below the threshold; LBP code in the node's subset), and adds the
/// leaf it ends in.
inline std::size_t run_trees(const program& p, const one_window& at, float nf, double& sum) {
    const cascade_view& c = p.source;
    const auto words = static_cast<std::size_t>(c.subset_words());
    const auto* subsets = reinterpret_cast<const std::uint32_t*>(c.subsets.data());  // may alias: int32 and uint32
    const auto goes_left = [&](std::size_t ni) {
        const auto f = static_cast<std::size_t>(c.nodes[ni].feature);
        if (c.kind == feature_kind::haar)
            return haar_feature_value(p.haar[f].w, haar_boxes<one_window>{at, p.haar[f].o}) * nf < c.nodes[ni].threshold;
        return in_subset(lbp_feature_code(lbp_blocks<one_window>{at, p.lbp[f].o}), subsets + ni * words);
    };
    for (std::size_t s = 0; s < c.stages.size(); ++s) {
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
    const std::size_t stage = p.stumps ? run_stumps(p, at, nf, 0, 0, sum) : run_trees(p, at, nf, sum);
    return stage == p.source.stages.size() ? 1 : -static_cast<int>(stage);
}

/// Resizes `image` to the level and fills the integral planes (stride p.stride) with the kernels
/// of vigil/core/integral.hpp; with `split`, also the planes split by column parity.
inline void prepare(const program& p, image_view<const gray8> image, const level& l, planes& buf, bool split = false) {
    const int w = l.size.width, h = l.size.height;
    buf.scaled.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    const image_view<gray8> scaled(buf.scaled.data(), w, h);
    resize_linear_exact(image, scaled);
    buf.stride = p.stride;
    buf.plane = p.plane;
    // 64 entries of slack: the SIMD scanner loads up to 15 entries past the last window's corner.
    buf.data.resize(static_cast<std::size_t>(p.buffer));
    const auto plane = [&](std::ptrdiff_t k) {  // sum 0, squared sum 1, tilted sum 2
        return image_view<std::uint32_t>(buf.data.data() + k * p.plane, w + 1, h + 1, element_stride(p.stride));
    };
    const image_view<const gray8> source = scaled;
    if (p.source.kind == feature_kind::haar) integral(source, plane(0), plane(1));
    else integral(source, plane(0));
    if (p.tilted) tilted_integral(source, plane(2));
    if (split) {
        buf.split.resize(static_cast<std::size_t>(p.buffer));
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

#if VIGIL_SIMD_X86
/// scan() for stump cascades, eight positions per step: the same templates over the eight lanes
/// of detail/scan_avx2.hpp. OpenCV's skip rule (the position after a window rejected by stage 0
/// is not evaluated) is resolved lane by lane after stage 0; later stages run while any lane
/// lives, the last one or few lanes one by one (same arithmetic, less work).
[[VIGIL_TARGET_AVX2]] inline void scan_avx2(const program& p, const planes& buf, const level& l, int y0, int y1, raw_list& out) {
    using namespace avx2;
    const int step = l.step, width = l.working.width;
    const std::size_t stages = p.source.stages.size();
    const bool split = step == 2;
    const stump_table& table = split ? p.split : p.plain;
    const std::uint32_t* base = split ? buf.split.data() : buf.data.data();
    double final_sum[8];
    float factors[8];
    for (int y = y0; y < y1; y += step) {
        int x = 0;
        while (x < width) {
            const std::ptrdiff_t entry = y * p.stride + x;  // even when split (x and the stride are)
            const eight_windows at{base + (split ? entry / 2 : entry)};
            const int count = std::min(8, (width - x + step - 1) / step);
            const unsigned valid = (1u << count) - 1u;
            f32x8 nf{_mm256_set1_ps(1.f)};
            unsigned var_ok = valid;
            if (p.source.kind == feature_kind::haar) {
                const auto [factor, passed] = variance_normalisation(p, at, table.norm, table.norm_sq);
                nf = factor;
                var_ok = valid & passed;
            }
            std::size_t first = 0;
            f64x8 t = stump_stage_sum(p, table, 0, first, at, nf);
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
                            if (run_stumps(p, one, factors[k], si, first, final_sum[k]) < stages) alive &= ~(1u << k);
                        }
                    break;
                }
                t = stump_stage_sum(p, table, si, first, at, nf);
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
#endif

/// The scanner for this level: the AVX2 one when `avx2` (a stump cascade on a CPU with AVX2).
inline void scan_rows(const program& p, const planes& buf, const level& l, raw_list& out, bool avx2) {
#if VIGIL_SIMD_X86
    if (avx2) return scan_avx2(p, buf, l, 0, l.working.height, out);
#endif
    (void)avx2;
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

/// All raw windows (before grouping) in OpenCV's single-threaded order: level by level, row by row.
inline raw_list raw_windows(const cascade_view& c, image_view<const gray8> image, const detect_params& params) {
    const std::vector<level> levels = pyramid(c.window, image.size(), params);
    raw_list out;
    if (levels.empty()) return out;
    const std::ptrdiff_t stride = (levels.front().size.width + 2) & ~std::ptrdiff_t{1};  // even (split planes)
    const std::ptrdiff_t plane = stride * (levels.front().size.height + 1);
    const program prog = compile(c, stride, plane);
    // The CPU is asked once per call: the AVX2 scanner runs stump cascades where the CPU has AVX2,
    // at step 2 from planes split by column parity.
    const bool avx2 = params.simd && prog.stumps && cpu_has_avx2();
    int threads = params.threads == 0 ? static_cast<int>(std::max(1u, std::thread::hardware_concurrency())) : params.threads;
    if (threads <= 1) {
        planes buf;
        for (const auto& l : levels) {
            prepare(prog, image, l, buf, avx2 && l.step == 2);
            scan_rows(prog, buf, l, out, avx2);
        }
        return out;
    }
    // Parallel: one task per level (resize, integrals, scan), the costliest levels first; each
    // worker keeps one set of planes and each level writes its own list, joined in level order,
    // so the result is the single-threaded one.
    std::vector<std::size_t> order(levels.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const auto cost = [&](std::size_t i) {
        const auto& l = levels[i];
        return static_cast<double>(l.working.width) * l.working.height / (l.step * l.step) + 0.25 * l.size.width * l.size.height;
    };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost(a) > cost(b); });
    std::vector<raw_list> found(levels.size());
    std::atomic<std::size_t> next{0};
    const auto worker = [&] {
        planes buf;
        for (std::size_t t = next++; t < order.size(); t = next++) {
            const level& l = levels[order[t]];
            prepare(prog, image, l, buf, avx2 && l.step == 2);
            scan_rows(prog, buf, l, found[order[t]], avx2);
        }
    };
    std::vector<std::thread> pool;
    const int n = std::min<int>(threads, static_cast<int>(levels.size()));
    for (int i = 1; i < n; ++i) pool.emplace_back(worker);
    worker();
    for (auto& th : pool) th.join();
    for (auto& f : found) {
        out.boxes.insert(out.boxes.end(), f.boxes.begin(), f.boxes.end());
        out.scores.insert(out.scores.end(), f.scores.begin(), f.scores.end());
    }
    return out;
}

}  // namespace detail::cascade_engine

/// Detects objects like cv::CascadeClassifier::detectMultiScale(image, objects, numDetections,
/// scale_factor, min_neighbors, 0, min_size, max_size) in OpenCV 4.6 and returns them with their
/// neighbour counts and the scores of detectMultiScale3 (outputRejectLevels = true), clipped to
/// the image (or ROI). A window larger than the image (or max_size
/// smaller than the cascade window) gives an empty result. Throws vigil::error for an empty image
/// or cascade, scale_factor <= 1, negative sizes or threads, or an ROI outside the image.
/// const and stateless: safe to call from many threads on one cascade. Takes a loaded `cascade`
/// or a cascade_view (a compiled-in cascade, tools/cascade_to_header) alike.
VIGIL_ENGINE std::vector<detection> detect(const cascade_view& c, image_view<const gray8> image, const detect_params& params) {
    const image_view<const gray8> view = detail::cascade_engine::checked_input(c, image, params);
    const auto raw = detail::cascade_engine::raw_windows(c, view, params);
    const std::vector<grouped_rect> grouped = group_rectangles(raw.boxes, params.min_neighbors, group_eps, &raw.scores);
    std::vector<detection> out;
    const rect<int> bounds = view.bounds();
    const point<int> origin = params.roi ? point<int>{params.roi->x, params.roi->y} : point<int>{};
    for (const auto& g : grouped) {
        const rect<int> r = intersection(g.box, bounds);  // cv::CascadeClassifier's clipObjects
        if (r.area() > 0) out.push_back({{r.x + origin.x, r.y + origin.y, r.width, r.height}, g.neighbors, g.score});
    }
    return out;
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
