// vigil/geometry.hpp — the geometry layer: small fixed-size matrices, the pinhole camera
// (Sect. 3.5), canonical stereo geometry (Sect. 3.6), yaw/pitch/roll, and EPnP pose.
#pragma once

#include "vigil/core.hpp"
#include "vigil/geometry/camera.hpp"
#include "vigil/geometry/epnp.hpp"
#include "vigil/geometry/euler.hpp"
#include "vigil/geometry/matrix.hpp"
