// Semi-global matching (Sect. 3.7; Hirschmueller 2008): dynamic programming along 1, 2, 4 or 8
// scanline directions through a cost volume, summed, then winner-takes-all with sub-pixel
// refinement, a uniqueness test and a left-right consistency check.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/image.hpp"
#include "vigil/stereo/cost_volume.hpp"
#include "vigil/stereo/detail/simd.hpp"

namespace vigil::inline VIGIL_ABI {

/// The smoothness term E_smooth(f_p, f_q) of Eq. 3.21 between neighbours along a path:
///  - sgm: Hirschmueller's 0 for equal disparities, p1 for a change by one, p2 for more;
///  - potts: 0 for equal disparities, p2 for any change (the Potts model of Sect. 3.7);
///  - truncated_linear: min(p1 |f_p - f_q|, p2), slope p1 truncated at p2 ("linear truncated").
/// The penalties are in the units of the cost volume (Hamming counts for census).
enum class smoothness_model { sgm, potts, truncated_linear };

/// The default penalties suit the default 9 x 7 census (costs 0..62): chosen on the Middlebury
/// motorcycle pair from the grid p1 in {4, 7, 10, 14}, p2 in {40, 60, 90, 120, 160, 220}
/// (bench/bench_stereo --tune; see docs/stereo.md). Scale them with the cost range of other costs.
struct smoothness {
    smoothness_model model = smoothness_model::sgm;
    int p1 = 14;
    int p2 = 90;

