// Speed of vigil's cascade detection against cv::CascadeClassifier::detectMultiScale (OpenCV 4.6)
// on bench/harness.hpp: same process, same decoded grey image, thread CPU time, interleaved batches
// of equal duration, outputs compared (boxes and neighbour counts, sorted). One thread on both sides
// (cv::setNumThreads(1), detect_params::threads = 1).
//
// Cases: frontal face default (SF 1.1 and 1.2), alt2 (a tree cascade: two nodes a tree), LBP
// frontal face improved on the VGA resize of a photo; the eye cascade on a 200x200 face crop;
// cars.xml on a 640x360 highway frame. Each vigil contender is one of
//   detect AVX2 / detect portable       the free function vigil::detect (a fresh workspace a call)
//   detector AVX2 / detector portable   one vigil::detector kept across the calls (a video loop)
// with `portable` the path of detect_params::simd = false (the eight-lane scanner in the
// baseline instruction set, detail/scan_portable.hpp). --fresh adds one call per new process.
//
//   bench_cascade [--case NAME] [--fresh] [--batches N] [--batch-seconds S] [photo]
#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>
#include <string>
#include <tuple>
#include <vector>
#include <vigil/haar.hpp>

#include "harness.hpp"

#if VIGIL_HAVE_OPENCV
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "cascade_photo.hpp"

namespace {

using boxes = std::vector<std::array<int, 5>>;

boxes sorted(const std::vector<cv::Rect>& r, const std::vector<int>& n) {
    boxes out;
    for (std::size_t i = 0; i < r.size(); ++i) out.push_back({r[i].x, r[i].y, r[i].width, r[i].height, n[i]});
    std::sort(out.begin(), out.end());
    return out;
}
boxes sorted(const std::vector<vigil::detection>& d) {
    boxes out;
    for (const auto& x : d) out.push_back({x.box.x, x.box.y, x.box.width, x.box.height, x.neighbors});
    std::sort(out.begin(), out.end());
    return out;
}

/// A 200x200 crop around the largest face OpenCV's default cascade finds (ties: the top-left one;
/// not the last found, whose place in OpenCV's list changes with its threads).
cv::Mat face_crop(const cv::Mat& vga, const std::string& haar) {
    cv::CascadeClassifier face(haar + "haarcascade_frontalface_default.xml");
    std::vector<cv::Rect> f;
    face.detectMultiScale(vga, f, 1.1, 3, 0, cv::Size(60, 60));
    cv::Rect best;
    for (const auto& r : f)
        if (r.width >= 60 && std::make_tuple(r.area(), -r.y, -r.x) > std::make_tuple(best.area(), -best.y, -best.x)) best = r;
    if (best.area() == 0) best = cv::Rect(220, 140, 200, 200);
    const int cx = std::clamp(best.x + best.width / 2 - 100, 0, vga.cols - 200);
    const int cy = std::clamp(best.y + best.height / 2 - 100, 0, vga.rows - 200);
    cv::Mat crop;
    cv::resize(vga(cv::Rect(cx, cy, std::min(200, best.width + 40), std::min(200, best.height + 40))), crop, cv::Size(200, 200));
    return crop;
}

/// Everything a case's contenders share; built once per case (and once in each fresh process).
struct setup {
    cv::CascadeClassifier theirs;
    vigil::cascade ours;
    cv::Mat image;
    vigil::image_view<const vigil::gray8> view;
    double scale_factor = 1.1;
    int min_size = 24;
    std::vector<cv::Rect> cv_boxes;
    std::vector<int> cv_neighbours;
    std::array<std::vector<vigil::detection>, 4> found;
    std::vector<vigil::detector> detectors;  // AVX2, portable: each keeps its own workspace
};

}  // namespace

