// The equivalence test of issue 3: vigil::detect against cv::CascadeClassifier::detectMultiScale
// (OpenCV 4.6, same process, same decoded grey image) on real images, with the seven cascades the
// book uses (frontal faces default / alt / alt2, eyes, LBP frontal face improved, two old-format
// vehicle cascades), scale factors 1.1 and 1.2, minimum neighbours 0 and 3. Truth: OpenCV's
// rectangles and neighbour counts; a difference in any rectangle fails the test. Every comparison
// runs vigil twice: the free function on the default path (AVX2 where the CPU has it) and a
// vigil::detector kept across the image's calls on the portable path (simd = false); both must
// equal OpenCV.
//
// Three sizes:
// - a representative subset (4 images, scale factor 1.2, with the detectMultiScale3 scores) in
//   every build;
// - a fixed sample in optimised builds (NDEBUG): every 12th image of the full list below (25
//   images, both scale factors, both neighbour values: 700 comparisons), what CI runs;
// - the full sweep (all images of dlib_faces_landmarks, yale_faces_original, kitti_object_sample,
//   udacity_highway_rear and 100 of extended_yale_b_cropped: 296 images, 8288 comparisons) only
//   when asked, with VIGIL_FULL_SWEEP=1 in the environment (scripts/bench does), or
//   -DVIGIL_FULL_SWEEP=1. Measured: about 35 min wall on a 2-core machine shared with other builds
//   (OpenCV 1600 s, vigil 680 s of that); the sample takes a twelfth.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>
#include <vigil/haar.hpp>

#include "test_data.hpp"
#if VIGIL_HAVE_OPENCV
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/objdetect.hpp>
#endif

#ifndef VIGIL_FULL_SWEEP
#define VIGIL_FULL_SWEEP 0
#endif

