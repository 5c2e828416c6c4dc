// bench_core: the core layer against OpenCV 4.6 (cv::setNumThreads(1)) in one process, on the
// same real images, outputs compared value for value (any difference is a failure: exit 1).
//   integral sum 8U->32S, sum + squared sum (32S + 64F), sum + squared + tilted
//                              on a 640x480 grey image (udacity test1.jpg resized, INTER_AREA)
//   RGB->HSV 8-bit, RGB->grey  on the six 1280x720 udacity frames
//   resize INTER_LINEAR        640x480 grey -> scale 1/1.2 (533x400), when vigil/core/resize.hpp exists
//   resize INTER_LINEAR_EXACT  the same (the cascade pyramid's resize), and 640x480 -> 800x600
// Through the bench harness (bench/harness.hpp): thread CPU time, OpenCV and vigil in interleaved
// batches, median [min, max] of the per-batch ratios OpenCV / vigil; the goal, where one is set,
// in the case's note.
// Usage: bench_core [harness options: --batches N --batch-seconds S --case NAME --fresh] [data folder]
// (data: VIGIL_DATA or ../shared/data). Under valgrind --tool=callgrind use --batches 1
// --batch-seconds 0.01 and compare the inclusive instruction counts of the run_cv_* and
// run_vigil_* functions.
#include <algorithm>
#include <cstdio>
#include <utility>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <filesystem>
#include <string>
#include <vector>

#include "harness.hpp"
#include "vigil/core/color.hpp"
#include "vigil/core/image.hpp"
#include "vigil/core/integral.hpp"
#if __has_include("vigil/core/resize.hpp")
#include "vigil/core/resize.hpp"
#define VIGIL_BENCH_RESIZE 1
#else
#define VIGIL_BENCH_RESIZE 0
#endif

#if VIGIL_HAVE_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace {

namespace fs = std::filesystem;
using namespace vigil;

/// The outputs column: "identical" or "DIFFERENT" (which fails the bench).
std::string verdict(bool identical) { return identical ? "identical" : "DIFFERENT from OpenCV"; }

/// True when the cv::Mat and the vigil image hold the same bytes row by row.
template <class T>
bool same(const cv::Mat& m, image_view<const T> v) {
    if (m.cols != v.width() || m.rows != v.height() || m.elemSize() != sizeof(T)) return false;
    for (int y = 0; y < m.rows; ++y)
        if (std::memcmp(m.ptr(y), v.row_ptr(y), sizeof(T) * std::size_t(v.width())) != 0) return false;
    return true;
}

template <class T>
image_view<const T> view_of(const cv::Mat& m) {
    return {m.ptr<T>(), m.cols, m.rows, byte_stride(m.step)};
}

// The measured calls, out of line so that callgrind attributes their instructions.
[[gnu::noinline]] void run_cv_integral_sum(const cv::Mat& g, cv::Mat& s) { cv::integral(g, s, CV_32S); }
[[gnu::noinline]] void run_vigil_integral_sum(image_view<const gray8> g, image<std::int32_t>& s) {
    integral(g, s.view());
}
[[gnu::noinline]] void run_cv_integral_sq(const cv::Mat& g, cv::Mat& s, cv::Mat& q) {
    cv::integral(g, s, q, CV_32S, CV_64F);
}
[[gnu::noinline]] void run_vigil_integral_sq(image_view<const gray8> g, image<std::int32_t>& s, image<double>& q) {
    integral(g, s.view(), q.view());
}
[[gnu::noinline]] void run_cv_integral_tilted(const cv::Mat& g, cv::Mat& s, cv::Mat& q, cv::Mat& t) {
    cv::integral(g, s, q, t, CV_32S, CV_64F);
}
[[gnu::noinline]] void run_vigil_integral_tilted(image_view<const gray8> g, image<std::int32_t>& s, image<double>& q,
                                                 image<std::int32_t>& t) {
    integral(g, s.view(), q.view(), t.view());
}
[[gnu::noinline]] void run_cv_hsv(const std::vector<cv::Mat>& rgb, std::vector<cv::Mat>& out) {
    for (std::size_t i = 0; i < rgb.size(); ++i) cv::cvtColor(rgb[i], out[i], cv::COLOR_RGB2HSV);
}
[[gnu::noinline]] void run_vigil_hsv(const std::vector<cv::Mat>& rgb, std::vector<image<hsv8>>& out) {
    for (std::size_t i = 0; i < rgb.size(); ++i) to_hsv(view_of<rgb8>(rgb[i]), out[i].view());
}
[[gnu::noinline]] void run_cv_gray(const std::vector<cv::Mat>& rgb, std::vector<cv::Mat>& out) {
    for (std::size_t i = 0; i < rgb.size(); ++i) cv::cvtColor(rgb[i], out[i], cv::COLOR_RGB2GRAY);
}
[[gnu::noinline]] void run_vigil_gray(const std::vector<cv::Mat>& rgb, std::vector<image<gray8>>& out) {
    for (std::size_t i = 0; i < rgb.size(); ++i) to_gray(view_of<rgb8>(rgb[i]), out[i].view());
}
#if VIGIL_BENCH_RESIZE
[[gnu::noinline]] void run_cv_resize(const cv::Mat& g, cv::Mat& out, cv::Size size) {
    cv::resize(g, out, size, 0, 0, cv::INTER_LINEAR);
}
[[gnu::noinline]] void run_vigil_resize(image_view<const gray8> g, image<gray8>& out) {
    resize_linear(g, out.view());
}
[[gnu::noinline]] void run_cv_resize_exact(const cv::Mat& g, cv::Mat& out, cv::Size size) {
    cv::resize(g, out, size, 0, 0, cv::INTER_LINEAR_EXACT);
}
[[gnu::noinline]] void run_vigil_resize_exact(image_view<const gray8> g, image<gray8>& out) {
    resize_linear_exact(g, out.view());
}
#endif

