// vigil/haar.hpp — Haar-like and LBP cascades (Sect. 4.2.3): features, cascades, the OpenCV XML
// loader, the compact vigil cascade format (.vgc), multi-scale detection identical to cv::CascadeClassifier, rectangle grouping.
#pragma once

#include "vigil/core.hpp"
#include "vigil/haar/binary.hpp"
#include "vigil/haar/cascade.hpp"
#include "vigil/haar/detect.hpp"
#include "vigil/haar/feature.hpp"
#include "vigil/haar/group.hpp"
#include "vigil/haar/load.hpp"
