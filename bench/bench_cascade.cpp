// Speed of vigil::detect against cv::CascadeClassifier::detectMultiScale (OpenCV 4.6), same
// process, same decoded grey image, outputs compared: frontal face default on VGA at scale
// factors 1.1 / 1.2 and minimum sizes 24 / 80, LBP frontal face improved on VGA, the eye cascade
// on a 200x200 face crop. Single-threaded both (cv::setNumThreads(1)), then vigil on 2 threads
// against OpenCV's default threads. Prints the median of repeated runs and the ratio.
//
//   bench_cascade [repeats=15] [photo]
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>
#include <vigil/haar.hpp>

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

template <class F>
double median_ms(int repeats, F&& f) {
    std::vector<double> t;
    for (int i = 0; i < repeats; ++i) {
        const auto a = std::chrono::steady_clock::now();
        f();
        t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
}

struct bench_case {
    const char* name;
    const char* cascade;
    cv::Mat image;
    double scale_factor;
    int min_size;
};

}  // namespace

int main(int argc, char** argv) {
    const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 15;
    const std::string data = VIGIL_DATA_DEFAULT;
    const std::string photo = argc > 2 ? argv[2] : vigil_test::cascade_photo_path(data);
    const cv::Mat vga = vigil_test::vga_grey(photo);
    if (vga.empty()) return 0;
    // A 200x200 crop around the largest face OpenCV finds, for the eye cascade.
    cv::Mat crop;
    {
        cv::CascadeClassifier face(data + "/opencv_cascades/haarcascades/haarcascade_frontalface_default.xml");
        std::vector<cv::Rect> f;
        face.detectMultiScale(vga, f, 1.1, 3, 0, cv::Size(60, 60));
        // The largest (ties: the top-left one), not the last found: OpenCV's threads order the list
        // differently from run to run, and the eye case then measured another crop.
        cv::Rect best;
        for (const auto& r : f)
            if (r.width >= 60 && std::make_tuple(r.area(), -r.y, -r.x) > std::make_tuple(best.area(), -best.y, -best.x)) best = r;
        if (best.area() == 0) best = cv::Rect(220, 140, 200, 200);
        const int cx = std::clamp(best.x + best.width / 2 - 100, 0, vga.cols - 200);
        const int cy = std::clamp(best.y + best.height / 2 - 100, 0, vga.rows - 200);
        cv::resize(vga(cv::Rect(cx, cy, std::min(200, best.width + 40), std::min(200, best.height + 40))), crop, cv::Size(200, 200));
    }
    const std::string haar = data + "/opencv_cascades/haarcascades/";
    const std::string lbp = data + "/opencv_cascades/lbpcascades/";
    const std::vector<bench_case> cases = {
        {"face default VGA sf1.1 min24", "haarcascade_frontalface_default.xml", vga, 1.1, 24},
        {"face default VGA sf1.2 min24", "haarcascade_frontalface_default.xml", vga, 1.2, 24},
        {"face default VGA sf1.1 min80", "haarcascade_frontalface_default.xml", vga, 1.1, 80},
        {"face default VGA sf1.2 min80", "haarcascade_frontalface_default.xml", vga, 1.2, 80},
        {"LBP improved VGA sf1.1 min45", "lbpcascade_frontalface_improved.xml", vga, 1.1, 45},
        {"eye 200x200 crop sf1.1 min20", "haarcascade_eye.xml", crop, 1.1, 20},
    };
    std::printf("image %s resized to 640x480; median of %d runs\n", photo.c_str(), repeats);
    std::printf("%-32s %10s %10s %7s %10s %10s %7s  %s\n", "case", "cv 1thr ms", "vigil 1thr", "ratio", "cv dflt ms",
                "vigil 2thr", "ratio", "output");
    bool all_same = true;
    for (const auto& bc : cases) {
        const std::string path = (std::string(bc.cascade).rfind("lbp", 0) == 0 ? lbp : haar) + bc.cascade;
        cv::CascadeClassifier theirs(path);
        const vigil::cascade ours = vigil::load_cascade(path);
        const vigil::image_view<const vigil::gray8> view(bc.image.data, bc.image.cols, bc.image.rows,
                                                         vigil::byte_stride(bc.image.step));
        vigil::detect_params p;
        p.scale_factor = bc.scale_factor;
        p.min_neighbors = 3;
        p.min_size = {bc.min_size, bc.min_size};
        std::vector<cv::Rect> r;
        std::vector<int> n;
        std::vector<vigil::detection> d;
        const auto run_cv = [&] { theirs.detectMultiScale(bc.image, r, n, bc.scale_factor, 3, 0, cv::Size(bc.min_size, bc.min_size)); };
        const auto run_ours = [&] { d = vigil::detect(ours, view, p); };
        cv::setNumThreads(1);
        p.threads = 1;
        run_cv(), run_ours();  // warm up
        const double cv1 = median_ms(repeats, run_cv);
        const double us1 = median_ms(repeats, run_ours);
        const bool same1 = sorted(r, n) == sorted(d);
        cv::setNumThreads(-1);
        p.threads = 2;
        const double cvn = median_ms(repeats, run_cv);
        const double us2 = median_ms(repeats, run_ours);
        const bool same2 = sorted(r, n) == sorted(d);
        all_same = all_same && same1 && same2;
        std::printf("%-32s %10.2f %10.2f %6.2fx %10.2f %10.2f %6.2fx  %zu boxes %s\n", bc.name, cv1, us1, cv1 / us1, cvn, us2,
                    cvn / us2, d.size(), same1 && same2 ? "identical" : "DIFFERENT");
    }
    std::printf("%s\n", all_same ? "all outputs identical" : "OUTPUTS DIFFER");
    return all_same ? 0 : 1;
}
#else
int main() {
    std::printf("SKIPPED: OpenCV not installed\n");
    return 0;
}
#endif
