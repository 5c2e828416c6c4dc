// The SSD data cost of Eq. 3.22: the sum of squared differences of two (2k+1) x (2k+1) windows,
// one at a time and as an 8-bit cost volume for the matchers.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/image.hpp"
#include "vigil/core/image_view.hpp"
#include "vigil/core/pixel.hpp"
#include "vigil/stereo/census.hpp"
#include "vigil/stereo/cost_volume.hpp"

namespace vigil::inline VIGIL_ABI {

/// Eq. 3.22 with the left image as base: sum over i, j in [-k, k] of
/// (L(x + i, y + j) - R(x - d + i, y + j))^2; window pixels outside an image replicate its border.
/// (x, y) must lie in the left image and x - d in the right one; throws vigil::error otherwise.
[[nodiscard]] inline std::int64_t ssd(image_view<const gray8> left, image_view<const gray8> right, int x, int y, int d,
                                      int radius) {
    require_stereo_pair(left, right, {0, 1}, "ssd");
    if (x < 0 || y < 0 || x >= left.width() || y >= left.height() || x - d < 0 || x - d >= right.width() || radius < 0)
        fail("ssd: pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") with disparity " + std::to_string(d) +
             " and radius " + std::to_string(radius) + " does not lie in both images");
    std::int64_t sum = 0;
    const auto at = [](image_view<const gray8> v, int u, int w) {
        return static_cast<int>(v(std::clamp(u, 0, v.width() - 1), std::clamp(w, 0, v.height() - 1)));
    };
    for (int j = -radius; j <= radius; ++j)
        for (int i = -radius; i <= radius; ++i) {
            const int diff = at(left, x + i, y + j) - at(right, x - d + i, y + j);
            sum += diff * diff;
        }
    return sum;
}

/// SSD as an 8-bit cost: min(255, SSD / (n * scale)) with n = (2 radius + 1)^2 window pixels,
/// i.e. the mean squared difference divided by `scale` and truncated at 255 (an RMS difference of
/// sqrt(255 scale), about 32 grey levels for the default scale 4, saturates).
struct ssd_options {
    int radius = 2;
    int scale = 4;
};

/// Cost volume of Eq. 3.22 costs between the left (base) and right images; disparities with
/// x - d < 0 get the largest cost 255. Throws vigil::error for empty or differently sized images,
/// a range that does not fit, radius outside [0, 10] or scale < 1.
[[nodiscard]] inline cost_volume ssd_cost_volume(image_view<const gray8> left, image_view<const gray8> right,
                                                 disparity_range range, const ssd_options& options = {}) {
    require_stereo_pair(left, right, range, "ssd_cost_volume");
    if (options.radius < 0 || options.radius > 10 || options.scale < 1)
        fail("ssd_cost_volume: radius " + std::to_string(options.radius) + " must lie in [0, 10] and scale " +
             std::to_string(options.scale) + " must be at least 1");
    const int k = options.radius, w = left.width(), h = left.height(), pw = w + 2 * k;
    const image<gray8> lp = detail::replicate_border(left, k, k), rp = detail::replicate_border(right, k, k);
    cost_volume volume(w, h, range, 255);
    const std::int64_t divisor = static_cast<std::int64_t>(2 * k + 1) * (2 * k + 1) * options.scale;
    // column[i][u]: for disparity min + i, the sum over the 2k+1 window rows of the squared
    // difference at padded column u of the left image (right column u - d), kept up to date row
    // by row: add the new bottom row, subtract the row that left the window.
    std::vector<std::int32_t> column(static_cast<std::size_t>(range.count) * pw, 0);
    std::vector<std::int32_t> prefix(static_cast<std::size_t>(pw) + 1);
    const auto add_row = [&](int padded_row, int sign) {
        const gray8* lr = lp.cview().row_ptr(padded_row);
        const gray8* rr = rp.cview().row_ptr(padded_row);
        for (int i = 0; i < range.count; ++i) {
            const int d = range.min_disparity + i;
            std::int32_t* c = column.data() + static_cast<std::size_t>(i) * pw;
            for (int u = d; u < pw; ++u) {
                const int diff = lr[u] - rr[u - d];
                c[u] += sign * diff * diff;
            }
        }
    };
    for (int j = 0; j < 2 * k; ++j) add_row(j, 1);
    for (int y = 0; y < h; ++y) {
        add_row(y + 2 * k, 1);
        for (int i = 0; i < range.count; ++i) {
            const int d = range.min_disparity + i;
            const std::int32_t* c = column.data() + static_cast<std::size_t>(i) * pw;
            prefix[0] = 0;
            for (int u = 0; u < pw; ++u) prefix[static_cast<std::size_t>(u) + 1] = prefix[static_cast<std::size_t>(u)] + c[u];
            // Left pixel x spans padded columns x .. x + 2k; valid when x - d >= 0.
            for (int x = d; x < w; ++x) {
                const std::int64_t s = prefix[static_cast<std::size_t>(x + 2 * k + 1)] - prefix[static_cast<std::size_t>(x)];
                volume.costs(x, y)[i] = static_cast<std::uint8_t>(std::min<std::int64_t>(255, s / divisor));
            }
        }
        add_row(y, -1);
    }
    return volume;
}

}  // namespace vigil::inline VIGIL_ABI
