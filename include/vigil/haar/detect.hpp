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
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/geometry.hpp"
#include "vigil/core/image_view.hpp"
#include "vigil/core/integral.hpp"
#include "vigil/core/pixel.hpp"
#include "vigil/core/resize.hpp"
#include "vigil/haar/cascade.hpp"
#include "vigil/haar/detail/scan_avx2.hpp"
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
[[nodiscard]] VIGIL_ENGINE std::vector<detection> detect(const cascade& c, image_view<const gray8> image,
                                                         const detect_params& params = {});
[[nodiscard]] VIGIL_ENGINE window_result evaluate_window(const cascade& c, image_view<const gray8> image, point<int> at);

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
// sum (mod 2^32, like OpenCV's CV_32S squared integral) and, when needed, the tilted sum.
struct planes {
    std::vector<std::uint32_t> data;
    std::vector<std::uint32_t> split;  // data split by parity (SIMD scanner at step 2)
    std::vector<gray8> scaled;
    std::ptrdiff_t stride = 0, plane = 0;
};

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
    std::int32_t o[16]{};
};
struct lbp_stump {
    lbp_offsets f;
    std::uint32_t subset[8]{};
    double left = 0, right = 0;
};

/// The cascade with every feature turned into offsets for one row stride.
struct program {
    const cascade* source = nullptr;
    std::ptrdiff_t stride = 0, plane = 0;
    bool tilted = false, stumps = false;
    std::int32_t norm[4]{};
    double norm_area = 0;
    std::vector<rect_offsets> haar;
    std::vector<lbp_offsets> lbp;
    std::vector<haar_stump> haar_stumps;
    std::vector<lbp_stump> lbp_stumps;
    std::vector<double> stage_threshold;
    // For the SIMD scanner at step 2: the same stumps with offsets into the planes split by column
    // parity (even entries, then odd ones: `split_half` entries each), so that the windows
    // x, x + 2, ..., x + 14 read eight consecutive entries.
    std::ptrdiff_t buffer = 0, split_half = 0;
    std::int32_t split_norm[4]{}, split_norm_sq[4]{};
    std::vector<haar_stump> haar_split;
    std::vector<lbp_stump> lbp_split;
};

/// The planes' entry count (with the SIMD slack), even.
inline std::ptrdiff_t buffer_size(const cascade& c, bool tilted, std::ptrdiff_t plane) {
    const std::ptrdiff_t n = c.kind == feature_kind::haar ? (tilted ? 3 : 2) : 1;
    return plane * n + 64;
}
inline std::int32_t split_offset(std::int32_t o, std::ptrdiff_t half) {
    return static_cast<std::int32_t>((o & 1) * half + (o >> 1));
}

