// Tests of vigil::detector (vigil/haar/detect.hpp): a detector that keeps its workspace detects
// what OpenCV detects, call after call, whatever it detected before, and from its second call on
// frames of one size allocates nothing (counting_new.hpp counts the calling thread's allocations).
// Truth: cv::CascadeClassifier::detectMultiScale on the same images, computed here.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <string>
#include <vector>
#include <vigil/haar.hpp>

#include "counting_new.hpp"
#include "test_data.hpp"
#if VIGIL_HAVE_OPENCV
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#endif

using namespace vigil;

#if VIGIL_HAVE_OPENCV
namespace {

using boxes = std::vector<std::array<int, 5>>;

boxes sorted(const std::vector<detection>& d) {
    boxes out;
    for (const auto& x : d) out.push_back({x.box.x, x.box.y, x.box.width, x.box.height, x.neighbors});
    std::sort(out.begin(), out.end());
    return out;
}

/// OpenCV's detections, one thread, as sorted boxes with neighbour counts.
boxes opencv(cv::CascadeClassifier& c, const cv::Mat& grey, const detect_params& p) {
    std::vector<cv::Rect> r;
    std::vector<int> n;
    c.detectMultiScale(grey, r, n, p.scale_factor, p.min_neighbors, 0, cv::Size(p.min_size.width, p.min_size.height));
    boxes out;
    for (std::size_t i = 0; i < r.size(); ++i) out.push_back({r[i].x, r[i].y, r[i].width, r[i].height, n[i]});
    std::sort(out.begin(), out.end());
    return out;
}

image_view<const gray8> view_of(const cv::Mat& m) { return {m.data, m.cols, m.rows, byte_stride(m.step)}; }

}  // namespace

TEST_CASE("detector: the second call on a frame of the same size allocates nothing, and detects what OpenCV does") {
    const auto photo = vigil_test::data_file("dlib_faces_landmarks/2008_002470.jpg");
    const auto other = vigil_test::data_file("yale_faces_original/pgm/05_glasses.pgm");
    if (!photo || !other) return;
    const cv::Mat big = cv::imread(photo->string(), cv::IMREAD_GRAYSCALE);
    cv::Mat frame, second;
    cv::resize(big, frame, cv::Size(640, 480), 0, 0, cv::INTER_LINEAR);
    // A second frame of the same size (another scene), and a smaller one.
    cv::resize(cv::imread(other->string(), cv::IMREAD_GRAYSCALE), second, frame.size(), 0, 0, cv::INTER_LINEAR);
    const cv::Mat small = frame(cv::Rect(100, 50, 320, 240)).clone();
    cv::setNumThreads(1);
    // Stumps (Haar, LBP), trees (alt2: two nodes a tree), tilted features (eye tree eyeglasses).
    for (const char* file : {"opencv_cascades/haarcascades/haarcascade_frontalface_default.xml",
                             "opencv_cascades/haarcascades/haarcascade_frontalface_alt2.xml",
                             "opencv_cascades/haarcascades/haarcascade_eye_tree_eyeglasses.xml",
                             "opencv_cascades/lbpcascades/lbpcascade_frontalface_improved.xml"}) {
        const auto xml = vigil_test::data_file(file);
        if (!xml) continue;
        const cascade ours = load_cascade(xml->string());
        cv::CascadeClassifier theirs(xml->string());
        for (const bool simd : {true, false})
            for (const int neighbours : {0, 3}) {
                INFO(file << (simd ? " simd" : " portable") << " min_neighbors " << neighbours);
                detect_params p;
                p.scale_factor = 1.1;
                p.min_neighbors = neighbours;
                p.simd = simd;
                const boxes truth = opencv(theirs, frame, p), truth_second = opencv(theirs, second, p);
                const boxes truth_small = opencv(theirs, small, p);
                if (neighbours == 0) CHECK_FALSE((truth.empty() && truth_second.empty()));  // not vacuous
                detector d(ours);
                std::vector<detection> out;
                d.detect(view_of(frame), p, out);  // the first call allocates the workspace
                CHECK(sorted(out) == truth);
                const std::size_t first = vigil_test::allocations();
                d.detect(view_of(frame), p, out);  // the second: nothing
                CHECK(vigil_test::allocations() - first == 0);
                CHECK(sorted(out) == truth);
                // The second frame may have more raw windows (or detections) than the first: its call
                // may grow a list. Once both frames have been seen:
                d.detect(view_of(second), p, out);
                CHECK(sorted(out) == truth_second);
                std::size_t before = vigil_test::allocations();
                d.detect(view_of(frame), p, out);
                std::size_t allocated = vigil_test::allocations() - before;
                CHECK(allocated == 0);
                CHECK(sorted(out) == truth);
                before = vigil_test::allocations();
                d.detect(view_of(second), p, out);
                allocated = vigil_test::allocations() - before;
                CHECK(allocated == 0);
                CHECK(sorted(out) == truth_second);
                // A smaller frame fits in what the larger one left: still nothing allocated.
                before = vigil_test::allocations();
                d.detect(view_of(small), p, out);
                allocated = vigil_test::allocations() - before;
                CHECK(allocated == 0);
                CHECK(sorted(out) == truth_small);
                // And the results do not depend on what the detector saw before.
                d.detect(view_of(frame), p, out);
                CHECK(sorted(out) == truth);
                CHECK(d.detect(view_of(frame), p) == vigil::detect(ours, view_of(frame), p));
            }
    }
}

