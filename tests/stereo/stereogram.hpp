// Random-dot stereograms whose disparity is known exactly, for the matcher's tests (tests/stereo
// and tests/allocation).
#pragma once

#include <vigil/core/image.hpp>
#include <vigil/stereo/disparity.hpp>

#include "test_images.hpp"

namespace vigil_test {

// A random-dot stereogram with constant disparity d: right(x', y) = left(x' + d, y) where that
// exists, random elsewhere, so every left pixel x >= d has the true disparity d.
inline vigil::image<vigil::gray8> shifted(const vigil::image<vigil::gray8>& left, int d, unsigned seed) {
    vigil::image<vigil::gray8> right = random_image(left.width(), left.height(), seed);
    for (int y = 0; y < left.height(); ++y)
        for (int x = 0; x + d < left.width(); ++x) right(x, y) = left(x + d, y);
    return right;
}

// Share of the pixels x in [d + margin, w - margin), y in [margin, h - margin) whose disparity is
// exactly d (the truth of the stereogram).
inline double exact_share(vigil::image_view<const float> disparity, int d, int margin) {
    int good = 0, all = 0;
    for (int y = margin; y < disparity.height() - margin; ++y)
        for (int x = d + margin; x < disparity.width() - margin; ++x) {
            ++all;
            const float v = disparity(x, y);
            good += vigil::is_valid_disparity(v) && v == static_cast<float>(d);
        }
    return static_cast<double>(good) / all;
}

}  // namespace vigil_test