    /// E_smooth for a disparity change of `delta`.
    [[nodiscard]] constexpr int penalty(int delta) const noexcept {
        const int a = delta < 0 ? -delta : delta;
        if (a == 0) return 0;
        switch (model) {
            case smoothness_model::sgm: return a == 1 ? p1 : p2;
            case smoothness_model::potts: return p2;
            case smoothness_model::truncated_linear: return std::min(p1 * a, p2);
        }
        return p2;
    }
};

/// Largest p2 (and p1): eight paths of at most 255 + p2 each must fit the 16-bit sums.
inline constexpr int max_sgm_penalty = 65535 / 8 - 255;

struct sgm_options {
    /// Scanline directions: 0 = no aggregation (local winner-takes-all), 1 = left to right only,
    /// 2 = both horizontal directions, 4 = plus vertical, 8 = plus the four diagonals.
    int paths = 8;
    smoothness smooth{};
    /// Parabola fit through the aggregated costs at d - 1, d, d + 1.
    bool subpixel = true;
    /// Left-right check: a pixel is invalid when the right image's disparity at x - d differs by
    /// more than this (Sect. 3.7's confidence check); negative switches the check off. The right
    /// disparity of right pixel x' is the best d among the left pixels that chose x' (as
    /// cv::StereoSGBM computes it).
    int left_right_max_difference = 1;
    /// Percent by which the best aggregated cost must beat every disparity more than one away,
    /// as cv::StereoSGBM's uniquenessRatio; 0 switches the test off.
    int uniqueness_ratio = 0;
};

namespace detail {
/// The buffers of one semi_global_matching call (see sgm_workspace); they only grow.
struct sgm_buffers {
    large_buffer<std::uint16_t> sums, totals;
    large_buffer<std::int16_t> paths;
    std::vector<int> minima, best, right_disparity;
    std::vector<unsigned> right_cost;
};
template <class T>
T* grown(large_buffer<T>& buffer, std::size_t count) {
    if (buffer.size() < count) buffer = large_buffer<T>(count);
    return buffer.get();
}
}  // namespace detail

/// Memory of semi_global_matching kept between calls by the caller: the 16-bit path-cost sums
/// of the first pass (2 bytes per cost-volume entry), the path costs of the previous row for each
/// direction, one row of summed costs and the selection's row buffers. Buffers only grow, so
/// matching frame after frame of one size allocates nothing after the first frame. A workspace is
/// used by one call at a time; results never depend on it.
class sgm_workspace {
public:
    /// Internal: the buffers, for the matching kernels.
    [[nodiscard]] detail::sgm_buffers& buffers() noexcept { return buffers_; }

private:
    detail::sgm_buffers buffers_;
};

namespace detail {

inline constexpr std::int16_t sgm_sentinel = 0x3fff;  // above every path cost (<= 255 + max penalty)

/// One direction r at one pixel p: its path costs L_r(p - r, .) at the previous pixel of the
/// path, min_k L_r(p - r, k), and where L_r(p, .) goes.
struct sgm_path {
    const std::int16_t* previous;
    int previous_minimum;
    std::int16_t* current;
};

/// What happens to the new path costs of a pixel: `store`: their sum goes to `sum_out` (the
/// first pass, into the sum volume); `total`: sum_in + their sum goes to sum_out (the second
/// pass, into the row of totals); `alone`: their sum (or the data cost when there are no paths)
/// goes to sum_out (a single pass).
enum class sgm_sums { store, total, alone };

/// Disparities [i, i + V::lanes) of sgm_pixel; `Tail`: lanes at and beyond `count` are
/// padding, set to the sentinel so that they never win a minimum.
template <class V, int Directions, sgm_sums Mode, bool Tail>
[[gnu::always_inline]] inline void sgm_block(int i, const std::uint8_t* c, const sgm_path* paths, const V* jump,
                                             const V* base, V* low, const V& p1, const std::uint16_t* sum_in,
                                             std::uint16_t* sum_out, int count) {
    const V cost = V::costs(c + i);
    V sum = V::splat(0);
    if constexpr (Mode == sgm_sums::total) sum = V::load_sum(sum_in + i);
    if constexpr (Directions == 0) sum = cost;
    for (int k = 0; k < Directions; ++k) {
        const std::int16_t* prev = paths[k].previous + i;
        const V t = V::min(V::min(V::load(prev), V::add(V::min(V::load(prev - 1), V::load(prev + 1)), p1)), jump[k]);
        V l = V::sub(V::add(cost, t), base[k]);
        if constexpr (Tail) l = V::tail(l, count - i, sgm_sentinel);
        V::store(paths[k].current + i, l);
        low[k] = V::min(low[k], l);
        sum = V::add(sum, l);
    }
    // Totals: padding above every real total (<= 8 (255 + max_sgm_penalty) < 65535), for first_minimum.
    if constexpr (Tail && Mode != sgm_sums::store) sum = V::tail(sum, count - i, 0xffff);
    if constexpr (Mode == sgm_sums::store) V::stream_sum(sum_out + i, sum);  // read again a pass later
    else V::store_sum(sum_out + i, sum);
}

/// Hirschmueller's recurrence (Sect. 3.7; Hirschmueller 2008, Eq. 13) at one pixel p for each
/// of `Directions` directions r, all disparities d of the pixel at once:
///   L_r(p, d) = C(p, d) + min(L_r(p - r, d), L_r(p - r, d +- 1) + p1, min_k L_r(p - r, k) + p2)
///               - min_k L_r(p - r, k),
/// with their sum over the directions handled as `Mode` says; minima[k] = min_d L_r(p, d).
/// previous[-1] and previous[count] (and the padding) must hold the sentinel.
template <class V, int Directions, sgm_sums Mode>
[[gnu::always_inline]] inline void sgm_pixel(const std::uint8_t* c, const sgm_path* paths, int* minima,
                                             const std::uint16_t* sum_in, std::uint16_t* sum_out, int count, int p1,
                                             int p2) {
    constexpr int n = Directions > 0 ? Directions : 1;
    V jump[n], base[n], low[n];
    for (int k = 0; k < Directions; ++k) {
        jump[k] = V::splat(paths[k].previous_minimum + p2);
        base[k] = V::splat(paths[k].previous_minimum);
        low[k] = V::splat(0x7fff);
    }
    const V vp1 = V::splat(p1);
    const int full = count / V::lanes * V::lanes;
    for (int i = 0; i < full; i += V::lanes)
        sgm_block<V, Directions, Mode, false>(i, c, paths, jump, base, low, vp1, sum_in, sum_out, count);
    if (full < count) sgm_block<V, Directions, Mode, true>(full, c, paths, jump, base, low, vp1, sum_in, sum_out, count);
    for (int k = 0; k < Directions; ++k) minima[k] = V::minimum(low[k]);
}

/// The truncated linear model min(p1 |d - d'|, p2): min_k (L(k) + p1 |d - k|) by a forward and
/// a backward distance-transform sweep into `out` (scalar). With it in place of L_r(p - r, .),
/// sgm_pixel's min over d and d +- 1 is this minimum (it is p1-Lipschitz) and the jump term
/// truncates at p2, so the same kernel runs every model.
inline void sgm_distance_transform(const std::int16_t* previous, std::int16_t* out, int count, int slope) {
    int running = previous[0];
    out[0] = static_cast<std::int16_t>(running);
    for (int i = 1; i < count; ++i) {
        running = std::min<int>(previous[i], running + slope);
        out[i] = static_cast<std::int16_t>(running);
    }
    for (int i = count - 2; i >= 0; --i) out[i] = static_cast<std::int16_t>(std::min<int>(out[i], out[i + 1] + slope));
}

inline void require_sgm_options(const sgm_options& o) {
    if (o.paths != 0 && o.paths != 1 && o.paths != 2 && o.paths != 4 && o.paths != 8)
        fail("semi_global_matching: paths = " + std::to_string(o.paths) + ", expected 0, 1, 2, 4 or 8");
    if (o.smooth.p1 < 0 || o.smooth.p2 < 0 || o.smooth.p1 > max_sgm_penalty || o.smooth.p2 > max_sgm_penalty)
        fail("semi_global_matching: penalties p1 = " + std::to_string(o.smooth.p1) + ", p2 = " +
             std::to_string(o.smooth.p2) + " must lie in [0, " + std::to_string(max_sgm_penalty) + "]");
    if (o.uniqueness_ratio < 0 || o.uniqueness_ratio >= 100)
        fail("semi_global_matching: uniqueness ratio " + std::to_string(o.uniqueness_ratio) + " must lie in [0, 100)");
}

/// Winner-takes-all over the summed costs of one row (Sect. 3.7), with sub-pixel refinement,
/// uniqueness and the left-right check; writes the disparities of row y.
inline void require_sgm_options(const cost_volume& costs, const sgm_options& o) {
    if (costs.empty()) fail("semi_global_matching: empty cost volume");
    require_sgm_options(o);
}

/// The shape of the data costs SGM runs on: width x height pixels, the disparities of `range`,
/// `padded` entries per pixel (range.count rounded up to cost_volume::lanes).
struct sgm_geometry {
    int width, height;
    disparity_range range;
    int padded;
};

/// The data costs of a cost volume, row by row (the costs of row y, pixel x at x * padded).
struct sgm_volume_rows {
    const cost_volume& volume;
    [[nodiscard]] const std::uint8_t* row(int y, bool /*first_pass*/) const noexcept { return volume.costs(0, y); }
};

template <class V>
[[gnu::always_inline]] inline void sgm_select_row(const std::uint16_t* row_sums, const sgm_geometry& g,
                                                  const sgm_options& o, float* out, std::vector<int>& best,
                                                  std::vector<int>& right_disparity, std::vector<unsigned>& right_cost) {
    const int width = g.width, count = g.range.count, padded = g.padded, m = g.range.min_disparity;
    std::fill(right_cost.begin(), right_cost.end(), 0xffffffffu);
    for (int x = 0; x < width; ++x) {
        const std::uint16_t* s = row_sums + static_cast<std::size_t>(x) * padded;
        const int i = V::first_minimum(s, count, (count + V::lanes - 1) / V::lanes * V::lanes);
        const unsigned minimum = s[i];
        const int d = m + i;
        best[static_cast<std::size_t>(x)] = -1;
        out[x] = invalid_disparity;
        if (x - d < 0) continue;  // no right pixel to match
        if (o.uniqueness_ratio > 0) {
            bool unique = true;
            for (int k = 0; k < count && unique; ++k)
                if (std::abs(k - i) > 1 && static_cast<unsigned>(s[k]) * (100u - static_cast<unsigned>(o.uniqueness_ratio)) <
                                               minimum * 100u)
                    unique = false;
            if (!unique) continue;
        }
        best[static_cast<std::size_t>(x)] = d;
        float value = static_cast<float>(d);
        if (o.subpixel && i > 0 && i + 1 < count) {
            const int a = s[i - 1], b = s[i], c = s[i + 1];
            const int denominator = a - 2 * b + c;
            if (denominator > 0) {
                const float offset = static_cast<float>(a - c) / static_cast<float>(2 * denominator);
                value += std::clamp(offset, -0.5f, 0.5f);
            }
        }
        out[x] = value;
        const int xr = x - d;
        if (minimum < right_cost[static_cast<std::size_t>(xr)]) {
            right_cost[static_cast<std::size_t>(xr)] = minimum;
            right_disparity[static_cast<std::size_t>(xr)] = d;
        }
    }
    if (o.left_right_max_difference >= 0)
        for (int x = 0; x < width; ++x) {
            const int d = best[static_cast<std::size_t>(x)];
            if (d < 0) continue;
            const int other = right_disparity[static_cast<std::size_t>(x - d)];
            if (std::abs(other - d) > o.left_right_max_difference) out[x] = invalid_disparity;
        }
}

/// The two passes of semi-global matching over a cost volume with lane type V (Sect. 3.7):
/// pass 1 runs top to bottom, each row left to right, along the directions left-to-right,
/// top, top-left and top-right, and stores the sum of their path costs per pixel and disparity;
/// pass 2 runs bottom to top, right to left, along the four opposite directions, adds their path
/// costs to the stored sums and selects each row's disparities from the totals. All directions of
/// a pass are computed together at each pixel, so its costs are loaded and its sums stored once.
/// With 0 or 1 paths there is one pass and no sum volume.
template <class V, class Rows>
struct sgm_run {
    const sgm_geometry g;
    Rows& source;
    const sgm_options& o;
    sgm_buffers& b;
    image_view<float> out;
    int w, h, count, padded, stride, p1, p2;
    bool linear;
    // Path-cost slots: 16 sentinel guards, then `padded` values; a slot's guards are the
    // previous slot's element [padded]. Row buffers [direction][parity] of w slots (+ a guard
    // slot), the horizontal direction's two slots, the start-of-path zeros, the distance
    // transforms of the truncated linear model.
    std::int16_t* rows[3][2];
    std::int16_t *horizontal, *zero, *scratch;
    int* row_minima[3][2];
    int horizontal_minimum[2];