TEST_CASE("detector: a larger frame after a smaller one, ROI, threads, copies, and bad input") {
    const auto photo = vigil_test::data_file("dlib_faces_landmarks/2008_002470.jpg");
    const auto xml = vigil_test::data_file("opencv_cascades/haarcascades/haarcascade_frontalface_alt2.xml");
    if (!photo || !xml) return;
    const cv::Mat grey = cv::imread(photo->string(), cv::IMREAD_GRAYSCALE);
    cv::Mat vga;
    cv::resize(grey, vga, cv::Size(640, 480), 0, 0, cv::INTER_LINEAR);
    const cv::Mat crop = vga(cv::Rect(100, 50, 320, 240)).clone();
    const cascade ours = load_cascade(xml->string());
    cv::CascadeClassifier theirs(xml->string());
    cv::setNumThreads(1);
    detect_params p;
    p.min_neighbors = 3;
    detector d(ours);
    std::vector<detection> out;
    d.detect(view_of(crop), p, out);  // small first: the larger frame makes it grow (and recompile)
    CHECK(sorted(out) == opencv(theirs, crop, p));
    d.detect(view_of(vga), p, out);
    CHECK(sorted(out) == opencv(theirs, vga, p));
    // An ROI: OpenCV on the crop, shifted.
    p.roi = rect<int>{100, 50, 320, 240};
    d.detect(view_of(vga), p, out);
    boxes shifted = opencv(theirs, crop, p);
    for (auto& b : shifted) b[0] += 100, b[1] += 50;
    std::sort(shifted.begin(), shifted.end());
    CHECK(sorted(out) == shifted);
    p.roi.reset();
    // Two threads (and automatic): the single-threaded list, in the same order.
    const std::vector<detection> one = d.detect(view_of(vga), p);
    for (const int threads : {2, 0}) {
        p.threads = threads;
        CHECK(d.detect(view_of(vga), p) == one);
    }
    p.threads = 1;
    // A copy starts afresh and detects the same; a moved-to detector keeps working.
    detector copy = d;
    CHECK(copy.detect(view_of(vga), p) == one);
    detector moved = std::move(copy);
    CHECK(moved.detect(view_of(vga), p) == one);
    // Bad input: the free function's errors, and the output is left empty.
    detect_params bad;
    bad.scale_factor = 1.0;
    out = one;
    CHECK_THROWS_WITH(d.detect(view_of(vga), bad, out), Catch::Contains("scale_factor must be > 1"));
    CHECK(out.empty());
    detector empty{cascade_view{}};
    CHECK_THROWS_WITH(empty.detect(view_of(vga), p, out), Catch::Contains("the cascade is empty"));
}
#else
TEST_CASE("detector: OpenCV comparison") { vigil_test::skipped("OpenCV not installed"); }
#endif
