// Working with disparity maps: the left-right consistency check of two maps, disparity -> depth
// (Sect. 3.6), filling invalid pixels, speckle removal, ground truth from PNG values and the
// bad-pixel rate against ground truth.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/image.hpp"
#include "vigil/core/image_view.hpp"
#include "vigil/geometry/camera.hpp"
#include "vigil/stereo/cost_volume.hpp"

namespace vigil::inline VIGIL_ABI {

/// Left-right check of two disparity maps: `left` holds, for left pixel x, the disparity d of its
/// match x - d in the right image; `right` holds, for right pixel x', the disparity d' of its
/// match x' + d' in the left image (both positive). A left pixel stays valid when
/// |d - right(round(x - d))| <= max_difference; otherwise (and when x - d leaves the image or the
/// right pixel is invalid) it becomes invalid_disparity. Returns the number of invalidated pixels.
inline std::size_t left_right_check(image_view<float> left, image_view<const float> right, float max_difference = 1) {
    require_same_size(left, right, "left_right_check");
    std::size_t removed = 0;
    for (int y = 0; y < left.height(); ++y) {
        float* l = left.row_ptr(y);
        const float* r = right.row_ptr(y);
        for (int x = 0; x < left.width(); ++x) {
            if (!is_valid_disparity(l[x])) continue;
            const long xr = std::lround(static_cast<double>(x) - static_cast<double>(l[x]));
            const bool ok = xr >= 0 && xr < left.width() && is_valid_disparity(r[xr]) &&
                            std::fabs(l[x] - r[xr]) <= max_difference;
            if (!ok) l[x] = invalid_disparity, ++removed;
        }
    }
    return removed;
}

/// Depth Zs = f b / (d + doffs) of every pixel (Sect. 3.6); invalid disparities and those with
/// d + doffs <= 0 give +infinity. `depth` must have the size of `disparity`.
inline void disparity_to_depth(image_view<const float> disparity, const canonical_stereo& rig, image_view<float> depth) {
    require_same_size(disparity, depth, "disparity_to_depth");
    for (int y = 0; y < disparity.height(); ++y) {
        const float* d = disparity.row_ptr(y);
        float* z = depth.row_ptr(y);
        for (int x = 0; x < disparity.width(); ++x)
            z[x] = is_valid_disparity(d[x]) ? static_cast<float>(rig.depth(d[x])) : std::numeric_limits<float>::infinity();
    }
}
[[nodiscard]] inline image<float> disparity_to_depth(image_view<const float> disparity, const canonical_stereo& rig) {
    image<float> depth(disparity.width(), disparity.height());
    disparity_to_depth(disparity, rig, depth.view());
    return depth;
}

/// Fills each invalid pixel with the smaller of the nearest valid disparities to its left and to
/// its right in the same row (the background, since occlusions belong to the farther surface);
/// rows without any valid pixel stay invalid. Returns the number of filled pixels.
inline std::size_t fill_invalid_disparities(image_view<float> disparity) {
    std::size_t filled = 0;
    std::vector<float> from_left(static_cast<std::size_t>(disparity.width()));
    for (int y = 0; y < disparity.height(); ++y) {
        float* d = disparity.row_ptr(y);
        float last = invalid_disparity;
        for (int x = 0; x < disparity.width(); ++x) {
            if (is_valid_disparity(d[x])) last = d[x];
            from_left[static_cast<std::size_t>(x)] = last;
        }
        last = invalid_disparity;
        for (int x = disparity.width() - 1; x >= 0; --x) {
            if (is_valid_disparity(d[x])) {
                last = d[x];
                continue;
            }
            const float a = from_left[static_cast<std::size_t>(x)], b = last;
            if (is_valid_disparity(a) || is_valid_disparity(b)) {
                d[x] = !is_valid_disparity(a) ? b : !is_valid_disparity(b) ? a : std::min(a, b);
                ++filled;
            }
        }
    }
    return filled;
}

/// Speckle removal (as cv::filterSpeckles): 4-connected regions of valid pixels whose neighbours
/// differ by at most `max_difference` are found by flood fill; regions of at most
/// `max_speckle_size` pixels become invalid_disparity (small blobs are mostly mismatches).
/// Returns the number of invalidated pixels. Throws vigil::error for a negative size or difference.
inline std::size_t remove_speckles(image_view<float> disparity, int max_speckle_size = 100, float max_difference = 2) {
    if (max_speckle_size < 0 || !(max_difference >= 0))
        fail("remove_speckles: size " + std::to_string(max_speckle_size) + " and difference " +
             std::to_string(max_difference) + " must not be negative");
    const int w = disparity.width(), h = disparity.height();
    std::vector<int> label(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
    std::vector<int> stack, region;
    std::size_t removed = 0;
    int next = 0;
    for (int y0 = 0; y0 < h; ++y0)
        for (int x0 = 0; x0 < w; ++x0) {
            const std::size_t i0 = static_cast<std::size_t>(y0) * w + static_cast<std::size_t>(x0);
            if (label[i0] || !is_valid_disparity(disparity(x0, y0))) continue;
            label[i0] = ++next;
            stack.assign(1, static_cast<int>(i0));
            region.clear();
            while (!stack.empty()) {
                const int i = stack.back();
                stack.pop_back();
                region.push_back(i);
                const int x = i % w, y = i / w;
                const float d = disparity(x, y);
                const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
                for (int k = 0; k < 4; ++k) {
                    if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h) continue;
                    const std::size_t j = static_cast<std::size_t>(ny[k]) * w + static_cast<std::size_t>(nx[k]);
                    const float e = disparity(nx[k], ny[k]);
                    if (label[j] || !is_valid_disparity(e) || std::fabs(e - d) > max_difference) continue;
                    label[j] = next;
                    stack.push_back(static_cast<int>(j));
                }
            }
            if (region.size() <= static_cast<std::size_t>(max_speckle_size))
                for (const int i : region) disparity(i % w, i / w) = invalid_disparity, ++removed;
        }
    return removed;
}

/// Ground-truth disparities stored as integers in a PNG (decode the PNG with vigil/io/image_file.hpp
/// or any reader): disparity = value / scale, and value 0 means unknown, returned as +infinity
/// (the PFM convention). Middlebury 2006 full size: 8-bit, scale 1 (third size: scale 3);
/// KITTI: 16-bit, scale 256. Throws vigil::error for a scale that is not positive.
template <class T>
    requires(std::is_same_v<T, std::uint8_t> || std::is_same_v<T, std::uint16_t>)
[[nodiscard]] image<float> decode_disparity(image_view<const T> values, float scale = 1) {
    if (!(scale > 0)) fail("decode_disparity: scale " + std::to_string(scale) + " must be positive");
    image<float> out(values.width(), values.height());
    for (int y = 0; y < values.height(); ++y) {
        const T* v = values.row_ptr(y);
        float* d = out.view().row_ptr(y);
        for (int x = 0; x < values.width(); ++x)
            d[x] = v[x] == 0 ? std::numeric_limits<float>::infinity() : static_cast<float>(v[x]) / scale;
    }
    return out;
}
template <class T>
    requires(std::is_same_v<T, std::uint8_t> || std::is_same_v<T, std::uint16_t>)
[[nodiscard]] image<float> decode_disparity(image_view<T> values, float scale = 1) {
    return decode_disparity(image_view<const T>(values), scale);
}

/// Counts of a disparity map against ground truth. A truth pixel is known when it is finite and
/// positive (Middlebury marks unknown pixels with +infinity in PFM files and with 0 in PNG files).
struct disparity_errors {
    std::size_t known = 0;    // known truth pixels compared
    std::size_t bad = 0;      // valid computed disparity with |d - truth| > threshold
    std::size_t missing = 0;  // invalid computed disparity at a known truth pixel
    double absolute_error_sum = 0;  // over the valid computed pixels