    static constexpr int guard = 16;

    sgm_run(const sgm_geometry& geometry, Rows& row_source, const sgm_options& options, sgm_buffers& buffers,
            image_view<float> output)
        : g(geometry), source(row_source), o(options), b(buffers), out(output), w(geometry.width), h(geometry.height),
          count(geometry.range.count), padded(geometry.padded), stride(geometry.padded + guard),
          p1(options.smooth.model == smoothness_model::potts ? options.smooth.p2 : options.smooth.p1),
          p2(options.smooth.p2), linear(options.smooth.model == smoothness_model::truncated_linear) {
        const std::size_t row_slots = static_cast<std::size_t>(w) + 1;
        const std::size_t slots = 6 * row_slots + 3 + 2 + 5;
        std::int16_t* p = grown(b.paths, slots * static_cast<std::size_t>(stride) + guard);
        std::fill_n(p, slots * static_cast<std::size_t>(stride) + guard, sgm_sentinel);
        for (int k = 0; k < 3; ++k)
            for (int j = 0; j < 2; ++j) {
                rows[k][j] = p + guard;
                p += row_slots * static_cast<std::size_t>(stride);
            }
        horizontal = p + guard;
        p += 3 * static_cast<std::size_t>(stride);
        zero = p + guard;
        std::fill_n(zero, count, std::int16_t{0});
        p += 2 * static_cast<std::size_t>(stride);
        scratch = p + guard;
        b.minima.assign(6 * static_cast<std::size_t>(w), 0);
        for (int k = 0; k < 3; ++k)
            for (int j = 0; j < 2; ++j) row_minima[k][j] = b.minima.data() + static_cast<std::size_t>(2 * k + j) * w;
        b.best.resize(static_cast<std::size_t>(w));
        b.right_disparity.resize(static_cast<std::size_t>(w));
        b.right_cost.resize(static_cast<std::size_t>(w));
    }

