// vigil/stereo.hpp — the stereo layer (Sect. 3.6-3.7): SSD, census and mean-normalised census
// data costs, semi-global matching, scanline dynamic programming, left-right checks, depth and
// evaluation against ground truth.
#pragma once

#include "vigil/geometry.hpp"
#include "vigil/stereo/census.hpp"
#include "vigil/stereo/cost_volume.hpp"
#include "vigil/stereo/disparity.hpp"
#include "vigil/stereo/matcher.hpp"
#include "vigil/stereo/scanline_dp.hpp"
#include "vigil/stereo/sgm.hpp"
#include "vigil/stereo/ssd.hpp"