inline program compile(const cascade& c, std::ptrdiff_t stride, std::ptrdiff_t plane) {
    program p;
    p.source = &c;
    p.stride = stride;
    p.plane = plane;
    p.stumps = c.stump_based();
    const auto at = [&](int x, int y) { return static_cast<std::int32_t>(y * stride + x); };
    for (const auto& s : c.stages) p.stage_threshold.push_back(static_cast<double>(s.threshold));
    if (c.kind == feature_kind::haar) {
        const rect<int> n{1, 1, c.window.width - 2, c.window.height - 2};
        p.norm[0] = at(n.x, n.y), p.norm[1] = at(n.x + n.width, n.y), p.norm[2] = at(n.x, n.y + n.height);
        p.norm[3] = at(n.x + n.width, n.y + n.height);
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
            for (std::size_t t = 0; t < c.trees.size(); ++t) {
                const auto& node = c.nodes[static_cast<std::size_t>(c.trees[t].first_node)];
                const auto leaf = static_cast<std::size_t>(c.trees[t].first_leaf);
                p.haar_stumps.push_back({p.haar[static_cast<std::size_t>(node.feature)], node.threshold,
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
            for (std::size_t t = 0; t < c.trees.size(); ++t) {
                const auto n = static_cast<std::size_t>(c.trees[t].first_node);
                const auto leaf = static_cast<std::size_t>(c.trees[t].first_leaf);
                lbp_stump s;
                s.f = p.lbp[static_cast<std::size_t>(c.nodes[n].feature)];
                for (std::size_t k = 0; k < 8; ++k) s.subset[k] = static_cast<std::uint32_t>(c.subsets[n * 8 + k]);
                s.left = static_cast<double>(c.leaves[leaf]);
                s.right = static_cast<double>(c.leaves[leaf + 1]);
                p.lbp_stumps.push_back(s);
            }
    }
    p.buffer = buffer_size(c, p.tilted, plane);
    p.split_half = p.buffer / 2;
    for (int k = 0; k < 4; ++k) {
        p.split_norm[k] = split_offset(p.norm[k], p.split_half);
        p.split_norm_sq[k] = split_offset(static_cast<std::int32_t>(p.norm[k] + plane), p.split_half);
    }
    for (haar_stump st : p.haar_stumps) {
        for (auto& r : st.f.o)
            for (auto& o : r) o = split_offset(o, p.split_half);
        p.haar_split.push_back(st);
    }
    for (lbp_stump st : p.lbp_stumps) {
        for (auto& o : st.f.o) o = split_offset(o, p.split_half);
        p.lbp_split.push_back(st);
    }
    return p;
}

inline std::int32_t box(const std::uint32_t* w, const std::int32_t* o) noexcept {
    return static_cast<std::int32_t>(w[o[0]] - w[o[1]] - w[o[2]] + w[o[3]]);
}
// OpenCV's HaarEvaluator::OptFeature::calc: float products and sums in this order.
inline float haar_value(const rect_offsets& f, const std::uint32_t* w) noexcept {
    float v = f.w[0] * static_cast<float>(box(w, f.o[0])) + f.w[1] * static_cast<float>(box(w, f.o[1]));
    if (f.w[2] != 0.0f) v += f.w[2] * static_cast<float>(box(w, f.o[2]));
    return v;
}
inline int lbp_value(const lbp_offsets& f, const std::uint32_t* w) noexcept {
    const auto s = [&](int a, int b, int c, int d) {
        return static_cast<std::int32_t>(w[f.o[a]] - w[f.o[b]] - w[f.o[c]] + w[f.o[d]]);
    };
    const std::int32_t c = s(5, 6, 9, 10);
    return (s(0, 1, 4, 5) >= c ? 128 : 0) | (s(1, 2, 5, 6) >= c ? 64 : 0) | (s(2, 3, 6, 7) >= c ? 32 : 0) |
           (s(6, 7, 10, 11) >= c ? 16 : 0) | (s(10, 11, 14, 15) >= c ? 8 : 0) | (s(9, 10, 13, 14) >= c ? 4 : 0) |
           (s(8, 9, 12, 13) >= c ? 2 : 0) | (s(4, 5, 8, 9) >= c ? 1 : 0);
}

/// cv::HaarEvaluator::setWindow's variance normalisation: false (window rejected) when the
/// normalised variance is zero or when area / stddev-factor is not below 0.1.
inline bool variance_factor(const program& p, const std::uint32_t* w, float& factor) noexcept {
    const auto sum = static_cast<std::int32_t>(w[p.norm[0]] - w[p.norm[1]] - w[p.norm[2]] + w[p.norm[3]]);
    const std::uint32_t* q = w + p.plane;
    const std::uint32_t sq = q[p.norm[0]] - q[p.norm[1]] - q[p.norm[2]] + q[p.norm[3]];
    double nf = p.norm_area * static_cast<double>(sq) - static_cast<double>(sum) * static_cast<double>(sum);
    if (!(nf > 0.)) return false;
    nf = std::sqrt(nf);
    factor = static_cast<float>(1. / nf);
    return p.norm_area * static_cast<double>(factor) < 1e-1;
}

/// The stage loop of Fig. 4.17: stage s passes when its sum of leaf values, `stage_sum(s)`
/// (accumulated in double, as OpenCV does), reaches p.stage_threshold[s]. Returns run()'s code
/// and sets `sum` to the last stage sum.
template <class StageSum>
[[gnu::always_inline]] inline int run_stages(const program& p, double& sum, StageSum&& stage_sum) {
    double t = 0;
    for (std::size_t s = 0; s < p.source->stages.size(); ++s) {
        t = stage_sum(s);
        if (t < p.stage_threshold[s]) {
            sum = t;
            return -static_cast<int>(s);
        }
    }
    sum = t;
    return 1;
}

/// The leaf sum of stage s of a tree cascade: each tree is walked from its root, going left at
/// node index ni when goes_left(ni).
template <class GoesLeft>
[[gnu::always_inline]] inline double tree_stage_sum(const cascade& c, std::size_t s, GoesLeft&& goes_left) {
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
    return t;
}

/// Runs the cascade at the window whose top-left integral entry is `w`. Returns OpenCV's runAt
/// code: 1 passed, -k rejected at stage k (0 for stage 0), -1 also for a failed variance test
/// (`variance_failed` tells the two apart); `sum` receives the last stage sum.
inline int run(const program& p, const std::uint32_t* w, double& sum, bool& variance_failed) {
    const cascade& c = *p.source;
    variance_failed = false;
    if (c.kind == feature_kind::haar) {
        float vnf = 1.f;
        if (!variance_factor(p, w, vnf)) {
            variance_failed = true;
            return -1;
        }
        if (p.stumps) {
            const haar_stump* st = p.haar_stumps.data();
            return run_stages(p, sum, [&](std::size_t s) {
                double t = 0;
                for (int i = 0; i < c.stages[s].tree_count; ++i, ++st) {
                    const float v = haar_value(st->f, w) * vnf;
                    t += v < st->threshold ? st->left : st->right;
                }
                return t;
            });
        }
        return run_stages(p, sum, [&](std::size_t s) {
            return tree_stage_sum(c, s, [&](std::size_t ni) {
                const auto& node = c.nodes[ni];
                return haar_value(p.haar[static_cast<std::size_t>(node.feature)], w) * vnf < node.threshold;
            });
        });
    }
    // LBP: a node goes left when the feature's code is in its category subset.
    if (p.stumps) {
        const lbp_stump* st = p.lbp_stumps.data();
        return run_stages(p, sum, [&](std::size_t s) {
            double t = 0;
            for (int i = 0; i < c.stages[s].tree_count; ++i, ++st) {
                const int code = lbp_value(st->f, w);
                t += (st->subset[code >> 5] & (1u << (code & 31))) ? st->left : st->right;
            }
            return t;
        });
    }
    const std::size_t words = static_cast<std::size_t>(c.subset_words());
    return run_stages(p, sum, [&](std::size_t s) {
        return tree_stage_sum(c, s, [&](std::size_t ni) {
            const int code = lbp_value(p.lbp[static_cast<std::size_t>(c.nodes[ni].feature)], w);
            const auto word = static_cast<std::uint32_t>(c.subsets[ni * words + static_cast<std::size_t>(code >> 5)]);
            return (word & (1u << (code & 31))) != 0;
        });
    });
}

/// Resizes `image` to the level and fills the integral planes (stride p.stride).
inline void prepare(const program& p, image_view<const gray8> image, const level& l, planes& buf, bool split = false) {
    const int w = l.size.width, h = l.size.height;
    buf.scaled.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    image_view<gray8> scaled(buf.scaled.data(), w, h);
    resize_linear_exact(image, scaled);
    buf.stride = p.stride;
    buf.plane = p.plane;
    // 64 entries of slack: the SIMD scanner loads up to 15 entries past the last window's corner.
    buf.data.resize(static_cast<std::size_t>(p.buffer));
    std::uint32_t* sum = buf.data.data();
    std::uint32_t* sq = p.source->kind == feature_kind::haar ? sum + p.plane : nullptr;
    const std::ptrdiff_t s = p.stride;
    std::fill(sum, sum + w + 1, 0u);
    if (sq) std::fill(sq, sq + w + 1, 0u);
    for (int y = 0; y < h; ++y) {
        const gray8* src = scaled.row_ptr(y);
        std::uint32_t* out = sum + (y + 1) * s;
        const std::uint32_t* above = out - s;
        out[0] = 0;
        std::uint32_t run = 0;
        if (sq) {
            std::uint32_t* out_sq = sq + (y + 1) * s;
            const std::uint32_t* above_sq = out_sq - s;
            out_sq[0] = 0;
            std::uint32_t run_sq = 0;
            for (int x = 0; x < w; ++x) {
                const std::uint32_t v = src[x];
                run += v;
                run_sq += v * v;
                out[x + 1] = above[x + 1] + run;
                out_sq[x + 1] = above_sq[x + 1] + run_sq;
            }
        } else {
            for (int x = 0; x < w; ++x) {
                run += src[x];
                out[x + 1] = above[x + 1] + run;
            }
        }
    }
    if (p.tilted) {
        image_view<std::uint32_t> tilted(sum + 2 * p.plane, w + 1, h + 1, s);
        tilted_integral(image_view<const gray8>(scaled), tilted);
    }
    if (split) {
        buf.split.resize(static_cast<std::size_t>(p.buffer));
        // Only the rows this level uses, plus the scanner's slack, in every plane.
        const std::ptrdiff_t half = p.split_half;
        const std::ptrdiff_t used = (h + 1) * s + 64;
        const std::ptrdiff_t count = p.source->kind == feature_kind::haar ? (p.tilted ? 3 : 2) : 1;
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

/// Scans rows [y0, y1) of a prepared level and appends the accepted windows, in OpenCV's order.
inline void scan(const program& p, const planes& buf, const level& l, int y0, int y1, raw_list& out) {
    const std::uint32_t* base = buf.data.data();
    double sum = 0;
    bool flat = false;
    for (int y = y0; y < y1; y += l.step) {
        const std::uint32_t* row = base + y * p.stride;
        for (int x = 0; x < l.working.width; x += l.step) {
            const int result = run(p, row + x, sum, flat);
            if (result > 0) {
                out.boxes.push_back({round_float(static_cast<float>(x) * l.factor), round_float(static_cast<float>(y) * l.factor),
                                     l.window.width, l.window.height});
                out.scores.push_back(sum);
            }
            if (result == 0) x += l.step;
        }
    }
}

/// Stages [si, end) of a stump cascade at one window, from stump `first`, with the window's
/// variance factor: true when all pass; `sum` receives the last stage sum.
inline bool finish_stumps(const program& p, const std::uint32_t* w, float vnf, std::size_t si, std::size_t first, double& sum) {
    const cascade& c = *p.source;
    double t = 0;
    for (; si < c.stages.size(); ++si) {
        t = 0;
        const int n = c.stages[si].tree_count;
        if (c.kind == feature_kind::haar) {
            const haar_stump* st = p.haar_stumps.data() + first;
            for (int i = 0; i < n; ++i, ++st) {
                const float v = haar_value(st->f, w) * vnf;
                t += v < st->threshold ? st->left : st->right;
            }
        } else {
            const lbp_stump* st = p.lbp_stumps.data() + first;
            for (int i = 0; i < n; ++i, ++st) {
                const int code = lbp_value(st->f, w);
                t += (st->subset[code >> 5] & (1u << (code & 31))) ? st->left : st->right;
            }
        }
        first += static_cast<std::size_t>(n);
        if (t < p.stage_threshold[si]) return false;
    }
    sum = t;
    return true;
}

#if VIGIL_HAAR_AVX2
VIGIL_AVX2 inline __m256i box_sum(const __m256i* g, int a, int b, int c, int d) noexcept {
    return _mm256_add_epi32(_mm256_sub_epi32(_mm256_sub_epi32(g[a], g[b]), g[c]), g[d]);
}
/// (v >= centre) ? value : 0, per lane.
VIGIL_AVX2 inline __m256i code_bit(__m256i centre, __m256i v, int value) noexcept {
    return _mm256_andnot_si256(_mm256_cmpgt_epi32(centre, v), _mm256_set1_epi32(value));
}

/// One stage over all eight lanes: the stage sums. `first` is the stage's first stump.
VIGIL_AVX2 inline avx2::doubles stage_sums_avx2(const program& p, std::size_t si, const std::uint32_t* w, __m256 vnf,
                                                std::size_t& first, bool split) noexcept {
    using namespace avx2;
    constexpr int step = 1;  // consecutive entries: step-1 planes, or step-2 planes split by parity
    doubles t{_mm256_setzero_pd(), _mm256_setzero_pd()};
    const int n = p.source->stages[si].tree_count;
    if (p.source->kind == feature_kind::haar) {
        const haar_stump* st = (split ? p.haar_split : p.haar_stumps).data() + first;
        for (int i = 0; i < n; ++i, ++st) {
            __m256 v = _mm256_mul_ps(_mm256_set1_ps(st->f.w[0]), _mm256_cvtepi32_ps(box(w, st->f.o[0], step)));
            v = _mm256_add_ps(v, _mm256_mul_ps(_mm256_set1_ps(st->f.w[1]), _mm256_cvtepi32_ps(box(w, st->f.o[1], step))));
            if (st->f.w[2] != 0.0f)
                v = _mm256_add_ps(v, _mm256_mul_ps(_mm256_set1_ps(st->f.w[2]), _mm256_cvtepi32_ps(box(w, st->f.o[2], step))));
            v = _mm256_mul_ps(v, vnf);
            accumulate(t, _mm256_castps_si256(_mm256_cmp_ps(v, _mm256_set1_ps(st->threshold), _CMP_LT_OQ)), st->left, st->right);
        }
    } else {
        const lbp_stump* st = (split ? p.lbp_split : p.lbp_stumps).data() + first;
        for (int i = 0; i < n; ++i, ++st) {
            __m256i g[16];
            for (int k = 0; k < 16; ++k) g[k] = lanes(w, st->f.o[k], step);
            const __m256i centre = box_sum(g, 5, 6, 9, 10);
            __m256i code = _mm256_or_si256(_mm256_or_si256(code_bit(centre, box_sum(g, 0, 1, 4, 5), 128), code_bit(centre, box_sum(g, 1, 2, 5, 6), 64)),
                                           _mm256_or_si256(code_bit(centre, box_sum(g, 2, 3, 6, 7), 32), code_bit(centre, box_sum(g, 6, 7, 10, 11), 16)));
            code = _mm256_or_si256(code, _mm256_or_si256(_mm256_or_si256(code_bit(centre, box_sum(g, 10, 11, 14, 15), 8),
                                                                         code_bit(centre, box_sum(g, 9, 10, 13, 14), 4)),
                                                         _mm256_or_si256(code_bit(centre, box_sum(g, 8, 9, 12, 13), 2),
                                                                         code_bit(centre, box_sum(g, 4, 5, 8, 9), 1))));
            const __m256i subset = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(st->subset));
            const __m256i word = _mm256_permutevar8x32_epi32(subset, _mm256_srli_epi32(code, 5));
            const __m256i one = _mm256_set1_epi32(1);
            const __m256i in = _mm256_and_si256(_mm256_srlv_epi32(word, _mm256_and_si256(code, _mm256_set1_epi32(31))), one);
            accumulate(t, _mm256_cmpeq_epi32(in, one), st->left, st->right);
        }
    }
    first += static_cast<std::size_t>(n);
    return t;
}

/// scan() for stump cascades, eight positions per step (see detail/scan_avx2.hpp).
VIGIL_AVX2 inline void scan_avx2(const program& p, const planes& buf, const level& l, int y0, int y1, raw_list& out) {
    using namespace avx2;
    const cascade& c = *p.source;
    const bool haar = c.kind == feature_kind::haar;
    const int step = l.step, width = l.working.width;
    const std::size_t stages = c.stages.size();
    const bool split = step == 2;
    const std::uint32_t* base = split ? buf.split.data() : buf.data.data();
    const std::int32_t* norm = split ? p.split_norm : p.norm;
    const std::int32_t* norm_sq = split ? p.split_norm_sq : p.norm;
    const std::ptrdiff_t sq_shift = split ? 0 : p.plane;
    const __m256d area = _mm256_set1_pd(p.norm_area);
    alignas(32) double final_sum[8];
    for (int y = y0; y < y1; y += step) {
        int x = 0;
        while (x < width) {
            const std::ptrdiff_t entry = y * p.stride + x;  // even when split (x and the stride are)
            const std::uint32_t* w = base + (split ? entry / 2 : entry);
            const int count = std::min(8, (width - x + step - 1) / step);
            const unsigned valid = (1u << count) - 1u;
            __m256 vnf = _mm256_set1_ps(1.f);
            unsigned var_ok = valid;
            if (haar) {
                const __m256i sum = box(w, norm, 1);
                const __m256i sq = box(w + sq_shift, norm_sq, 1);
                const __m256d s_lo = _mm256_cvtepi32_pd(_mm256_castsi256_si128(sum));
                const __m256d s_hi = _mm256_cvtepi32_pd(_mm256_extracti128_si256(sum, 1));
                const __m256d q_lo = uint_to_double(_mm256_castsi256_si128(sq));
                const __m256d q_hi = uint_to_double(_mm256_extracti128_si256(sq, 1));
                const __m256d nf_lo = _mm256_sub_pd(_mm256_mul_pd(area, q_lo), _mm256_mul_pd(s_lo, s_lo));
                const __m256d nf_hi = _mm256_sub_pd(_mm256_mul_pd(area, q_hi), _mm256_mul_pd(s_hi, s_hi));
                const __m256d zero = _mm256_setzero_pd();
                const unsigned positive = static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(nf_lo, zero, _CMP_GT_OQ))) |
                                          (static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(nf_hi, zero, _CMP_GT_OQ))) << 4);
                const __m256d one = _mm256_set1_pd(1.0);
                const __m128 f_lo = _mm256_cvtpd_ps(_mm256_div_pd(one, _mm256_sqrt_pd(_mm256_max_pd(nf_lo, zero))));
                const __m128 f_hi = _mm256_cvtpd_ps(_mm256_div_pd(one, _mm256_sqrt_pd(_mm256_max_pd(nf_hi, zero))));
                vnf = _mm256_set_m128(f_hi, f_lo);
                const __m256d tenth = _mm256_set1_pd(1e-1);
                const unsigned small =
                    static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(_mm256_mul_pd(area, _mm256_cvtps_pd(f_lo)), tenth, _CMP_LT_OQ))) |
                    (static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(_mm256_mul_pd(area, _mm256_cvtps_pd(f_hi)), tenth, _CMP_LT_OQ))) << 4);
                var_ok = valid & positive & small;
            }
            std::size_t first = 0;
            avx2::doubles t = stage_sums_avx2(p, 0, w, vnf, first, split);
            const unsigned rejected0 = below(t, p.stage_threshold[0]);
            // OpenCV's order: a window rejected by stage 0 makes the next position skipped.
            unsigned alive = 0;
            bool evaluate = true;
            for (int k = 0; k < count; ++k) {
                if (!evaluate) {
                    evaluate = true;
                    continue;
                }
                const unsigned bitk = 1u << k;
                if (!(var_ok & bitk)) evaluate = true;       // variance test failed: result -1
                else if (rejected0 & bitk) evaluate = false; // result 0: skip the next position
                else alive |= bitk;
            }
            if (stages == 1) {
                _mm256_store_pd(final_sum, t.lo);
                _mm256_store_pd(final_sum + 4, t.hi);
            }
            for (std::size_t si = 1; si < stages && alive; ++si) {
                if (__builtin_popcount(alive) <= 1) {
                    // Few lanes left: finish them one by one (same arithmetic, less work).
                    alignas(32) float factors[8];
                    _mm256_store_ps(factors, vnf);
                    for (int k = 0; k < count; ++k)
                        if (alive & (1u << k)) {
                            const std::uint32_t* wk = buf.data.data() + y * p.stride + x + k * step;
                            if (!finish_stumps(p, wk, factors[k], si, first, final_sum[k])) alive &= ~(1u << k);
                        }
                    break;
                }
                t = stage_sums_avx2(p, si, w, vnf, first, split);
                alive &= ~below(t, p.stage_threshold[si]);
                if (si + 1 == stages) {
                    _mm256_store_pd(final_sum, t.lo);
                    _mm256_store_pd(final_sum + 4, t.hi);
                }
            }
            for (int k = 0; alive && k < count; ++k)
                if (alive & (1u << k)) {
                    const int xk = x + k * step;
                    out.boxes.push_back({round_float(static_cast<float>(xk) * l.factor), round_float(static_cast<float>(y) * l.factor),
                                         l.window.width, l.window.height});
                    out.scores.push_back(final_sum[k]);
                }
            x += count * step + (evaluate ? 0 : step);
        }
    }
}
#endif

