// Dynamic-programming stereo matching along scanlines (DPSM, Sect. 3.7): for every image row
// independently, the disparities d_0 .. d_{W-1} that minimise exactly
//     sum_x E_data(x, d_x) + sum_{x > 0} E_smooth(d_x, d_{x-1})
// (Eq. 3.21 restricted to one row, with the smoothness constraint), by a forward pass and
// backtracking (the Viterbi algorithm).
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/image.hpp"
#include "vigil/stereo/cost_volume.hpp"
#include "vigil/stereo/sgm.hpp"

namespace vigil::inline VIGIL_ABI {

/// The row-optimal disparity map (integer disparities as float). Pixels whose optimal disparity
/// has no right partner (x - d < 0) are invalid_disparity. Ties prefer keeping the previous
/// disparity, then the smaller one. Throws vigil::error for an empty volume or penalties outside
/// [0, max_sgm_penalty].
[[nodiscard]] inline image<float> scanline_dp(const cost_volume& costs, const smoothness& smooth = {}) {
    if (costs.empty()) fail("scanline_dp: empty cost volume");
    if (smooth.p1 < 0 || smooth.p2 < 0 || smooth.p1 > max_sgm_penalty || smooth.p2 > max_sgm_penalty)
        fail("scanline_dp: penalties p1 = " + std::to_string(smooth.p1) + ", p2 = " + std::to_string(smooth.p2) +
             " must lie in [0, " + std::to_string(max_sgm_penalty) + "]");
    const int w = costs.width(), h = costs.height(), n = costs.range().count, m = costs.range().min_disparity;
    image<float> out(w, h);
    // Accumulated energies of the previous and current pixel (64-bit: a row sums W costs), and for
    // every pixel and disparity the previous pixel's disparity on the best path (backpointer).
    std::vector<std::int64_t> previous(static_cast<std::size_t>(n)), current(static_cast<std::size_t>(n));
    std::vector<std::int64_t> forward(static_cast<std::size_t>(n));
    std::vector<int> forward_arg(static_cast<std::size_t>(n));
    std::vector<std::int32_t> back(static_cast<std::size_t>(w) * static_cast<std::size_t>(n));
    const std::int64_t p1 = smooth.p1, p2 = smooth.p2;
    for (int y = 0; y < h; ++y) {
        const std::uint8_t* c0 = costs.costs(0, y);
        for (int i = 0; i < n; ++i) previous[static_cast<std::size_t>(i)] = c0[i];
        for (int x = 1; x < w; ++x) {
            const std::uint8_t* c = costs.costs(x, y);
            std::int32_t* bp = back.data() + static_cast<std::size_t>(x) * n;
            int arg_min = 0;
            for (int i = 1; i < n; ++i)
                if (previous[static_cast<std::size_t>(i)] < previous[static_cast<std::size_t>(arg_min)]) arg_min = i;
            const std::int64_t min_prev = previous[static_cast<std::size_t>(arg_min)];
            if (smooth.model == smoothness_model::truncated_linear) {
                // min_k previous[k] + p1 |i - k| by two sweeps, keeping the arguments.
                for (int i = 0; i < n; ++i) {
                    forward[static_cast<std::size_t>(i)] = previous[static_cast<std::size_t>(i)];
                    forward_arg[static_cast<std::size_t>(i)] = i;
                }
                for (int i = 1; i < n; ++i)
                    if (forward[static_cast<std::size_t>(i - 1)] + p1 < forward[static_cast<std::size_t>(i)]) {
                        forward[static_cast<std::size_t>(i)] = forward[static_cast<std::size_t>(i - 1)] + p1;
                        forward_arg[static_cast<std::size_t>(i)] = forward_arg[static_cast<std::size_t>(i - 1)];
                    }
                for (int i = n - 2; i >= 0; --i)
                    if (forward[static_cast<std::size_t>(i + 1)] + p1 < forward[static_cast<std::size_t>(i)]) {
                        forward[static_cast<std::size_t>(i)] = forward[static_cast<std::size_t>(i + 1)] + p1;
                        forward_arg[static_cast<std::size_t>(i)] = forward_arg[static_cast<std::size_t>(i + 1)];
                    }
                for (int i = 0; i < n; ++i) {
                    std::int64_t best = forward[static_cast<std::size_t>(i)];
                    int arg = forward_arg[static_cast<std::size_t>(i)];
                    if (min_prev + p2 < best) best = min_prev + p2, arg = arg_min;
                    current[static_cast<std::size_t>(i)] = c[i] + best;
                    bp[i] = arg;
                }
            } else {
                const std::int64_t near = smooth.model == smoothness_model::potts ? p2 : p1;
                for (int i = 0; i < n; ++i) {
                    std::int64_t best = previous[static_cast<std::size_t>(i)];
                    int arg = i;
                    if (i > 0 && previous[static_cast<std::size_t>(i - 1)] + near < best)
                        best = previous[static_cast<std::size_t>(i - 1)] + near, arg = i - 1;
                    if (i + 1 < n && previous[static_cast<std::size_t>(i + 1)] + near < best)
                        best = previous[static_cast<std::size_t>(i + 1)] + near, arg = i + 1;
                    if (min_prev + p2 < best) best = min_prev + p2, arg = arg_min;
                    current[static_cast<std::size_t>(i)] = c[i] + best;
                    bp[i] = arg;
                }
            }
            std::swap(previous, current);
        }
        int i = 0;
        for (int k = 1; k < n; ++k)
            if (previous[static_cast<std::size_t>(k)] < previous[static_cast<std::size_t>(i)]) i = k;
        float* row = out.view().row_ptr(y);
        for (int x = w - 1; x >= 0; --x) {
            const int d = m + i;
            row[x] = x - d >= 0 ? static_cast<float>(d) : invalid_disparity;
            if (x > 0) i = back[static_cast<std::size_t>(x) * n + static_cast<std::size_t>(i)];
        }
    }
    return out;
}

}  // namespace vigil::inline VIGIL_ABI
