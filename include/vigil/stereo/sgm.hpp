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

/// Memory of semi_global_matching kept between calls by the caller (the 16-bit path-cost sums,
/// 2 bytes per cost-volume entry): matching frame after frame then allocates nothing. A
/// workspace is used by one call at a time; results never depend on it.
class sgm_workspace {
public:
    /// The sums buffer, grown to at least `count` entries.
    [[nodiscard]] std::uint16_t* sums(std::size_t count) {
        if (sums_.size() < count) sums_ = detail::large_buffer<std::uint16_t>(count);
        return sums_.get();
    }

private:
    detail::large_buffer<std::uint16_t> sums_;
};

namespace detail {

inline constexpr std::int16_t sgm_sentinel = 0x3fff;  // above every path cost (<= 255 + max penalty)

/// Path costs of one pixel: `padded` values with 8 guard values on each side, all sentinel.
struct sgm_layout {
    int count;
    int padded;
    [[nodiscard]] int stride() const noexcept { return padded + 16; }
    static constexpr int offset = 8;
};

/// One step of Hirschmueller's recurrence for the sgm / potts models:
/// out[i] = C[i] + min(prev[i], prev[i-1] + p1, prev[i+1] + p1, minprev + p2) - minprev,
/// sum[i] (+)= out[i]; returns min_i out[i]. prev[-1] and prev[count] must be sentinels.
template <bool Simd, bool Accumulate>
inline int sgm_step(const std::uint8_t* c, const std::int16_t* prev, int minprev, std::int16_t* out,
                    std::uint16_t* sum, int count, int p1, int p2) {
#if VIGIL_SIMD_X86
    if constexpr (Simd) {
        const __m128i zero = _mm_setzero_si128();
        const __m128i vp1 = _mm_set1_epi16(static_cast<short>(p1));
        const __m128i vjump = _mm_set1_epi16(static_cast<short>(minprev + p2));
        const __m128i vminprev = _mm_set1_epi16(static_cast<short>(minprev));
        __m128i vmin = _mm_set1_epi16(0x7fff);
        const auto block = [&](int i) {
            const __m128i cc = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(c + i)), zero);
            const __m128i p = _mm_loadu_si128(reinterpret_cast<const __m128i*>(prev + i));
            const __m128i pm = _mm_loadu_si128(reinterpret_cast<const __m128i*>(prev + i - 1));
            const __m128i pp = _mm_loadu_si128(reinterpret_cast<const __m128i*>(prev + i + 1));
            const __m128i t = _mm_min_epi16(_mm_min_epi16(p, _mm_adds_epi16(_mm_min_epi16(pm, pp), vp1)), vjump);
            return _mm_sub_epi16(_mm_add_epi16(cc, t), vminprev);
        };
        const auto store = [&](int i, __m128i l) {
            _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), l);
            __m128i* s = reinterpret_cast<__m128i*>(sum + i);
            if constexpr (Accumulate)
                _mm_storeu_si128(s, _mm_adds_epu16(_mm_loadu_si128(s), l));
            else
                _mm_storeu_si128(s, l);
            vmin = _mm_min_epi16(vmin, l);
        };
        const int full = count & ~7;
        for (int i = 0; i < full; i += 8) store(i, block(i));
        if (full < count) {  // lanes at and beyond `count` stay sentinels
            const __m128i lane = _mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7);
            const __m128i beyond = _mm_cmpgt_epi16(lane, _mm_set1_epi16(static_cast<short>(count - full - 1)));
            const __m128i l = block(full);
            store(full, _mm_or_si128(_mm_and_si128(beyond, _mm_set1_epi16(sgm_sentinel)), _mm_andnot_si128(beyond, l)));
        }
        vmin = _mm_min_epi16(vmin, _mm_srli_si128(vmin, 8));
        vmin = _mm_min_epi16(vmin, _mm_srli_si128(vmin, 4));
        vmin = _mm_min_epi16(vmin, _mm_srli_si128(vmin, 2));
        return static_cast<std::int16_t>(_mm_cvtsi128_si32(vmin) & 0xffff);
    }
#endif
    int best = std::numeric_limits<int>::max();
    for (int i = 0; i < count; ++i) {
        const int t = std::min({static_cast<int>(prev[i]), std::min<int>(prev[i - 1], prev[i + 1]) + p1, minprev + p2});
        const int l = c[i] + t - minprev;
        out[i] = static_cast<std::int16_t>(l);
        sum[i] = static_cast<std::uint16_t>(Accumulate ? std::min(65535, sum[i] + l) : l);
        best = std::min(best, l);
    }
    return best;
}