    [[nodiscard]] std::int16_t* slot(std::int16_t* base, int x) const noexcept {
        return base + static_cast<std::ptrdiff_t>(x) * stride;
    }

    /// One row of one pass with `Directions` directions: 0 = none, 1 = horizontal, 2 = + vertical,
    /// 4 = + both diagonals. `forward`: left to right, the previous row above.
    template <int Directions, sgm_sums Mode>
    [[gnu::always_inline]] void row(int y, bool forward, bool first_row, std::uint16_t* sums) {
        constexpr int n = Directions > 0 ? Directions : 1;
        constexpr int offsets[3] = {0, -1, 1};  // columns of the previous row: vertical, diagonals
        const int parity = y & 1;
        const std::uint8_t* const cost_row = source.row(y, forward);
        for (int step = 0; step < w; ++step) {
            const int x = forward ? step : w - 1 - step;
            sgm_path paths[n];
            if constexpr (Directions >= 1) {
                const bool has = step > 0;
                paths[0] = {has ? slot(horizontal, (step - 1) & 1) : zero, has ? horizontal_minimum[(step - 1) & 1] : 0,
                            slot(horizontal, step & 1)};
            }
            for (int k = 1; k < Directions; ++k) {
                const int px = x + offsets[k - 1];
                const bool has = !first_row && px >= 0 && px < w;
                paths[k] = {has ? slot(rows[k - 1][parity ^ 1], px) : zero,
                            has ? row_minima[k - 1][parity ^ 1][px] : 0, slot(rows[k - 1][parity], x)};
            }
            if (linear)
                for (int k = 0; k < Directions; ++k) {
                    sgm_distance_transform(paths[k].previous, slot(scratch, k), count, o.smooth.p1);
                    paths[k].previous = slot(scratch, k);
                }
            int minima[n];
            const std::size_t at = (static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x)) * padded;
            const std::uint8_t* c = cost_row + static_cast<std::size_t>(x) * padded;
            std::uint16_t* row_total = b.totals.get() + static_cast<std::size_t>(x) * padded;
            if constexpr (Mode == sgm_sums::store)
                sgm_pixel<V, Directions, Mode>(c, paths, minima, nullptr, sums + at, count, p1, p2);
            else if constexpr (Mode == sgm_sums::total)
                sgm_pixel<V, Directions, Mode>(c, paths, minima, sums + at, row_total, count, p1, p2);
            else
                sgm_pixel<V, Directions, Mode>(c, paths, minima, nullptr, row_total, count, p1, p2);
            if constexpr (Directions >= 1) horizontal_minimum[step & 1] = minima[0];
            for (int k = 1; k < Directions; ++k) row_minima[k - 1][parity][x] = minima[k];
        }
    }

