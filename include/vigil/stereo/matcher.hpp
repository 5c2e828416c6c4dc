// A stereo matcher for video (Sect. 3.6-3.7): census data costs (Eq. 3.23-3.24) and semi-global
// matching, with every buffer kept between frames, so that a loop over frames of one size
// allocates nothing after the first frame (DESIGN.md, "No allocation per frame").
#pragma once

#include <string>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/image.hpp"
#include "vigil/core/image_view.hpp"
#include "vigil/core/pixel.hpp"
#include "vigil/stereo/census.hpp"
#include "vigil/stereo/cost_volume.hpp"
#include "vigil/stereo/sgm.hpp"

namespace vigil::inline VIGIL_ABI {

/// census_cost_volume + semi_global_matching as one object per camera stream: it owns the cost
/// volume, the census and SGM workspaces and the disparity map. Buffers grow to the largest frame
/// seen and are never given back; the map is reallocated only when the frame size changes. The
/// result of a call never depends on earlier calls. One call at a time per object (use one object
/// per thread).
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
        census_cost_volume(left, right, range, census_, volume_, census_workspace_);
        semi_global_matching(volume_, sgm_, sgm_workspace_, out);
    }

    /// The map of the last match() that returned one (empty before).
    [[nodiscard]] image_view<const float> disparity() const noexcept { return disparity_.cview(); }
    /// The census costs of the last call.
    [[nodiscard]] const cost_volume& costs() const noexcept { return volume_; }
    [[nodiscard]] const census_options& census() const noexcept { return census_; }
    [[nodiscard]] const sgm_options& sgm() const noexcept { return sgm_; }
    void set_census(const census_options& o) noexcept { census_ = o; }
    void set_sgm(const sgm_options& o) noexcept { sgm_ = o; }

private:
    census_options census_{};
    sgm_options sgm_{};
    cost_volume volume_;
    census_workspace census_workspace_;
    sgm_workspace sgm_workspace_;
    image<float> disparity_;
};

}  // namespace vigil::inline VIGIL_ABI