#if VIGIL_HAVE_OPENCV
namespace {

namespace fs = std::filesystem;
using box = std::array<int, 5>;  // x, y, width, height, neighbours

struct named_cascade {
    std::string name;
    vigil::cascade ours;
    cv::CascadeClassifier theirs;
};

std::vector<named_cascade>& cascades() {
    static std::vector<named_cascade> list = [] {
        std::vector<named_cascade> out;
        const char* files[] = {"opencv_cascades/haarcascades/haarcascade_frontalface_default.xml",
                               "opencv_cascades/haarcascades/haarcascade_frontalface_alt.xml",
                               "opencv_cascades/haarcascades/haarcascade_frontalface_alt2.xml",
                               "opencv_cascades/haarcascades/haarcascade_eye.xml",
                               "opencv_cascades/lbpcascades/lbpcascade_frontalface_improved.xml",
                               "vehicle_cascade_cars_xml/cars.xml",
                               "vehicle_cascade_vbajpai/haarout.xml"};
        for (const char* f : files) {
            const auto path = vigil_test::data_file(f);
            if (!path) continue;
            named_cascade c{fs::path(f).stem().string(), vigil::load_cascade(path->string()), {}};
            REQUIRE(c.theirs.load(path->string()));
            out.push_back(std::move(c));
        }
        return out;
    }();
    return list;
}

std::vector<fs::path> images_in(const std::string& folder, std::size_t limit = 100000, bool recursive = false) {
    std::vector<fs::path> out;
    const auto root = vigil_test::data_file(folder);
    if (!root) return out;
    const auto take = [&](const fs::path& p) {
        const auto ext = p.extension().string();
        if (ext == ".jpg" || ext == ".png" || ext == ".pgm") out.push_back(p);
    };
    if (recursive)
        for (const auto& e : fs::recursive_directory_iterator(*root)) take(e.path());
    else
        for (const auto& e : fs::directory_iterator(*root)) take(e.path());
    std::sort(out.begin(), out.end());
    if (out.size() > limit) {
        // An even spread over the set (every k-th file), not just the first subject.
        std::vector<fs::path> spread;
        for (std::size_t i = 0; i < limit; ++i) spread.push_back(out[i * out.size() / limit]);
        out = spread;
    }
    return out;
}

struct tally {
    int identical = 0, total = 0;
    std::map<std::string, std::pair<int, int>> per_cascade;
    double ours_ms = 0, theirs_ms = 0;
};

void compare_image(const fs::path& file, const std::vector<double>& factors, tally& t, int threads, bool scores = false) {
    const cv::Mat grey = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
    REQUIRE_FALSE(grey.empty());
    const vigil::image_view<const vigil::gray8> view(grey.data, grey.cols, grey.rows, vigil::byte_stride(grey.step));
    for (auto& c : cascades()) {
        // The portable eight-lane path (simd = false) through one detector for the image's four
        // calls: its kept workspace must not change a result.
        vigil::detector portable(c.ours);
        std::vector<vigil::detection> found_portable;
        for (const double sf : factors)
            for (const int mn : {0, 3}) {
                std::vector<cv::Rect> rects;
                std::vector<int> counts;
                const auto t0 = std::chrono::steady_clock::now();
                c.theirs.detectMultiScale(grey, rects, counts, sf, mn, 0);
                const auto t1 = std::chrono::steady_clock::now();
                vigil::detect_params p;
                p.scale_factor = sf;
                p.min_neighbors = mn;
                p.threads = threads;
                const auto found = vigil::detect(c.ours, view, p);
                const auto t2 = std::chrono::steady_clock::now();
                t.theirs_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
                t.ours_ms += std::chrono::duration<double, std::milli>(t2 - t1).count();
                std::vector<box> a, b;
                for (std::size_t i = 0; i < rects.size(); ++i)
                    a.push_back({rects[i].x, rects[i].y, rects[i].width, rects[i].height, counts[i]});
                for (const auto& d : found) b.push_back({d.box.x, d.box.y, d.box.width, d.box.height, d.neighbors});
                p.simd = false;
                portable.detect(view, p, found_portable);
                std::vector<box> b_portable;
                for (const auto& d : found_portable) b_portable.push_back({d.box.x, d.box.y, d.box.width, d.box.height, d.neighbors});
                std::sort(a.begin(), a.end());
                std::sort(b.begin(), b.end());
                std::sort(b_portable.begin(), b_portable.end());
                bool same = a == b && a == b_portable;
                if (scores && mn > 0) {
                    // detectMultiScale3: the same boxes with the largest last-stage sum per group.
                    std::vector<int> levels;
                    std::vector<double> weights;
                    c.theirs.detectMultiScale(grey, rects, levels, weights, sf, mn, 0, cv::Size(), cv::Size(), true);
                    std::vector<std::pair<std::array<int, 4>, double>> sa, sb;
                    for (std::size_t i = 0; i < rects.size(); ++i)
                        sa.push_back({{rects[i].x, rects[i].y, rects[i].width, rects[i].height}, weights[i]});
                    for (const auto& d : found) sb.push_back({{d.box.x, d.box.y, d.box.width, d.box.height}, d.score});
                    std::vector<std::pair<std::array<int, 4>, double>> sp;
                    for (const auto& d : found_portable) sp.push_back({{d.box.x, d.box.y, d.box.width, d.box.height}, d.score});
                    std::sort(sa.begin(), sa.end());
                    std::sort(sb.begin(), sb.end());
                    std::sort(sp.begin(), sp.end());
                    same = same && sa == sb && sa == sp;
                }
                ++t.total;
                t.identical += same;
                auto& pc = t.per_cascade[c.name];
                ++pc.second;
                pc.first += same;
                if (!same)
                    UNSCOPED_INFO(file.string() << " " << c.name << " sf " << sf << " mn " << mn << ": OpenCV " << a.size()
                                                << " boxes, vigil " << b.size() << ", portable " << b_portable.size());
            }
    }
}

void report(const char* label, const tally& t, double seconds) {
    std::cout << label << ": identical " << t.identical << "/" << t.total << " (OpenCV " << t.theirs_ms / 1000 << " s, vigil "
              << t.ours_ms / 1000 << " s, wall " << seconds << " s)\n";
    for (const auto& [name, counts] : t.per_cascade)
        std::cout << "  " << name << ": " << counts.first << "/" << counts.second << "\n";
}

}  // namespace

