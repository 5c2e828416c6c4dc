// Tests of vigil/haar/detect.hpp: determinism (1, 2 and 8 threads, repeated calls, calls in other
// orders, concurrent calls on one cascade), ROI and size limits against OpenCV on the same crop,
// evaluate_window against OpenCV's stage sum, and bad input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <thread>
#include <vigil/haar.hpp>

#include "reference.hpp"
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

struct fixture {
    std::string path;
    cascade ours;
    cv::Mat grey;   // a face photo
    cv::Mat other;  // a second image for the order test
    bool ok = false;
};

const fixture& data() {
    static const fixture f = [] {
        fixture out;
        const auto c = vigil_test::data_file("opencv_cascades/haarcascades/haarcascade_frontalface_alt2.xml");
        const auto a = vigil_test::data_file("yale_faces_original/pgm/02_normal.pgm");
        const auto b = vigil_test::data_file("yale_faces_original/pgm/05_glasses.pgm");
        if (!c || !a || !b) return out;
        out.path = c->string();
        out.ours = load_cascade(out.path);
        out.grey = cv::imread(a->string(), cv::IMREAD_GRAYSCALE);
        out.other = cv::imread(b->string(), cv::IMREAD_GRAYSCALE);
        out.ok = !out.grey.empty() && !out.other.empty();
        return out;
    }();
    return f;
}

image_view<const gray8> view_of(const cv::Mat& m) {
    return {m.data, m.cols, m.rows, byte_stride(m.step)};
}

