// bench_core: the core layer against OpenCV 4.6 (cv::setNumThreads(1)) in one process, on the
// same real images, outputs compared value for value (any difference is a failure: exit 1).
//   integral sum 8U->32S, sum + squared sum (32S + 64F), sum + squared + tilted
//                              on a 640x480 grey image (udacity test1.jpg resized, INTER_AREA)
//   RGB->HSV 8-bit, RGB->grey  on the six 1280x720 udacity frames
//   resize INTER_LINEAR        640x480 grey -> scale 1/1.2 (533x400), when vigil/core/resize.hpp exists
//   resize INTER_LINEAR_EXACT  the same (the cascade pyramid's resize), and 640x480 -> 800x600
// Each line: OpenCV and vigil median times over the repetitions (the two interleaved, so that
// machine noise hits both alike), the ratio OpenCV / vigil, and the goal where one is set.
// Usage: bench_core [--reps N] [data folder]   (default 31 repetitions; data: VIGIL_DATA or
// ../shared/data). Under valgrind --tool=callgrind use --reps 1 and compare the inclusive
// instruction counts of the run_cv_* and run_vigil_* functions.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <utility>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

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
using clock_type = std::chrono::steady_clock;
using namespace vigil;

int repetitions = 31;
bool all_identical = true;

struct timing {
    double peer_ms, vigil_ms;
};

/// Runs peer and vigil alternately `repetitions` times; medians of each.
template <class P, class V>
timing time_both(P peer, V ours) {
    std::vector<double> a, b;
    for (int i = 0; i < repetitions; ++i) {
        auto t0 = clock_type::now();
        peer();
        auto t1 = clock_type::now();
        ours();
        auto t2 = clock_type::now();
        a.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        b.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    }
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    return {a[a.size() / 2], b[b.size() / 2]};
}

void report(const char* what, timing t, bool identical, const char* goal) {
    std::printf("%-44s opencv %8.3f ms  vigil %8.3f ms  ratio %5.2fx  %s%s\n", what, t.peer_ms, t.vigil_ms,
                t.peer_ms / t.vigil_ms, identical ? "identical" : "MISMATCH", goal);
    if (!identical) all_identical = false;
}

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
    fs::path data;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--reps" && i + 1 < argc) repetitions = std::max(1, std::atoi(argv[++i]));
        else data = a;
    }
    if (data.empty()) {
        const char* env = std::getenv("VIGIL_DATA");
        data = env && *env ? fs::path(env) : fs::path(VIGIL_DATA_DEFAULT);
    }
    cv::setNumThreads(1);
    std::printf("bench_core: OpenCV %s, 1 thread; vigil kernels: %s; median of %d runs each\n", CV_VERSION,
                path_name(), repetitions);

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
    std::printf("inputs: %zu udacity frames %dx%d; integral/resize on %dx%d grey\n", rgb.size(), rgb[0].cols,
                rgb[0].rows, vga.cols, vga.rows);

    // --- integral images
    {
        cv::Mat cs;
        image<std::int32_t> s(641, 481);
        const auto t = time_both([&] { run_cv_integral_sum(vga, cs); }, [&] { run_vigil_integral_sum(g, s); });
        report("integral sum 8U->32S, 640x480", t, same(cs, s.cview()), "");
    }
    {
        cv::Mat cs, cq;
        image<std::int32_t> s(641, 481);
        image<double> q(641, 481);
        const auto t =
            time_both([&] { run_cv_integral_sq(vga, cs, cq); }, [&] { run_vigil_integral_sq(g, s, q); });
        report("integral sum+sqsum 32S+64F, 640x480", t, same(cs, s.cview()) && same(cq, q.cview()), "  (goal >= 4x)");
    }
    {
        cv::Mat cs, cq, ct;
        image<std::int32_t> s(641, 481), tl(641, 481);
        image<double> q(641, 481);
        const auto t = time_both([&] { run_cv_integral_tilted(vga, cs, cq, ct); },
                                 [&] { run_vigil_integral_tilted(g, s, q, tl); });
        report("integral sum+sqsum+tilted, 640x480", t,
               same(cs, s.cview()) && same(cq, q.cview()) && same(ct, tl.cview()), "");
    }

    // --- colour
    {
        std::vector<cv::Mat> cv_out(rgb.size());
        std::vector<image<hsv8>> out;
        for (const auto& m : rgb) out.emplace_back(m.cols, m.rows);
        const auto t = time_both([&] { run_cv_hsv(rgb, cv_out); }, [&] { run_vigil_hsv(rgb, out); });
        bool ok = true;
        for (std::size_t i = 0; i < rgb.size(); ++i) ok = ok && same(cv_out[i], out[i].cview());
        report("RGB->HSV 8-bit, 6 frames 1280x720", t, ok, "  (goal >= 1.5x)");
    }
    {
        std::vector<cv::Mat> cv_out(rgb.size());
        std::vector<image<gray8>> out;
        for (const auto& m : rgb) out.emplace_back(m.cols, m.rows);
        const auto t = time_both([&] { run_cv_gray(rgb, cv_out); }, [&] { run_vigil_gray(rgb, out); });
        bool ok = true;
        for (std::size_t i = 0; i < rgb.size(); ++i) ok = ok && same(cv_out[i], out[i].cview());
        report("RGB->grey 8-bit, 6 frames 1280x720", t, ok, "");
    }

    // --- resize
#if VIGIL_BENCH_RESIZE
    // cv::resize(src, dst, Size(), 1/1.2, 1/1.2) picks 533x400 but maps with the given factor; the
    // cascade pyramid passes the size, so both sides get the explicit size here. 800x600 is an
    // upscale: each source row serves several output rows.
    for (const auto& [size, goal] : {std::pair{cv::Size(533, 400), "  (goal >= 1x)"}, std::pair{cv::Size(800, 600), ""}}) {
        cv::Mat cv_out;
        image<gray8> out(size.width, size.height);
        char label[96];
        const auto t = time_both([&] { run_cv_resize(vga, cv_out, size); }, [&] { run_vigil_resize(g, out); });
        std::snprintf(label, sizeof label, "resize INTER_LINEAR 640x480 -> %dx%d", size.width, size.height);
        report(label, t, same(cv_out, out.cview()), goal);
        const auto te =
            time_both([&] { run_cv_resize_exact(vga, cv_out, size); }, [&] { run_vigil_resize_exact(g, out); });
        std::snprintf(label, sizeof label, "resize INTER_LINEAR_EXACT 640x480 -> %dx%d", size.width, size.height);
        report(label, te, same(cv_out, out.cview()), goal);
    }
#else
    std::printf("resize: skipped, vigil/core/resize.hpp is not in this tree\n");
#endif

    if (!all_identical) {
        std::fprintf(stderr, "bench_core: FAILED, outputs differ from OpenCV\n");
        return 1;
    }
    return 0;
}

#else
int main() {
    std::printf("bench_core: SKIPPED, OpenCV not installed (nothing to compare against)\n");
    return 0;
}
#endif