/// True when the SIMD scanner will run this level from parity-split planes.
inline bool use_split(const program& p, const level& l, bool simd) {
#if VIGIL_HAAR_AVX2
    return simd && p.stumps && l.step == 2 && cpu_has_avx2();
#else
    (void)p, (void)l, (void)simd;
    return false;
#endif
}

/// The scanner for this cascade and CPU.
inline void scan_rows(const program& p, const planes& buf, const level& l, int y0, int y1, raw_list& out, bool simd) {
#if VIGIL_HAAR_AVX2
    if (simd && p.stumps && cpu_has_avx2()) return scan_avx2(p, buf, l, y0, y1, out);
#endif
    (void)simd;
    scan(p, buf, l, y0, y1, out);
}

inline image_view<const gray8> checked_input(const cascade& c, image_view<const gray8> image, const detect_params& p) {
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
inline raw_list raw_windows(const cascade& c, image_view<const gray8> image, const detect_params& params) {
    const std::vector<level> levels = pyramid(c.window, image.size(), params);
    raw_list out;
    if (levels.empty()) return out;
    const std::ptrdiff_t stride = (levels.front().size.width + 2) & ~std::ptrdiff_t{1};  // even (split planes)
    const std::ptrdiff_t plane = stride * (levels.front().size.height + 1);
    const program prog = compile(c, stride, plane);
    int threads = params.threads == 0 ? static_cast<int>(std::max(1u, std::thread::hardware_concurrency())) : params.threads;
    if (threads <= 1) {
        planes buf;
        for (const auto& l : levels) {
            prepare(prog, image, l, buf, use_split(prog, l, params.simd));
            scan_rows(prog, buf, l, 0, l.working.height, out, params.simd);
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
            prepare(prog, image, l, buf, use_split(prog, l, params.simd));
            scan_rows(prog, buf, l, 0, l.working.height, found[order[t]], params.simd);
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
/// const and stateless: safe to call from many threads on one cascade.
VIGIL_ENGINE std::vector<detection> detect(const cascade& c, image_view<const gray8> image, const detect_params& params) {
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
VIGIL_ENGINE window_result evaluate_window(const cascade& c, image_view<const gray8> image, point<int> at) {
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