/// The same step for the truncated linear model min(p1 |d - d'|, p2): the inner minimum over all
/// previous disparities by a forward and a backward distance-transform sweep (scalar).
inline int sgm_step_truncated_linear(const std::uint8_t* c, const std::int16_t* prev, int minprev, std::int16_t* out,
                                     std::uint16_t* sum, int count, bool accumulate, int slope, int truncation,
                                     int* scratch) {
    for (int i = 0; i < count; ++i) scratch[i] = prev[i];
    for (int i = 1; i < count; ++i) scratch[i] = std::min(scratch[i], scratch[i - 1] + slope);
    for (int i = count - 2; i >= 0; --i) scratch[i] = std::min(scratch[i], scratch[i + 1] + slope);
    int best = std::numeric_limits<int>::max();
    for (int i = 0; i < count; ++i) {
        const int l = c[i] + std::min(scratch[i], minprev + truncation) - minprev;
        out[i] = static_cast<std::int16_t>(l);
        sum[i] = static_cast<std::uint16_t>(accumulate ? std::min(65535, sum[i] + l) : l);
        best = std::min(best, l);
    }
    return best;
}

/// First index of the smallest of s[0 .. count).
template <bool Simd>
inline int first_minimum(const std::uint16_t* s, int count) {
    int i = 0, best = 0;
    unsigned best_value = 0xffffffffu;
#if VIGIL_SIMD_X86
    if constexpr (Simd) {
        if (count >= 8) {
            const __m128i flip = _mm_set1_epi16(static_cast<short>(0x8000));
            const __m128i eight = _mm_set1_epi16(8);
            __m128i vbest = _mm_set1_epi16(0x7fff), vindex = _mm_setzero_si128();
            __m128i current = _mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7);
            for (; i + 8 <= count; i += 8) {
                const __m128i v = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(s + i)), flip);
                const __m128i less = _mm_cmplt_epi16(v, vbest);
                vbest = _mm_min_epi16(v, vbest);
                vindex = _mm_or_si128(_mm_and_si128(less, current), _mm_andnot_si128(less, vindex));
                current = _mm_add_epi16(current, eight);
            }
            alignas(16) std::int16_t values[8], indices[8];
            _mm_store_si128(reinterpret_cast<__m128i*>(values), _mm_xor_si128(vbest, flip));
            _mm_store_si128(reinterpret_cast<__m128i*>(indices), vindex);
            for (int k = 0; k < 8; ++k) {
                const unsigned v = static_cast<std::uint16_t>(values[k]);
                if (v < best_value || (v == best_value && indices[k] < best)) best_value = v, best = indices[k];
            }
        }
    }
#endif
    for (; i < count; ++i)
        if (s[i] < best_value) best_value = s[i], best = i;
    return best;
}

