// Shared by the cascade fuzz targets: a cascade that loads must also be safe to run, so it is
// evaluated over a small fixed image with every window kept (no grouping to hide a bad one).
#pragma once

#include <vigil/core/image.hpp>
#include <vigil/haar/detect.hpp>

namespace vigil_fuzz {

inline void run_cascade(const vigil::cascade& c) {
    static const vigil::image<vigil::gray8> probe = [] {
        vigil::image<vigil::gray8> g(48, 40);
        for (int y = 0; y < g.height(); ++y)
            for (int x = 0; x < g.width(); ++x) g(x, y) = static_cast<vigil::gray8>((x * 37 + y * 11) ^ (x * y));
        return g;
    }();
    vigil::detect_params params;
    params.scale_factor = 1.25;
    params.min_neighbors = 0;
    (void)vigil::detect(c, probe.cview(), params);
}

}  // namespace vigil_fuzz
