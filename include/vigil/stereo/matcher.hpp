// A stereo matcher for video (Sect. 3.6-3.7): census data costs (Eq. 3.23-3.24) and semi-global
// matching, with every buffer kept between frames, so that a loop over frames of one size
// allocates nothing after the first frame (DESIGN.md, "No allocation per frame").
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
#include "vigil/stereo/sgm.hpp"

namespace vigil::inline VIGIL_ABI {

namespace detail {
/// The census costs of a pair row by row, for sgm_dispatch: SGM's first pass asks for row y,
/// which is then computed into row y of `volume` (so it is read from cache, not memory, by the
/// first pass); the second pass reads the volume. The costs are those of census_cost_volume,
/// entry for entry (the same census_cost_row).
class census_sgm_rows {
public:
    census_sgm_rows(image_view<const gray8> left, image_view<const gray8> right, const census_options& options,
                    cost_volume& volume, census_volume_buffers& b, census_kernel kernel)
        : b_(b), options_(options), volume_(volume), kernel_(kernel),
          left_rows_(left, options, b.left, options.comparison != census_comparison::binary, kernel),
          right_rows_(right, options, b.right, options.comparison != census_comparison::binary, kernel) {
        for (auto* v : {&b.ll, &b.lg, &b.sl, &b.sg, &b.rl, &b.rg}) v->resize(static_cast<std::size_t>(volume.width()));
    }

    const std::uint8_t* row(int y, bool first_pass) {
        if (first_pass) {
            left_rows_.row(y, b_.ll.data(), b_.lg.data());
            right_rows_.row(y, b_.sl.data(), b_.sg.data());
            std::reverse_copy(b_.sl.begin(), b_.sl.end(), b_.rl.begin());
            std::reverse_copy(b_.sg.begin(), b_.sg.end(), b_.rg.begin());
            census_cost_row(kernel_, b_.ll.data(), b_.lg.data(), b_.rl.data(), b_.rg.data(), volume_.costs(0, y),
                            volume_.width(), volume_.range(), volume_.padded_count(), options_.comparison,
                            options_.bits(), volume_.invalid_cost());
        }
        return volume_.costs(0, y);
    }

private:
    census_volume_buffers& b_;
    census_options options_;
    cost_volume& volume_;
    census_kernel kernel_;
    census_rows left_rows_, right_rows_;
};
}  // namespace detail

/// census_cost_volume + semi_global_matching as one object per camera stream, with the same
/// disparity map as those two: the census costs of a row are computed when SGM's first pass
/// reaches it, so that pass reads them from cache. It owns its buffers (the cost volume, 1 byte
/// per pixel and disparity; the first pass's 16-bit sums, 2 bytes; the census rows and the path
/// costs of a row) and the disparity map. Buffers grow to the largest frame seen and are never
/// given back; the map is reallocated only when the frame size changes. The result of a call never
/// depends on earlier calls. One call at a time per object (use one object per thread).
class census_sgm_matcher {
public:
    census_sgm_matcher() = default;
    explicit census_sgm_matcher(const census_options& census, const sgm_options& sgm = {})
        : census_(census), sgm_(sgm) {}

    /// Matches a rectified pair (left image as base) over `range`; returns the disparity map,
    /// valid until the next call (invalid_disparity where no disparity was found). Throws
    /// vigil::error as census_cost_volume and semi_global_matching do.
    image_view<const float> match(image_view<const gray8> left, image_view<const gray8> right, disparity_range range) {
        require_stereo_pair(left, right, range, "census_sgm_matcher::match");
        if (disparity_.width() != left.width() || disparity_.height() != left.height())
            disparity_ = image<float>(left.width(), left.height());
        match(left, right, range, disparity_.view());
        return disparity_.cview();
    }
    /// The same into the caller's map (of the images' size); the object's own map is untouched.
    void match(image_view<const gray8> left, image_view<const gray8> right, disparity_range range,
               image_view<float> out) {
        match(left, right, range, out, detail::best_census_kernel(), detail::best_sgm_kernel());
    }
    /// Internal (for the tests): match() with the given kernels.
    void match(image_view<const gray8> left, image_view<const gray8> right, disparity_range range,
               image_view<float> out, detail::census_kernel census_kernel, detail::sgm_kernel sgm_kernel) {
        require_stereo_pair(left, right, range, "census_sgm_matcher::match");
        detail::require_census_options(census_, "census_sgm_matcher::match");
        detail::require_census_kernel(census_kernel, "census_sgm_matcher::match");
        volume_.reshape_for_overwrite(left.width(), left.height(), range, static_cast<std::uint8_t>(census_.bits()));
        detail::census_sgm_rows rows(left, right, census_, volume_, buffers_, census_kernel);
        detail::sgm_dispatch({left.width(), left.height(), range, volume_.padded_count()}, rows, sgm_, sgm_workspace_, out,
                             sgm_kernel);
    }

    /// The census costs of the last call, every entry (as census_cost_volume gives them).
    [[nodiscard]] const cost_volume& costs() const noexcept { return volume_; }
    /// The map of the last match() that returned one (empty before).
    [[nodiscard]] image_view<const float> disparity() const noexcept { return disparity_.cview(); }
    [[nodiscard]] const census_options& census() const noexcept { return census_; }
    [[nodiscard]] const sgm_options& sgm() const noexcept { return sgm_; }
    void set_census(const census_options& o) noexcept { census_ = o; }
    void set_sgm(const sgm_options& o) noexcept { sgm_ = o; }

private:
    census_options census_{};
    sgm_options sgm_{};
    cost_volume volume_;
    detail::census_volume_buffers buffers_;
    sgm_workspace sgm_workspace_;
    image<float> disparity_;
};

}  // namespace vigil::inline VIGIL_ABI