    /// The bad-pixel rate with missing pixels counted as bad (Middlebury's "all" convention).
    [[nodiscard]] double bad_rate() const noexcept {
        return known ? static_cast<double>(bad + missing) / static_cast<double>(known) : 0.0;
    }
    /// Bad pixels among the pixels that have a computed disparity.
    [[nodiscard]] double bad_rate_of_valid() const noexcept {
        const std::size_t valid = known - missing;
        return valid ? static_cast<double>(bad) / static_cast<double>(valid) : 0.0;
    }
    /// Share of known pixels with a computed disparity.
    [[nodiscard]] double density() const noexcept {
        return known ? static_cast<double>(known - missing) / static_cast<double>(known) : 0.0;
    }
    [[nodiscard]] double mean_absolute_error() const noexcept {
        const std::size_t valid = known - missing;
        return valid ? absolute_error_sum / static_cast<double>(valid) : 0.0;
    }
};

/// Compares `computed` with `truth` pixel by pixel at the bad-pixel threshold (1 and 2 px are the
/// usual ones). `border` pixels at each image edge are left out. Throws vigil::error for
/// different sizes or a negative threshold or border.
[[nodiscard]] inline disparity_errors compare_disparities(image_view<const float> computed, image_view<const float> truth,
                                                          float threshold, int border = 0) {
    require_same_size(computed, truth, "compare_disparities");
    if (!(threshold >= 0) || border < 0)
        fail("compare_disparities: threshold " + std::to_string(threshold) + " and border " + std::to_string(border) +
             " must not be negative");
    disparity_errors e;
    for (int y = border; y < truth.height() - border; ++y) {
        const float* c = computed.row_ptr(y);
        const float* t = truth.row_ptr(y);
        for (int x = border; x < truth.width() - border; ++x) {
            if (!(std::isfinite(t[x]) && t[x] > 0)) continue;
            ++e.known;
            if (!is_valid_disparity(c[x])) {
                ++e.missing;
                continue;
            }
            const double error = std::fabs(static_cast<double>(c[x]) - static_cast<double>(t[x]));
            e.absolute_error_sum += error;
            if (error > threshold) ++e.bad;
        }
    }
    return e;
}

}  // namespace vigil::inline VIGIL_ABI
