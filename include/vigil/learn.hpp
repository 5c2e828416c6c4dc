// vigil/learn.hpp — the learn layer (Ch. 4): linear SVM (Sect. 4.2.1), HOG (Sect. 4.2.2),
// k-means (Sect. 4.3.1), Gaussian mixtures with EM (Sect. 4.3.2, only where Eigen is found),
// detection evaluation (Sect. 4.1) and SVG plots of its curves. The learn layer only, with the core
// pieces its functions take (image views, pixels, rectangles): colour, resizing, integral images
// come with vigil/core.hpp. With Eigen's headers (GMM) on top of all of core.hpp this umbrella
// would take more than the 3 s a header may cost to compile (docs/building.md).
#pragma once

#include "vigil/learn/evaluation.hpp"
#include "vigil/learn/hog.hpp"
#include "vigil/learn/kmeans.hpp"
#include "vigil/learn/svg_plot.hpp"
#include "vigil/learn/svm.hpp"
// gmm.hpp needs Eigen; it is part of the umbrella when Eigen's headers are on the include path.
#if __has_include(<Eigen/Core>)
#include "vigil/learn/gmm.hpp"
#endif
