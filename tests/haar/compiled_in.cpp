// The cascade compiled into the binary by tools/cascade_to_header (generated at build time by the
// block at the end of tests/CMakeLists.txt) equals the loaded one value for value and detects
// exactly what the loaded one and OpenCV detect.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <vigil/haar.hpp>

#include "test_data.hpp"
#if VIGIL_HAVE_COMPILED_CASCADE
#include "vigil_test_cascade.hpp"
#endif
#if VIGIL_HAVE_OPENCV
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/objdetect.hpp>
#endif

#if VIGIL_HAVE_COMPILED_CASCADE && VIGIL_HAVE_OPENCV
TEST_CASE("compiled-in cascade: same tables and same detections as the loaded XML") {
    using namespace vigil;
    const cascade compiled = vigil_cascades::frontalface_default::make();
    const cascade loaded = load_cascade(VIGIL_COMPILED_CASCADE_XML);
    CHECK(compiled == loaded);
    static_assert(vigil_cascades::frontalface_default::window == extent<int>{24, 24});
    static_assert(vigil_cascades::frontalface_default::stages.size() == 25);

    const auto photo = vigil_test::data_file("yale_faces_original/pgm/03_normal.pgm");
    if (!photo) return;
    const cv::Mat grey = cv::imread(photo->string(), cv::IMREAD_GRAYSCALE);
    REQUIRE_FALSE(grey.empty());
    const image_view<const gray8> view(grey.data, grey.cols, grey.rows, byte_stride(grey.step));
    detect_params p;
    p.min_neighbors = 0;
    const auto a = detect(compiled, view, p);
    CHECK(a == detect(loaded, view, p));
    cv::CascadeClassifier theirs(VIGIL_COMPILED_CASCADE_XML);
    cv::setNumThreads(1);
    std::vector<cv::Rect> r;
    theirs.detectMultiScale(grey, r, 1.1, 0, 0);
    std::vector<std::array<int, 4>> x, y;
    for (const auto& d : a) x.push_back({d.box.x, d.box.y, d.box.width, d.box.height});
    for (const auto& b : r) y.push_back({b.x, b.y, b.width, b.height});
    std::sort(x.begin(), x.end());
    std::sort(y.begin(), y.end());
    CHECK(x == y);
    CHECK_FALSE(x.empty());
}
#else
TEST_CASE("compiled-in cascade") { vigil_test::skipped("no compiled-in cascade (tools off, opencv-data or OpenCV missing)"); }
#endif