    template <sgm_sums Mode>
    [[gnu::always_inline]] void row_of(int directions, int y, bool forward, bool first_row, std::uint16_t* sums) {
        switch (directions) {
            case 0: row<0, sgm_sums::alone>(y, forward, first_row, sums); break;
            case 1: row<1, Mode>(y, forward, first_row, sums); break;
            case 2: row<2, Mode>(y, forward, first_row, sums); break;
            default: row<4, Mode>(y, forward, first_row, sums); break;
        }
    }

    [[gnu::always_inline]] void select(int y) {
        sgm_select_row<V>(b.totals.get(), g, o, out.row_ptr(y), b.best, b.right_disparity, b.right_cost);
    }

    [[gnu::always_inline]] void run() {
        const int directions = o.paths == 0 ? 0 : o.paths <= 2 ? 1 : o.paths == 4 ? 2 : 4;
        grown(b.totals, static_cast<std::size_t>(w) * padded);
        if (o.paths <= 1) {  // one pass, no sum volume
            for (int y = 0; y < h; ++y) {
                if (directions == 0) row<0, sgm_sums::alone>(y, true, y == 0, nullptr);
                else row<1, sgm_sums::alone>(y, true, y == 0, nullptr);
                select(y);
            }
            return;
        }
        std::uint16_t* sums = grown(b.sums, static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * padded);
        for (int y = 0; y < h; ++y) row_of<sgm_sums::store>(directions, y, true, y == 0, sums);
#if VIGIL_SIMD_X86
        _mm_sfence();  // the streamed sums are ordered before the second pass's loads
#endif
        for (int y = h - 1; y >= 0; --y) {
            row_of<sgm_sums::total>(directions, y, false, y == h - 1, sums);
            select(y);
        }
    }
};

/// The kernels: plain C++, SSE2, AVX2.
enum class sgm_kernel { portable, sse2, avx2 };

template <class Rows>
void sgm_portable(const sgm_geometry& g, Rows& rows, const sgm_options& o, sgm_buffers& b, image_view<float> out) {
    sgm_run<sgm_lanes1, Rows>(g, rows, o, b, out).run();
}
#if VIGIL_SIMD_X86
template <class Rows>
void sgm_sse2(const sgm_geometry& g, Rows& rows, const sgm_options& o, sgm_buffers& b, image_view<float> out) {
    sgm_run<sgm_lanes8, Rows>(g, rows, o, b, out).run();
}
template <class Rows>
[[VIGIL_TARGET_AVX2]] void sgm_avx2(const sgm_geometry& g, Rows& rows, const sgm_options& o, sgm_buffers& b,
                                    image_view<float> out) {
    sgm_run<sgm_lanes16, Rows>(g, rows, o, b, out).run();
}
#endif

/// The fastest kernel this CPU runs.
[[nodiscard]] inline sgm_kernel best_sgm_kernel() noexcept {
    if (cpu_has_avx2()) return sgm_kernel::avx2;
    return VIGIL_SIMD_X86 ? sgm_kernel::sse2 : sgm_kernel::portable;
}

/// SGM over the data costs that `rows` gives, row by row, into `out` (g's size), with `kernel`.
/// `rows.row(y, first_pass)` is called once per row and pass (first pass: y = 0, 1, ...; second
/// pass: y = h - 1, ..., 0) and must return that row's costs, valid until its next call.
template <class Rows>
void sgm_dispatch(const sgm_geometry& g, Rows& rows, const sgm_options& o, sgm_workspace& workspace,
                  image_view<float> out, sgm_kernel kernel) {
    require_sgm_options(o);
    if (out.width() != g.width || out.height() != g.height)
        fail("semi_global_matching: output is " + std::to_string(out.width()) + "x" + std::to_string(out.height()) +
             " but the costs are " + std::to_string(g.width) + "x" + std::to_string(g.height));
    switch (kernel) {
#if VIGIL_SIMD_X86
        case sgm_kernel::avx2:
            if (!cpu_has_avx2()) fail("semi_global_matching: the AVX2 kernel was requested but this CPU has no AVX2");
            sgm_avx2(g, rows, o, workspace.buffers(), out);
            return;
        case sgm_kernel::sse2: sgm_sse2(g, rows, o, workspace.buffers(), out); return;
#else
        case sgm_kernel::avx2:
        case sgm_kernel::sse2: fail("semi_global_matching: SIMD kernels are not compiled in (VIGIL_NO_SIMD or not x86)");
#endif
        case sgm_kernel::portable: sgm_portable(g, rows, o, workspace.buffers(), out); return;
    }
}

inline void semi_global_matching_impl(const cost_volume& costs, const sgm_options& o, sgm_workspace& workspace,
                                      image_view<float> out, sgm_kernel kernel) {
    require_sgm_options(costs, o);
    sgm_volume_rows rows{costs};
    sgm_dispatch({costs.width(), costs.height(), costs.range(), costs.padded_count()}, rows, o, workspace, out, kernel);
}

}  // namespace detail