int main(int argc, char** argv) {
    vigil_bench::harness h(argc, argv, "bench_cascade: vigil::detect / vigil::detector vs cv::CascadeClassifier::detectMultiScale, 1 thread");
    const std::string data = VIGIL_DATA_DEFAULT;
    const std::string photo = h.arguments().empty() ? vigil_test::cascade_photo_path(data) : h.arguments().front();
    const std::string haar = data + "/opencv_cascades/haarcascades/";
    const std::string lbp = data + "/opencv_cascades/lbpcascades/";
    cv::setNumThreads(1);

    struct spec {
        const char* name;
        std::string cascade;
        int image;  // 0: the VGA photo, 1: the face crop, 2: the highway frame
        double scale_factor;
        int min_size;
    };
    const std::vector<spec> specs = {
        {"face default VGA sf1.1 min24", haar + "haarcascade_frontalface_default.xml", 0, 1.1, 24},
        {"face default VGA sf1.2 min24", haar + "haarcascade_frontalface_default.xml", 0, 1.2, 24},
        {"face alt2 (trees) VGA sf1.1 min24", haar + "haarcascade_frontalface_alt2.xml", 0, 1.1, 24},
        {"eye 200x200 crop sf1.1 min20", haar + "haarcascade_eye.xml", 1, 1.1, 20},
        {"LBP improved VGA sf1.1 min45", lbp + "lbpcascade_frontalface_improved.xml", 0, 1.1, 45},
        {"cars.xml highway 640x360 sf1.1", data + "/vehicle_cascade_cars_xml/cars.xml", 2, 1.1, 0},
    };
    for (const spec& sp : specs)
        h.add(sp.name, [&, sp] {
            vigil_bench::bench_case c;
            auto s = std::make_shared<setup>();
            const cv::Mat vga = vigil_test::vga_grey(photo);
            if (sp.image == 0) s->image = vga;
            else if (sp.image == 1) s->image = face_crop(vga, haar);
            else {
                const cv::Mat road = cv::imread(data + "/udacity_highway_rear/test1.jpg", cv::IMREAD_GRAYSCALE);
                if (!road.empty()) cv::resize(road, s->image, cv::Size(640, 360), 0, 0, cv::INTER_LINEAR);
            }
            if (s->image.empty() || !s->theirs.load(sp.cascade)) {
                c.note = "SKIPPED: missing input";
                return c;
            }
            s->ours = vigil::load_cascade(sp.cascade);
            s->view = {s->image.data, s->image.cols, s->image.rows, vigil::byte_stride(s->image.step)};
            s->scale_factor = sp.scale_factor;
            s->min_size = sp.min_size;
            s->detectors.emplace_back(s->ours);
            s->detectors.emplace_back(s->ours);
            const auto params = [s](bool simd) {
                vigil::detect_params p;
                p.scale_factor = s->scale_factor;
                p.min_neighbors = 3;
                p.min_size = {s->min_size, s->min_size};
                p.threads = 1;
                p.simd = simd;
                return p;
            };
            c.peer = {"OpenCV", [s] {
                          s->theirs.detectMultiScale(s->image, s->cv_boxes, s->cv_neighbours, s->scale_factor, 3, 0,
                                                     cv::Size(s->min_size, s->min_size));
                      }};
            const vigil::detect_params avx2 = params(true), portable = params(false);
            c.ours = {
                {"detect AVX2", [s, avx2] { s->found[0] = vigil::detect(s->ours, s->view, avx2); }},
                {"detector AVX2", [s, avx2] { s->detectors[0].detect(s->view, avx2, s->found[1]); }},
                {"detect portable", [s, portable] { s->found[2] = vigil::detect(s->ours, s->view, portable); }},
                {"detector portable", [s, portable] { s->detectors[1].detect(s->view, portable, s->found[3]); }},
            };
            c.outputs = [s] {
                const boxes truth = sorted(s->cv_boxes, s->cv_neighbours);
                for (const auto& f : s->found)
                    if (sorted(f) != truth) return std::string("DIFFERENT");
                return "identical, " + std::to_string(truth.size()) + " boxes";
            };
            return c;
        });
    return h.finish();
}
#else
int main() {
    std::printf("SKIPPED: OpenCV not installed\n");
    return 0;
}
#endif