TEST_CASE("equivalence: a representative subset matches cv::CascadeClassifier exactly") {
    if (cascades().size() < 7) return;  // SKIPPED printed by data_file
    cv::setNumThreads(1);
    tally t;
    const auto start = std::chrono::steady_clock::now();
    // Small images in every build: two Yale faces (normal, glasses), one dlib photo, one Yale B crop.
    std::vector<fs::path> files;
    for (const auto& p : images_in("yale_faces_original/pgm"))
        if (p.filename() == "01_normal.pgm" || p.filename() == "07_glasses.pgm") files.push_back(p);
    for (const auto& p : images_in("dlib_faces_landmarks"))
        if (p.filename() == "2008_002470.jpg") files.push_back(p);
    const auto yale_b = images_in("extended_yale_b_cropped", 1, true);
    files.insert(files.end(), yale_b.begin(), yale_b.end());
    REQUIRE(files.size() == 4);
    for (const auto& f : files) compare_image(f, {1.2}, t, 1, true);
    report("subset", t, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    CHECK(t.identical == t.total);
}

namespace {

/// The full sweep's images, in a fixed order.
std::vector<fs::path> sweep_images() {
    std::vector<fs::path> files;
    for (const auto& folder : {"dlib_faces_landmarks", "yale_faces_original/pgm", "kitti_object_sample/image_2",
                               "udacity_highway_rear", "udacity_highway_rear/camera_cal"}) {
        const auto more = images_in(folder);
        files.insert(files.end(), more.begin(), more.end());
    }
    const auto yale_b = images_in("extended_yale_b_cropped", 100, true);
    files.insert(files.end(), yale_b.begin(), yale_b.end());
    return files;
}

void sweep(const char* label, const std::vector<fs::path>& files) {
    if (cascades().size() < 7) return;
    cv::setNumThreads(-1);  // OpenCV's default threads; the set of rectangles does not depend on them
    tally t;
    const auto start = std::chrono::steady_clock::now();
    for (const auto& f : files) compare_image(f, {1.1, 1.2}, t, 2);
    std::cout << files.size() << " images x " << cascades().size() << " cascades x 2 scale factors x 2 neighbour values\n";
    report(label, t, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    CHECK(t.identical == t.total);
}

bool full_sweep_requested() {
    const char* env = std::getenv("VIGIL_FULL_SWEEP");
    return env && *env ? std::string(env) != "0" : VIGIL_FULL_SWEEP;
}

}  // namespace

TEST_CASE("equivalence: a fixed sample of the full sweep, every 12th image (optimised builds)") {
#ifdef NDEBUG
    if (full_sweep_requested()) return;  // the full sweep below covers it
    const auto all = sweep_images();
    std::vector<fs::path> sample;
    for (std::size_t i = 0; i < all.size(); i += 12) sample.push_back(all[i]);
    sweep("sample (every 12th image)", sample);
#else
    vigil_test::skipped("the sampled cascade equivalence sweep runs in optimised builds (NDEBUG)");
#endif
}

TEST_CASE("equivalence: the full sweep over all listed images (VIGIL_FULL_SWEEP=1)") {
    if (!full_sweep_requested()) {
        vigil_test::skipped("full cascade equivalence sweep runs when asked: VIGIL_FULL_SWEEP=1 (scripts/bench)");
        return;
    }
    sweep("full sweep", sweep_images());
}
#else
TEST_CASE("equivalence: OpenCV comparison") { vigil_test::skipped("OpenCV not installed"); }
#endif