inline void require_sgm_options(const cost_volume& costs, const sgm_options& o) {
    if (costs.empty()) fail("semi_global_matching: empty cost volume");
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
template <bool Simd>
void sgm_select_row(const std::uint16_t* row_sums, int width, const cost_volume& costs, const sgm_options& o,
                    float* out, std::vector<int>& best, std::vector<int>& right_disparity,
                    std::vector<unsigned>& right_cost) {
    const int count = costs.range().count, padded = costs.padded_count(), m = costs.range().min_disparity;
    std::fill(right_cost.begin(), right_cost.end(), 0xffffffffu);
    for (int x = 0; x < width; ++x) {
        const std::uint16_t* s = row_sums + static_cast<std::size_t>(x) * padded;
        const int i = first_minimum<Simd>(s, count);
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

template <bool Simd>
image<float> semi_global_matching_impl(const cost_volume& costs, const sgm_options& o, sgm_workspace& workspace) {
    require_sgm_options(costs, o);
    const int w = costs.width(), h = costs.height(), count = costs.range().count, padded = costs.padded_count();
    const sgm_layout layout{count, padded};
    const std::size_t stride = static_cast<std::size_t>(layout.stride());
    const bool linear = o.smooth.model == smoothness_model::truncated_linear;
    const int p1 = o.smooth.model == smoothness_model::potts ? o.smooth.p2 : o.smooth.p1, p2 = o.smooth.p2;

    // Summed path costs S(p, d) of the first pass, all pixels (16 bits each).
    const std::size_t volume_size = static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * padded;
    std::uint16_t* const sums = workspace.sums(volume_size);
    const auto sum_at = [&](int x, int y) {
        return sums + (static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x)) * padded;
    };

    // Path-cost buffers: values at offset 8 of each pixel's block; guards and padding sentinel.
    const auto make_buffer = [&](int pixels) {
        return std::vector<std::int16_t>(static_cast<std::size_t>(pixels) * stride, sgm_sentinel);
    };
    std::vector<std::int16_t> zero = make_buffer(1);
    std::fill_n(zero.begin() + sgm_layout::offset, count, std::int16_t{0});
    const std::int16_t* zero_costs = zero.data() + sgm_layout::offset;
    const auto at = [&](std::vector<std::int16_t>& buffer, int x) { return buffer.data() + x * stride + sgm_layout::offset; };

    struct direction {
        int dx;  // previous pixel is (x - dx, y - dy), dy = +-1 for the row buffers
        std::vector<std::int16_t> previous, current;
        std::vector<int> previous_min, current_min;
    };
    std::vector<int> scratch(static_cast<std::size_t>(padded));
    const auto step = [&](const std::uint8_t* c, const std::int16_t* prev, int minprev, std::int16_t* out,
                          std::uint16_t* sum, bool accumulate) {
        if (linear) return sgm_step_truncated_linear(c, prev, minprev, out, sum, count, accumulate, p1, p2, scratch.data());
        return accumulate ? sgm_step<Simd, true>(c, prev, minprev, out, sum, count, p1, p2)
                          : sgm_step<Simd, false>(c, prev, minprev, out, sum, count, p1, p2);
    };
    const auto make_direction = [&](int dx) {
        return direction{dx, make_buffer(w), make_buffer(w), std::vector<int>(static_cast<std::size_t>(w)),
                         std::vector<int>(static_cast<std::size_t>(w))};
    };
    std::vector<std::int16_t> horizontal = make_buffer(2);
    int horizontal_min[2] = {0, 0};

    // Row directions of a pass: straight (dx = 0) for 4 paths, and the two diagonals for 8.
    const auto row_directions = [&]() {
        std::vector<direction> dirs;
        if (o.paths >= 4) dirs.push_back(make_direction(0));
        if (o.paths >= 8) {
            dirs.push_back(make_direction(1));
            dirs.push_back(make_direction(-1));
        }
        return dirs;
    };

    // Pass 1, top to bottom: left-to-right, top, top-left, top-right.
    {
        std::vector<direction> dirs = row_directions();
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                const std::uint8_t* c = costs.costs(x, y);
                std::uint16_t* s = sum_at(x, y);
                bool accumulate = false;
                if (o.paths == 0) {
                    for (int i = 0; i < count; ++i) s[i] = c[i];
                    continue;
                }
                {
                    const bool has = x > 0;
                    const std::int16_t* prev = has ? at(horizontal, (x - 1) & 1) : zero_costs;
                    horizontal_min[x & 1] = step(c, prev, has ? horizontal_min[(x - 1) & 1] : 0, at(horizontal, x & 1), s, false);
                    accumulate = true;
                }
                for (direction& dir : dirs) {
                    const int px = x - dir.dx;
                    const bool has = y > 0 && px >= 0 && px < w;
                    const std::int16_t* prev = has ? at(dir.previous, px) : zero_costs;
                    dir.current_min[static_cast<std::size_t>(x)] =
                        step(c, prev, has ? dir.previous_min[static_cast<std::size_t>(px)] : 0, at(dir.current, x), s, accumulate);
                }
            }
            for (direction& dir : dirs) {
                std::swap(dir.previous, dir.current);
                std::swap(dir.previous_min, dir.current_min);
            }
        }
    }

    // Pass 2, bottom to top: right-to-left, bottom, bottom-right, bottom-left; then selection.
    image<float> disparity(w, h);
    std::vector<int> best(static_cast<std::size_t>(w)), right_disparity(static_cast<std::size_t>(w));
    std::vector<unsigned> right_cost(static_cast<std::size_t>(w));
    {
        std::vector<direction> dirs = row_directions();
        for (int y = h - 1; y >= 0; --y) {
            if (o.paths >= 2) {
                for (int x = w - 1; x >= 0; --x) {
                    const std::uint8_t* c = costs.costs(x, y);
                    std::uint16_t* s = sum_at(x, y);
                    {
                        const bool has = x + 1 < w;
                        const std::int16_t* prev = has ? at(horizontal, (x + 1) & 1) : zero_costs;
                        horizontal_min[x & 1] =
                            step(c, prev, has ? horizontal_min[(x + 1) & 1] : 0, at(horizontal, x & 1), s, true);
                    }
                    for (direction& dir : dirs) {
                        const int px = x + dir.dx;
                        const bool has = y + 1 < h && px >= 0 && px < w;
                        const std::int16_t* prev = has ? at(dir.previous, px) : zero_costs;
                        dir.current_min[static_cast<std::size_t>(x)] =
                            step(c, prev, has ? dir.previous_min[static_cast<std::size_t>(px)] : 0, at(dir.current, x), s, true);
                    }
                }
                for (direction& dir : dirs) {
                    std::swap(dir.previous, dir.current);
                    std::swap(dir.previous_min, dir.current_min);
                }
            }
            sgm_select_row<Simd>(sum_at(0, y), w, costs, o, disparity.view().row_ptr(y), best, right_disparity, right_cost);
        }
    }
    return disparity;
}

}  // namespace detail

/// Semi-global matching on a cost volume (left image as base): the disparity map, float, with
/// invalid_disparity where the left-right check or the uniqueness test failed or x - d < 0.
/// Throws vigil::error for an empty volume, paths not in {0, 1, 2, 4, 8}, or penalties outside
/// [0, max_sgm_penalty]. Memory: 2 bytes per volume entry for the summed costs.
[[nodiscard]] inline image<float> semi_global_matching(const cost_volume& costs, const sgm_options& options,
                                                       sgm_workspace& workspace) {
    return detail::semi_global_matching_impl<detail::stereo_simd>(costs, options, workspace);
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