/// Semi-global matching on a cost volume (left image as base) into `out` (the volume's size):
/// the disparity map, with invalid_disparity where the left-right check or the uniqueness test
/// failed or x - d < 0. Throws vigil::error for an empty volume, paths not in {0, 1, 2, 4, 8},
/// penalties outside [0, max_sgm_penalty] or an output of another size. Memory (in `workspace`,
/// kept for the next call): 2 bytes per volume entry for the summed costs of the first pass, and
/// the previous row's path costs of each direction. Runs the AVX2 kernel where the CPU has AVX2,
/// else SSE2 (x86-64) or plain C++; all give the same map.
inline void semi_global_matching(const cost_volume& costs, const sgm_options& options, sgm_workspace& workspace,
                                 image_view<float> out) {
    detail::semi_global_matching_impl(costs, options, workspace, out, detail::best_sgm_kernel());
}
[[nodiscard]] inline image<float> semi_global_matching(const cost_volume& costs, const sgm_options& options,
                                                       sgm_workspace& workspace) {
    detail::require_sgm_options(costs, options);
    image<float> disparity(costs.width(), costs.height());
    semi_global_matching(costs, options, workspace, disparity.view());
    return disparity;
}
[[nodiscard]] inline image<float> semi_global_matching(const cost_volume& costs, const sgm_options& options = {}) {
    sgm_workspace workspace;
    return semi_global_matching(costs, options, workspace);
}

/// Local matching: the winner-takes-all disparity of the raw costs (semi_global_matching with
/// paths = 0), for comparisons and for checking data costs on their own.
[[nodiscard]] inline image<float> winner_takes_all(const cost_volume& costs, bool subpixel = false,
                                                   int left_right_max_difference = -1) {
    sgm_options o;
    o.paths = 0;
    o.subpixel = subpixel;
    o.left_right_max_difference = left_right_max_difference;
    return semi_global_matching(costs, o);
}

}  // namespace vigil::inline VIGIL_ABI
