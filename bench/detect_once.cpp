// One detect call on a fixed input, for instruction counts: the VGA (640x480) resize of a photo
// (as bench_cascade makes it), one cascade, one thread, MNN 3. Wall clocks on a shared machine
// are noisy; callgrind's instruction count of the call is the stable figure of the engine's speed.
//
//   detect_once <cascade.xml> [scale_factor=1.1] [min_size=24] [path] [photo]
// path: simd (AVX2 where the CPU has it), portable (detect_params::simd = false; `scalar` is
// the old name), detector (a vigil::detector called twice: the second call is the steady state of
// a video loop; toggle-collect 'vigil::*::detector::detect(*' counts both), opencv.
//   valgrind --tool=callgrind --collect-atstart=no --toggle-collect='vigil::*::detect(*'
//       build/bench/detect_once haarcascade_frontalface_default.xml 1.2 24 simd
// (path=opencv runs cv::CascadeClassifier::detectMultiScale instead: toggle-collect
// 'cv::CascadeClassifier::detectMultiScale*'.) Prints the detections.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>
#include <vigil/haar.hpp>

#if VIGIL_HAVE_OPENCV
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "cascade_photo.hpp"

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: detect_once <cascade.xml> [scale_factor] [min_size] [simd|portable|detector|opencv] [photo]\n");
        return 2;
    }
    const std::string data = VIGIL_DATA_DEFAULT;
    const double scale_factor = argc > 2 ? std::atof(argv[2]) : 1.1;
    const int min_size = argc > 3 ? std::atoi(argv[3]) : 24;
    const std::string path = argc > 4 ? argv[4] : "simd";
    const std::string photo = argc > 5 ? argv[5] : vigil_test::cascade_photo_path(data);
    const cv::Mat vga = vigil_test::vga_grey(photo);
    if (vga.empty()) return 0;
    cv::setNumThreads(1);
    std::vector<cv::Rect> boxes;
    if (path == "opencv") {
        cv::CascadeClassifier theirs(argv[1]);
        std::vector<int> neighbours;
        theirs.detectMultiScale(vga, boxes, neighbours, scale_factor, 3, 0, cv::Size(min_size, min_size));
    } else {
        const vigil::cascade ours = vigil::load_cascade(argv[1]);
        vigil::detect_params p;
        p.scale_factor = scale_factor;
        p.min_neighbors = 3;
        p.min_size = {min_size, min_size};
        p.simd = path != "scalar" && path != "portable";
        const vigil::image_view<const vigil::gray8> view(vga.data, vga.cols, vga.rows, vigil::byte_stride(vga.step));
        std::vector<vigil::detection> found;
        if (path == "detector") {
            vigil::detector d(ours);
            d.detect(view, p, found);
            d.detect(view, p, found);
        } else {
            found = vigil::detect(ours, view, p);
        }
        for (const vigil::detection& d : found) boxes.emplace_back(d.box.x, d.box.y, d.box.width, d.box.height);
    }
    for (const cv::Rect& r : boxes) std::printf("%d %d %d %d\n", r.x, r.y, r.width, r.height);
    return 0;
}
#else
int main() {
    std::printf("SKIPPED: OpenCV not installed\n");
    return 0;
}
#endif
