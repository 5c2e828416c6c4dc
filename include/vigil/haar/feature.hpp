// Haar-like and multi-block LBP features (Sect. 4.2.3): weighted rectangles, the feature value of
// Eq. 4.14, the match function of Eq. 4.15 and the book's weak classifier of Eq. 4.16-4.17; the
// common shapes of Fig. 4.15 as constexpr data, including Lienhart's 45° tilted rectangles.
#pragma once

#include <array>
#include <cstdint>
#include <type_traits>

#include "vigil/core/config.hpp"
#include "vigil/core/detail/simd.hpp"
#include "vigil/core/geometry.hpp"
#include "vigil/core/image_view.hpp"
#include "vigil/core/integral.hpp"

namespace vigil::inline VIGIL_ABI {

/// One rectangle of a Haar-like feature with its weight (OpenCV's "x y w h weight").
/// Upright: the pixels x <= u < x + width, y <= v < y + height. Tilted (45°): the rectangle with
/// top corner (x, y) that extends `width` steps down-right and `height` steps down-left, summed by
/// tilted_rect_sum of vigil/core/integral.hpp.
struct weighted_rect {
    rect<int> box;
    float weight = 0;
    friend constexpr bool operator==(const weighted_rect&, const weighted_rect&) = default;
};

/// A Haar-like feature: two or three weighted rectangles, upright or all tilted.
/// Its value is Eq. 4.14 with signed weights, V = sum_i weight_i * S(rect_i).
struct haar_feature {
    std::array<weighted_rect, 3> rects{};
    int count = 0;
    bool tilted = false;
    friend constexpr bool operator==(const haar_feature&, const haar_feature&) = default;
};

/// A multi-block LBP feature (Zhang et al., as in OpenCV's LBP cascades): a 3x3 grid of blocks of
/// block.width x block.height pixels whose top-left block starts at (block.x, block.y). Its value
/// is the 8-bit code of the eight outer block sums compared with the centre block (lbp_code).
struct lbp_feature {
    rect<int> block;
    friend constexpr bool operator==(const lbp_feature&, const lbp_feature&) = default;
};

// ---- the shapes of Fig. 4.15, in cells -----------------------------------------------------------

/// A feature shape in units of cells: `cells` is its size, the rectangles are in cell units with
/// OpenCV's weighting convention (the whole area at -1, the dark part added with a positive weight
/// so that equal areas balance).
struct haar_shape {
    extent<int> cells;
    std::array<weighted_rect, 3> rects{};
    int count = 0;
    bool tilted = false;
};

namespace haar_shapes {
// Edge features: a bright and a dark half.
inline constexpr haar_shape edge_horizontal{{2, 1}, {{{{0, 0, 2, 1}, -1.f}, {{1, 0, 1, 1}, 2.f}, {}}}, 2};
inline constexpr haar_shape edge_vertical{{1, 2}, {{{{0, 0, 1, 2}, -1.f}, {{0, 1, 1, 1}, 2.f}, {}}}, 2};
// Line features: a dark middle third between two bright thirds.
inline constexpr haar_shape line_horizontal{{3, 1}, {{{{0, 0, 3, 1}, -1.f}, {{1, 0, 1, 1}, 3.f}, {}}}, 2};
inline constexpr haar_shape line_vertical{{1, 3}, {{{{0, 0, 1, 3}, -1.f}, {{0, 1, 1, 1}, 3.f}, {}}}, 2};
// Centre-surround: a dark centre cell in a 3x3 block.
inline constexpr haar_shape centre_surround{{3, 3}, {{{{0, 0, 3, 3}, -1.f}, {{1, 1, 1, 1}, 9.f}, {}}}, 2};
// Diagonal: two dark cells on one diagonal of a 2x2 block.
inline constexpr haar_shape diagonal{{2, 2}, {{{{0, 0, 2, 2}, -1.f}, {{0, 0, 1, 1}, 2.f}, {{1, 1, 1, 1}, 2.f}}}, 3};
// Lienhart's 45° edge: a tilted 2x1 rectangle, the second cell dark.
inline constexpr haar_shape tilted_edge{{2, 1}, {{{{0, 0, 2, 1}, -1.f}, {{1, 1, 1, 1}, 2.f}, {}}}, 2, true};
}  // namespace haar_shapes

/// Places `shape` with its top-left cell at (x, y) and cells of cell.width x cell.height pixels.
/// For a tilted shape the cell offsets follow the tilted axes ((+1, +1) per width step).
[[nodiscard]] constexpr haar_feature make_feature(const haar_shape& shape, int x, int y, extent<int> cell) {
    haar_feature f;
    f.count = shape.count;
    f.tilted = shape.tilted;
    for (int i = 0; i < shape.count; ++i) {
        const auto& r = shape.rects[static_cast<std::size_t>(i)].box;
        const int dx = shape.tilted ? (r.x - r.y) * cell.width : r.x * cell.width;
        const int dy = shape.tilted ? (r.x + r.y) * cell.height : r.y * cell.height;
        f.rects[static_cast<std::size_t>(i)] = {{x + dx, y + dy, r.width * cell.width, r.height * cell.height},
                                                shape.rects[static_cast<std::size_t>(i)].weight};
    }
    return f;
}

// ---- the arithmetic of the feature values, written once ----------------------------------------
// Shared by feature_value and lbp_code below and by the cascade engine (vigil/haar/detect.hpp),
// whose scalar path instantiates these templates with plain numbers for one window and whose AVX2
// path with eight-lane types for eight windows at once (detail/scan_avx2.hpp, where haar_term,
// lbp_bit, + and | are overloaded for the lanes). Same operations in the same order: bit-identical.
namespace detail {

/// One term w * S of Eq. 4.14: the box sum converted to float, times the weight, rounded to float
/// on its own (unfused: OpenCV's binary computes each product with mulss before adding it).
template <class Sum>
    requires std::is_arithmetic_v<Sum>
[[nodiscard, gnu::always_inline]] constexpr float haar_term(float weight, Sum box) noexcept {
    return unfused(weight * static_cast<float>(box));
}

/// Eq. 4.14 as OpenCV's HaarEvaluator::OptFeature::calc computes it, in float:
/// (w0 S0 + w1 S1) + w2 S2, the third term only when w2 != 0. `box(i)` is the sum over rectangle i.
template <class BoxSum>
[[nodiscard, gnu::always_inline]] constexpr auto haar_feature_value(const float (&weight)[3], BoxSum&& box) {
    auto v = haar_term(weight[0], box(0)) + haar_term(weight[1], box(1));
    if (weight[2] != 0.0f) v = v + haar_term(weight[2], box(2));
    return v;
}

/// One bit of an LBP code: `bit` where the comparison holds, else 0.
[[nodiscard, gnu::always_inline]] constexpr int lbp_bit(bool set, int bit) noexcept { return set ? bit : 0; }

/// The 8-bit code of Zhang's multi-block LBP as OpenCV's LBPEvaluator::OptFeature::calc computes
/// it: bits 7..0 for the blocks top-left, top, top-right, right, bottom-right, bottom, bottom-left
/// and left of the 3x3 grid, each set when that block's sum is >= the centre block's.
/// `block(i, j)` is the sum over the block in column i, row j.
template <class BlockSum>
[[nodiscard, gnu::always_inline]] constexpr auto lbp_feature_code(BlockSum&& block) {
    const auto c = block(1, 1);
    return lbp_bit(block(0, 0) >= c, 128) | lbp_bit(block(1, 0) >= c, 64) | lbp_bit(block(2, 0) >= c, 32) |
           lbp_bit(block(2, 1) >= c, 16) | lbp_bit(block(2, 2) >= c, 8) | lbp_bit(block(1, 2) >= c, 4) |
           lbp_bit(block(0, 2) >= c, 2) | lbp_bit(block(0, 1) >= c, 1);
}

}  // namespace detail

/// Eq. 4.14: the feature value at offset `at` from the integral images (sum for upright features,
/// tilted for tilted ones; both as computed by vigil/core/integral.hpp). Accumulated in float in
/// OpenCV's order: w0*S0 + w1*S1, then + w2*S2 when a third rectangle is present.
template <class Sum>
[[nodiscard]] constexpr float feature_value(const haar_feature& f, image_view<const Sum> integral, point<int> at = {}) {
    const auto weight = [&](int i) { return i < f.count ? f.rects[static_cast<std::size_t>(i)].weight : 0.0f; };
    const float weights[3] = {weight(0), weight(1), weight(2)};
    return detail::haar_feature_value(weights, [&](int i) {
        if (i >= f.count) return Sum{};  // a missing rectangle adds 0 * 0
        const auto& b = f.rects[static_cast<std::size_t>(i)].box;
        const rect<int> r{b.x + at.x, b.y + at.y, b.width, b.height};
        return f.tilted ? tilted_rect_sum(integral, r) : rect_sum(integral, r);
    });
}

/// The LBP code of Zhang's multi-block LBP as OpenCV computes it: bit 7..0 for the blocks
/// top-left, top, top-right, right, bottom-right, bottom, bottom-left, left; a bit is set when that
/// block's sum is >= the centre block's.
template <class Sum>
[[nodiscard]] constexpr int lbp_code(const lbp_feature& f, image_view<const Sum> integral, point<int> at = {}) {
    return detail::lbp_feature_code([&](int i, int j) {
        return rect_sum(integral, {at.x + f.block.x + i * f.block.width, at.y + f.block.y + j * f.block.height,
                                   f.block.width, f.block.height});
    });
}

/// Eq. 4.15, the match function: +1 when V >= parity * threshold, else -1 (parity is +1 or -1).
[[nodiscard]] constexpr int match(float value, int parity, float threshold) noexcept {
    return value >= static_cast<float>(parity) * threshold ? 1 : -1;
}

/// Eq. 4.16-4.17, the book's weak classifier over a mask of features: the sum of the match values
/// compared with a threshold T; +1 when the sum exceeds T, else -1.
template <std::size_t N>
[[nodiscard]] constexpr int weak_classify(const std::array<int, N>& matches, int threshold) noexcept {
    int sum = 0;
    for (int m : matches) sum += m;
    return sum > threshold ? 1 : -1;
}

}  // namespace vigil::inline VIGIL_ABI