std::vector<std::array<int, 5>> sorted(const std::vector<detection>& d) {
    std::vector<std::array<int, 5>> out;
    for (const auto& x : d) out.push_back({x.box.x, x.box.y, x.box.width, x.box.height, x.neighbors});
    std::sort(out.begin(), out.end());
    return out;
}
std::vector<std::array<int, 5>> sorted(const std::vector<cv::Rect>& r, const std::vector<int>& n, cv::Point shift = {}) {
    std::vector<std::array<int, 5>> out;
    for (std::size_t i = 0; i < r.size(); ++i) out.push_back({r[i].x + shift.x, r[i].y + shift.y, r[i].width, r[i].height, n[i]});
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace

TEST_CASE("detect: the shared reference detections are OpenCV's, and vigil's") {
    for (const auto& r : vigil_test::reference_detections()) {
        const auto image = vigil_test::data_file(r.image);
        const auto file = vigil_test::data_file(r.cascade);
        if (!image || !file) return;
        INFO(r.image << " " << r.cascade);
        const cv::Mat grey = cv::imread(image->string(), cv::IMREAD_GRAYSCALE);
        cv::CascadeClassifier theirs(file->string());
        std::vector<cv::Rect> rects;
        std::vector<int> neighbours;
        theirs.detectMultiScale(grey, rects, neighbours, r.scale_factor, r.min_neighbors, 0, cv::Size());
        CHECK(sorted(rects, neighbours) == r.boxes);
        detect_params p;
        p.scale_factor = r.scale_factor;
        p.min_neighbors = r.min_neighbors;
        CHECK(sorted(detect(load_cascade(*file), view_of(grey), p)) == r.boxes);
    }
}

TEST_CASE("detect: 1, 2 and 8 threads, repeated and reordered calls give the same rectangles") {
    const auto& f = data();
    if (!f.ok) return;
    detect_params p;
    p.scale_factor = 1.1;
    p.min_neighbors = 0;  // raw windows: the strictest comparison, order included
    const auto one = detect(f.ours, view_of(f.grey), p);
    REQUIRE_FALSE(one.empty());
    for (const int threads : {2, 8}) {
        p.threads = threads;
        CHECK(detect(f.ours, view_of(f.grey), p) == one);  // same order, not only the same set
    }
    p.threads = 1;
    p.simd = false;  // the scalar scanner gives the same list as the SIMD one
    CHECK(detect(f.ours, view_of(f.grey), p) == one);
    p.simd = true;
    const auto other = detect(f.ours, view_of(f.other), p);
    CHECK(detect(f.ours, view_of(f.grey), p) == one);
    CHECK(detect(f.ours, view_of(f.other), p) == other);
    // Many threads calling detect on one cascade at the same time.
    std::vector<std::vector<detection>> results(6);
    std::vector<std::thread> pool;
    for (std::size_t i = 0; i < results.size(); ++i)
        pool.emplace_back([&, i] { results[i] = detect(f.ours, view_of(i % 2 ? f.other : f.grey), p); });
    for (auto& t : pool) t.join();
    for (std::size_t i = 0; i < results.size(); ++i) CHECK(results[i] == (i % 2 ? other : one));
    // And the grouped result with threads equals OpenCV's.
    p.min_neighbors = 3;
    p.threads = 2;
    cv::CascadeClassifier theirs(f.path);
    std::vector<cv::Rect> r;
    std::vector<int> n;
    cv::setNumThreads(1);
    theirs.detectMultiScale(f.grey, r, n, 1.1, 3, 0);
    CHECK(sorted(detect(f.ours, view_of(f.grey), p)) == sorted(r, n));
}

TEST_CASE("detect: the scalar path, for trees and LBP stumps, as OpenCV") {
    // Trees of more than one node run on the scalar path only (haarcascade_eye_tree_eyeglasses:
    // two or three nodes a tree); with simd = false the LBP stumps take the scalar path too.
    const auto& f = data();
    if (!f.ok) return;
    cv::setNumThreads(1);
    for (const char* file : {"opencv_cascades/haarcascades/haarcascade_eye_tree_eyeglasses.xml",
                             "opencv_cascades/lbpcascades/lbpcascade_frontalface_improved.xml"}) {
        const auto xml = vigil_test::data_file(file);
        if (!xml) continue;
        const cascade ours = load_cascade(xml->string());
        cv::CascadeClassifier theirs(xml->string());
        for (const int neighbours : {0, 3}) {
            detect_params p;
            p.min_neighbors = neighbours;
            p.simd = false;
            std::vector<cv::Rect> r;
            std::vector<int> n;
            theirs.detectMultiScale(f.grey, r, n, 1.1, neighbours, 0);
            INFO(file << " min_neighbors " << neighbours);
            const auto found = detect(ours, view_of(f.grey), p);
            CHECK(sorted(found) == sorted(r, n));
            if (neighbours == 0) CHECK_FALSE(found.empty());  // raw windows: the comparison is not vacuous
        }
    }
}

TEST_CASE("detect: ROI, min_size and max_size as OpenCV on the same crop") {
    const auto& f = data();
    if (!f.ok) return;
    cv::CascadeClassifier theirs(f.path);
    cv::setNumThreads(1);
    const cv::Rect crop(40, 20, 220, 200);
    std::vector<cv::Rect> r;
    std::vector<int> n;
    theirs.detectMultiScale(f.grey(crop).clone(), r, n, 1.1, 2, 0);
    detect_params p;
    p.min_neighbors = 2;
    p.roi = rect<int>{crop.x, crop.y, crop.width, crop.height};
    const auto ours = detect(f.ours, view_of(f.grey), p);
    CHECK(sorted(ours) == sorted(r, n, {crop.x, crop.y}));
    for (const auto& d : ours) CHECK(p.roi->contains(d.box));

    theirs.detectMultiScale(f.grey, r, n, 1.15, 1, 0, cv::Size(60, 70), cv::Size(150, 150));
    detect_params q;
    q.scale_factor = 1.15;
    q.min_neighbors = 1;
    q.min_size = {60, 70};
    q.max_size = {150, 150};
    CHECK(sorted(detect(f.ours, view_of(f.grey), q)) == sorted(r, n));
}

TEST_CASE("detect: evaluate_window gives OpenCV's stage sum for a window-sized image") {
    const auto& f = data();
    if (!f.ok) return;
    cv::CascadeClassifier theirs(f.path);
    cv::setNumThreads(1);
    int passed = 0, compared = 0;
    // Every 20x20 window on a grid of the photo, evaluated alone: OpenCV's detectMultiScale3 on an
    // image the size of the window evaluates exactly that window and reports its last stage sum.
    // The photo shrunk so that its face is about window-sized, every window position.
    for (const int shrink : {5, 6, 7}) {
    cv::Mat small;
    cv::resize(f.grey, small, cv::Size(f.grey.cols / shrink, f.grey.rows / shrink), 0, 0, cv::INTER_AREA);
    for (int y = 0; y + 20 <= small.rows; ++y)
        for (int x = 0; x + 20 <= small.cols; ++x) {
            const cv::Mat win = small(cv::Rect(x, y, 20, 20)).clone();
            std::vector<cv::Rect> r;
            std::vector<int> levels;
            std::vector<double> weights;
            theirs.detectMultiScale(win, r, levels, weights, 1.1, 0, 0, cv::Size(), cv::Size(), true);
            std::vector<cv::Rect> accepted;
            theirs.detectMultiScale(win, accepted, 1.1, 0, 0);
            const window_result ours = evaluate_window(f.ours, view_of(small), {x, y});
            INFO(x << ", " << y);
            // OpenCV 4.6 reports only windows that pass every stage, with their last stage sum.
            REQUIRE(r.size() == accepted.size());
            CHECK(ours.passed == (accepted.size() == 1));
            if (ours.passed && r.size() == 1) {
                CHECK(ours.stage == static_cast<int>(f.ours.stages.size()) - 1);
                CHECK(ours.stage_sum == weights[0]);
            } else if (ours.stage >= 0) {
                CHECK(ours.stage_sum < static_cast<double>(f.ours.stages[static_cast<std::size_t>(ours.stage)].threshold));
            }
            passed += ours.passed;
            ++compared;
        }
    }
    CHECK(compared > 50);
    CHECK(passed > 0);
    const window_result flat = [&] {
        image<gray8> grey(20, 20, gray8{128});
        return evaluate_window(f.ours, grey.view(), {0, 0});
    }();
    CHECK_FALSE(flat.passed);
    CHECK(flat.stage == -1);  // rejected by the variance normalisation, before stage 0
}
#endif

TEST_CASE("detect: bad input gives an error or a documented empty result") {
    cascade c;
    c.kind = feature_kind::haar;
    c.window = {4, 4};
    c.stages = {{0, 1, -1.f}};
    c.trees = {{0, 1, 0}};
    c.nodes = {{0, 0.f, 0, -1}};
    c.leaves = {1.f, -1.f};
    c.haar_features = {make_feature(haar_shapes::edge_horizontal, 0, 0, {2, 4})};
    validate(c);
    image<gray8> img(16, 12);
    for (int y = 0; y < 12; ++y)
        for (int x = 0; x < 16; ++x) img(x, y) = static_cast<gray8>((x * 37 + y * 11) % 256);
    detect_params p;
    CHECK_NOTHROW(detect(c, img.view(), p));
    image<gray8> empty;
    CHECK_THROWS_AS(detect(c, empty.view(), p), vigil::error);
    CHECK_THROWS_AS(detect(cascade{}, img.view(), p), vigil::error);
    p.scale_factor = 1.0;
    CHECK_THROWS_AS(detect(c, img.view(), p), vigil::error);
    p.scale_factor = 1.1;
    p.threads = -1;
    CHECK_THROWS_AS(detect(c, img.view(), p), vigil::error);
    p.threads = 1;
    p.roi = rect<int>{10, 10, 10, 10};
    CHECK_THROWS_AS(detect(c, img.view(), p), vigil::error);
    p.roi.reset();
    // A window larger than the image: no pyramid level fits, the documented result is empty.
    image<gray8> tiny(3, 3, gray8{7});
    CHECK(detect(c, tiny.view(), p).empty());
    // max_size below the cascade window: also empty (OpenCV breaks out of its scale loop).
    p.max_size = {3, 3};
    CHECK(detect(c, img.view(), p).empty());
    CHECK_THROWS_AS(evaluate_window(c, img.view(), {14, 0}), vigil::error);
}