const char* path_name() {
    if (detail::cpu_has_avx512()) return "AVX-512 (integral), AVX2 (colour, resize)";
    if (detail::cpu_has_avx2()) return "AVX2";
    return "portable";
}

}  // namespace

int main(int argc, char** argv) {
    vigil_bench::harness h(argc, argv, std::string("bench_core: core kernels vs OpenCV ") + CV_VERSION + ", 1 thread; vigil kernels: " + path_name());
    fs::path data;
    if (!h.arguments().empty()) data = h.arguments().front();
    if (data.empty()) {
        const char* env = std::getenv("VIGIL_DATA");
        data = env && *env ? fs::path(env) : fs::path(VIGIL_DATA_DEFAULT);
    }
    cv::setNumThreads(1);

    // --- inputs
    std::vector<cv::Mat> rgb;
    for (int k = 1; k <= 6; ++k) {
        const fs::path p = data / "udacity_highway_rear" / ("test" + std::to_string(k) + ".jpg");
        cv::Mat bgr = cv::imread(p.string(), cv::IMREAD_COLOR);
        if (bgr.empty()) {
            std::fprintf(stderr, "bench_core: cannot read %s (set VIGIL_DATA)\n", p.string().c_str());
            return 2;
        }
        cv::Mat r;
        cv::cvtColor(bgr, r, cv::COLOR_BGR2RGB);
        rgb.push_back(r);
    }
    cv::Mat grey_full, vga;
    cv::cvtColor(rgb[0], grey_full, cv::COLOR_RGB2GRAY);
    cv::resize(grey_full, vga, cv::Size(640, 480), 0, 0, cv::INTER_AREA);
    const auto g = view_of<gray8>(vga);

    // --- integral images
    h.add("integral sum 8U->32S, 640x480", [&] {
        auto cs = std::make_shared<cv::Mat>();
        auto s = std::make_shared<image<std::int32_t>>(641, 481);
        vigil_bench::bench_case c;
        c.peer = {"OpenCV", [&vga, cs] { run_cv_integral_sum(vga, *cs); }};
        c.ours = {{"integral", [g, s] { run_vigil_integral_sum(g, *s); }}};
        c.outputs = [cs, s] { return verdict(same(*cs, s->cview())); };
        return c;
    });
    h.add("integral sum+sqsum 32S+64F", [&] {
        auto cs = std::make_shared<cv::Mat>(), cq = std::make_shared<cv::Mat>();
        auto s = std::make_shared<image<std::int32_t>>(641, 481);
        auto q = std::make_shared<image<double>>(641, 481);
        vigil_bench::bench_case c;
        c.peer = {"OpenCV", [&vga, cs, cq] { run_cv_integral_sq(vga, *cs, *cq); }};
        c.ours = {{"integral", [g, s, q] { run_vigil_integral_sq(g, *s, *q); }}};
        c.outputs = [cs, cq, s, q] { return verdict(same(*cs, s->cview()) && same(*cq, q->cview())); };
        c.note = "goal >= 4x";
        return c;
    });
    h.add("integral sum+sqsum+tilted", [&] {
        auto cs = std::make_shared<cv::Mat>(), cq = std::make_shared<cv::Mat>(), ct = std::make_shared<cv::Mat>();
        auto s = std::make_shared<image<std::int32_t>>(641, 481), t = std::make_shared<image<std::int32_t>>(641, 481);
        auto q = std::make_shared<image<double>>(641, 481);
        vigil_bench::bench_case c;
        c.peer = {"OpenCV", [&vga, cs, cq, ct] { run_cv_integral_tilted(vga, *cs, *cq, *ct); }};
        c.ours = {{"integral", [g, s, q, t] { run_vigil_integral_tilted(g, *s, *q, *t); }}};
        c.outputs = [cs, cq, ct, s, q, t] {
            return verdict(same(*cs, s->cview()) && same(*cq, q->cview()) && same(*ct, t->cview()));
        };
        return c;
    });

    // --- colour
    h.add("RGB->HSV 8-bit, 6 x 1280x720", [&] {
        auto cv_out = std::make_shared<std::vector<cv::Mat>>(rgb.size());
        auto out = std::make_shared<std::vector<image<hsv8>>>();
        for (const auto& m : rgb) out->emplace_back(m.cols, m.rows);
        vigil_bench::bench_case c;
        c.peer = {"OpenCV", [&rgb, cv_out] { run_cv_hsv(rgb, *cv_out); }};
        c.ours = {{"to_hsv", [&rgb, out] { run_vigil_hsv(rgb, *out); }}};
        c.outputs = [cv_out, out] {
            bool ok = true;
            for (std::size_t i = 0; i < out->size(); ++i) ok = ok && same((*cv_out)[i], (*out)[i].cview());
            return verdict(ok);
        };
        c.note = "goal >= 1.5x";
        return c;
    });
    h.add("RGB->grey 8-bit, 6 x 1280x720", [&] {
        auto cv_out = std::make_shared<std::vector<cv::Mat>>(rgb.size());
        auto out = std::make_shared<std::vector<image<gray8>>>();
        for (const auto& m : rgb) out->emplace_back(m.cols, m.rows);
        vigil_bench::bench_case c;
        c.peer = {"OpenCV", [&rgb, cv_out] { run_cv_gray(rgb, *cv_out); }};
        c.ours = {{"to_gray", [&rgb, out] { run_vigil_gray(rgb, *out); }}};
        c.outputs = [cv_out, out] {
            bool ok = true;
            for (std::size_t i = 0; i < out->size(); ++i) ok = ok && same((*cv_out)[i], (*out)[i].cview());
            return verdict(ok);
        };
        return c;
    });

    // --- resize
#if VIGIL_BENCH_RESIZE
    // cv::resize(src, dst, Size(), 1/1.2, 1/1.2) picks 533x400 but maps with the given factor; the
    // cascade pyramid passes the size, so both sides get the explicit size here. 800x600 is an
    // upscale: each source row serves several output rows.
    for (const cv::Size size : {cv::Size(533, 400), cv::Size(800, 600)})
        for (const bool exact : {false, true}) {
            char label[96];
            std::snprintf(label, sizeof label, "resize %s -> %dx%d", exact ? "LINEAR_EXACT" : "LINEAR", size.width,
                          size.height);
            h.add(label, [&vga, g, size, exact] {
                auto cv_out = std::make_shared<cv::Mat>();
                auto out = std::make_shared<image<gray8>>(size.width, size.height);
                vigil_bench::bench_case c;
                if (exact) {
                    c.peer = {"OpenCV", [&vga, cv_out, size] { run_cv_resize_exact(vga, *cv_out, size); }};
                    c.ours = {{"resize_linear_exact", [g, out] { run_vigil_resize_exact(g, *out); }}};
                } else {
                    c.peer = {"OpenCV", [&vga, cv_out, size] { run_cv_resize(vga, *cv_out, size); }};
                    c.ours = {{"resize_linear", [g, out] { run_vigil_resize(g, *out); }}};
                }
                c.outputs = [cv_out, out] { return verdict(same(*cv_out, out->cview())); };
                if (size.width == 533) c.note = "goal >= 1x";
                return c;
            });
        }
#endif
    return h.finish();
}

#else
int main() {
    std::printf("bench_core: SKIPPED, OpenCV not installed (nothing to compare against)\n");
    return 0;
}
#endif
