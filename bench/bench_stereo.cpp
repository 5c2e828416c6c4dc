// bench_stereo: vigil's census SGM against cv::StereoSGBM (OpenCV 4.6, one thread) on the
// Middlebury motorcycle (2014, quarter size) and Aloe (2006, full size) pairs of VIGIL_DATA, on
// bench/harness.hpp: thread CPU time per call (cost computation included, each side's buffers kept
// between calls: SGBM's in its matcher object, vigil's in a census_sgm_matcher), interleaved
// equal-duration batches, ratio peer / vigil per batch as median [min, max], `--fresh` for one call
// per new process. The outputs column gives each side's bad-2 rate against the ground truth (share
// of truth pixels off by more than 2 px, invalid output counted as bad); it says DIFFERENT (and the
// bench fails) when a vigil variant is less accurate than the peer it is timed against.
//
//   bench_stereo [harness options: --batches N --batch-seconds S --case SUBSTRING --fresh --list]
//   bench_stereo --accuracy [motorcycle|Aloe]     every cost and path set: bad1/bad2/fill/density
//   bench_stereo --tune [motorcycle|Aloe]         the p1/p2 grid of the default penalties
//   bench_stereo --once=vigil8|vigil4|hh|sgbm|none [motorcycle|Aloe]   one run, for callgrind
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>
#include <vigil/io/pfm.hpp>
#include <vigil/stereo.hpp>
#include <vigil/stereo/matcher.hpp>

#include "harness.hpp"

#if VIGIL_HAVE_OPENCV
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <vigil/interop/opencv.hpp>
#endif

using namespace vigil;

#if VIGIL_HAVE_OPENCV
namespace {

std::filesystem::path data_root() {
    const char* env = std::getenv("VIGIL_DATA");
    return env && *env ? std::filesystem::path(env) : std::filesystem::path(VIGIL_DATA_DEFAULT);
}

struct stereo_case {
    std::string name;
    cv::Mat left, right;  // 8-bit grey
    image<float> truth;
    int disparities = 0;  // multiple of 16
    [[nodiscard]] image_view<const gray8> left_view() const { return interop::view_of<gray8>(left); }
    [[nodiscard]] image_view<const gray8> right_view() const { return interop::view_of<gray8>(right); }
};

int round_up16(float v) { return (static_cast<int>(std::ceil(v)) + 1 + 15) / 16 * 16; }

float max_known(const image<float>& t) {
    float m = 0;
    for (int y = 0; y < t.height(); ++y)
        for (int x = 0; x < t.width(); ++x)
            if (std::isfinite(t(x, y))) m = std::max(m, t(x, y));
    return m;
}

// The two pairs; a missing one prints SKIPPED and is left out.
bool load(const std::string& which, stereo_case& c) {
    const auto root = data_root();
    if (which == "motorcycle") {
        const auto dir = root / "skimage_faces_stereo";
        c.left = cv::imread((dir / "motorcycle_left.png").string(), cv::IMREAD_GRAYSCALE);
        c.right = cv::imread((dir / "motorcycle_right.png").string(), cv::IMREAD_GRAYSCALE);
        if (c.left.empty() || c.right.empty()) {
            std::printf("SKIPPED: motorcycle pair not found in %s\n", dir.string().c_str());
            return false;
        }
        c.name = "Middlebury 2014 motorcycle (quarter size)";
        c.truth = read_pfm(dir / "motorcycle_disp.pfm");
    } else {
        const auto dir = root / "opencv_samples_stereo_calib";
        c.left = cv::imread((dir / "aloeL.jpg").string(), cv::IMREAD_GRAYSCALE);
        c.right = cv::imread((dir / "aloeR.jpg").string(), cv::IMREAD_GRAYSCALE);
        const cv::Mat g = cv::imread((dir / "aloeGT.png").string(), cv::IMREAD_UNCHANGED);
        if (c.left.empty() || c.right.empty() || g.type() != CV_8U) {
            std::printf("SKIPPED: Aloe pair not found in %s\n", dir.string().c_str());
            return false;
        }
        // Middlebury 2006 full size: the PNG value is the disparity in pixels, 0 = unknown.
        c.name = "Middlebury 2006 Aloe (full size)";
        c.truth = decode_disparity(interop::view_of<gray8>(g), 1.0f);
    }
    c.disparities = round_up16(max_known(c.truth));
    return true;
}

// cv::StereoSGBM with the parameters of OpenCV's stereo_match sample for 5x5 blocks: P1 = 8 * 25,
// P2 = 32 * 25, disp12MaxDiff 1, preFilterCap 63, uniquenessRatio 10, speckle window 100 / range 32.
cv::Ptr<cv::StereoSGBM> make_sgbm(int disparities, int mode) {
    const int block = 5;
    return cv::StereoSGBM::create(0, disparities, block, 8 * block * block, 32 * block * block, 1, 63, 10, 100, 32, mode);
}
image<float> from_sgbm(const cv::Mat& d16) {
    image<float> out(d16.cols, d16.rows);
    for (int y = 0; y < d16.rows; ++y)
        for (int x = 0; x < d16.cols; ++x) {
            const short v = d16.at<short>(y, x);
            out(x, y) = v < 0 ? invalid_disparity : static_cast<float>(v) / 16.0f;
        }
    return out;
}

double bad2(image_view<const float> d, const image<float>& truth) {
    return 100 * compare_disparities(d, truth.cview(), 2.0f).bad_rate();
}

// --- the timed cases ------------------------------------------------------------------------

struct vigil_variant {
    std::string name;
    sgm_options options;
};

void add_cases(vigil_bench::harness& h, const std::string& pair) {
    const auto add = [&h, &pair](const std::string& peer_name, int mode, std::vector<vigil_variant> variants) {
        h.add(pair + ": vs " + peer_name, [pair, peer_name, mode, variants] {
            // Everything the calls touch lives in the case, shared by the lambdas.
            struct state {
                stereo_case c;
                cv::Ptr<cv::StereoSGBM> sgbm;
                cv::Mat d16;
                std::vector<census_sgm_matcher> matchers;
                // The same through the free functions, a cost volume and workspaces kept between calls.
                cost_volume volume;
                census_workspace census_ws;
                sgm_workspace sgm_ws;
                image<float> free_output;
            };
            auto s = std::make_shared<state>();
            vigil_bench::bench_case bc;
            if (!load(pair, s->c)) return bc;
            s->sgbm = make_sgbm(s->c.disparities, mode);
            bc.peer = {peer_name, [s] { s->sgbm->compute(s->c.left, s->c.right, s->d16); }};
            for (const vigil_variant& v : variants) s->matchers.emplace_back(census_options{}, v.options);
            for (std::size_t i = 0; i < variants.size(); ++i)
                bc.ours.push_back({variants[i].name, [s, i] {
                                       (void)s->matchers[i].match(s->c.left_view(), s->c.right_view(), {0, s->c.disparities});
                                   }});
            bc.ours.push_back({"volume + SGM 8", [s] {
                                   census_cost_volume(s->c.left_view(), s->c.right_view(), {0, s->c.disparities}, {},
                                                      s->volume, s->census_ws);
                                   semi_global_matching(s->volume, sgm_options{}, s->sgm_ws, s->free_output.view());
                               }});
            s->free_output = image<float>(s->c.left.cols, s->c.left.rows);
            bc.outputs = [s, variants] {
                const double theirs = bad2(from_sgbm(s->d16).cview(), s->c.truth);
                char text[160];
                int n = std::snprintf(text, sizeof text, "bad2 peer %.2f%%, vigil", theirs);
                bool worse = false;
                for (std::size_t i = 0; i < variants.size(); ++i) {
                    const double ours = bad2(s->matchers[i].disparity(), s->c.truth);
                    worse = worse || ours > theirs;
                    n += std::snprintf(text + n, sizeof text - static_cast<std::size_t>(n), " %.2f%%", ours);
                }
                const double free_functions = bad2(s->free_output.cview(), s->c.truth);
                worse = worse || free_functions > theirs;
                std::snprintf(text + n, sizeof text - static_cast<std::size_t>(n), " %.2f%%", free_functions);
                return worse ? "DIFFERENT: vigil less accurate; " + std::string(text) : std::string(text);
            };
            bc.note = std::to_string(s->c.left.cols) + "x" + std::to_string(s->c.left.rows) + ", " +
                      std::to_string(s->c.disparities) + " disparities, 9x7 census, p1 14 p2 90";
            return bc;
        });
    };
    sgm_options eight, four;  // defaults: 8 paths, p1 = 14, p2 = 90, left-right check 1 px
    four.paths = 4;
    add("SGBM 5 paths", cv::StereoSGBM::MODE_SGBM, {{"census SGM 8", eight}, {"census SGM 4", four}});
    add("SGBM HH 8 paths", cv::StereoSGBM::MODE_HH, {{"census SGM 8", eight}});
}

// --- accuracy, tuning, single runs ------------------------------------------------------------

struct row {
    std::string method;
    disparity_errors raw1, raw2, fill1, fill2;
};

row evaluate(const std::string& method, const image<float>& disparity, const image<float>& truth) {
    image<float> filled(disparity.cview());
    fill_invalid_disparities(filled.view());
    return {method, compare_disparities(disparity, truth, 1.0f), compare_disparities(disparity, truth, 2.0f),
            compare_disparities(filled, truth, 1.0f), compare_disparities(filled, truth, 2.0f)};
}

// Every cost and comparison of vigil/stereo next to both SGBM modes (no timing: that is the
// harness's table).
void accuracy(const stereo_case& c) {
    std::vector<row> rows;
    const disparity_range range{0, c.disparities};
    sgm_options census8;  // defaults: 8 paths, sgm smoothness p1 = 14, p2 = 90
    sgm_options census4 = census8;
    census4.paths = 4;
    sgm_options ssd8 = census8;
    ssd8.smooth = {smoothness_model::sgm, 20, 240};
    const auto census = [&](const std::string& name, census_options co, const sgm_options& o) {
        rows.push_back(evaluate(name, semi_global_matching(census_cost_volume(c.left_view(), c.right_view(), range, co), o),
                                c.truth));
    };
    rows.push_back(evaluate("vigil SSD 5x5 + SGM 8",
                            semi_global_matching(ssd_cost_volume(c.left_view(), c.right_view(), range, {2, 4}), ssd8),
                            c.truth));
    census("vigil census 9x7 + SGM 4", {}, census4);
    census("vigil census 9x7 + SGM 8", {}, census8);
    census("vigil census 9x7 ternary Hamming", {4, 3, census_reference::centre, census_comparison::ternary_hamming}, census8);
    census("vigil census 9x7 ternary Eq. 3.24", {4, 3, census_reference::centre, census_comparison::ternary_eq_3_24},
           census8);
    census("vigil MCEN 9x7 + SGM 8", {4, 3, census_reference::mean, census_comparison::ternary_hamming}, census8);
    census("vigil MCEN 9x3 + SGM 8 (Fig. 3.6)", {4, 1, census_reference::mean, census_comparison::ternary_hamming},
           census8);
    {
        // The same post-processing as the SGBM rows: uniqueness 10 %, speckle removal (100 px).
        sgm_options o;
        o.uniqueness_ratio = 10;
        image<float> d = semi_global_matching(census_cost_volume(c.left_view(), c.right_view(), range), o);
        remove_speckles(d.view(), 100, 2);
        rows.push_back(evaluate("vigil census SGM 8 + uniq. + speckle", d, c.truth));
    }
    for (const auto& [mode, name] : {std::pair{int(cv::StereoSGBM::MODE_SGBM), "cv::StereoSGBM 5x5, 5 paths"},
                                     std::pair{int(cv::StereoSGBM::MODE_HH), "cv::StereoSGBM 5x5, 8 paths (HH)"}}) {
        cv::Mat d16;
        make_sgbm(c.disparities, mode)->compute(c.left, c.right, d16);
        rows.push_back(evaluate(name, from_sgbm(d16), c.truth));
    }
    std::printf("\n%s: %dx%d, %d disparities, %zu pixels with ground truth\n", c.name.c_str(), c.left.cols, c.left.rows,
                c.disparities, rows.front().raw1.known);
    std::printf("%-36s %8s %8s %8s %8s %8s\n", "method", "bad1", "bad2", "bad1 fill", "bad2 fill", "density");
    for (const row& r : rows)
        std::printf("%-36s %7.2f%% %7.2f%% %8.2f%% %8.2f%% %7.1f%%\n", r.method.c_str(), 100 * r.raw1.bad_rate(),
                    100 * r.raw2.bad_rate(), 100 * r.fill1.bad_rate(), 100 * r.fill2.bad_rate(), 100 * r.raw1.density());
}

void tune(const stereo_case& c) {
    const cost_volume census = census_cost_volume(c.left_view(), c.right_view(), {0, c.disparities});
    for (const int p1 : {4, 7, 10, 14})
        for (const int p2 : {40, 60, 90, 120, 160, 220}) {
            sgm_options o;
            o.smooth = {smoothness_model::sgm, p1, p2};
            const row r = evaluate("", semi_global_matching(census, o), c.truth);
            std::printf("%s p1 %3d p2 %4d: bad1 %6.2f%% bad2 %6.2f%% fill bad2 %6.2f%%\n", c.name.c_str(), p1, p2,
                        100 * r.raw1.bad_rate(), 100 * r.raw2.bad_rate(), 100 * r.fill2.bad_rate());
        }
}

// One matcher once, for instruction counts under valgrind callgrind: vigil8, vigil4 (census SGM),
// hh, sgbm (cv::StereoSGBM), none (loading only).
void once(const stereo_case& c, const std::string& which) {
    image<float> d;
    if (which == "vigil8" || which == "vigil4") {
        sgm_options o;
        o.paths = which == "vigil8" ? 8 : 4;
        census_sgm_matcher matcher(census_options{}, o);
        d = image<float>(matcher.match(c.left_view(), c.right_view(), {0, c.disparities}));
    } else if (which == "hh" || which == "sgbm") {
        cv::Mat d16;
        make_sgbm(c.disparities, which == "hh" ? cv::StereoSGBM::MODE_HH : cv::StereoSGBM::MODE_SGBM)
            ->compute(c.left, c.right, d16);
        d = from_sgbm(d16);
    } else {
        return;
    }
    // FNV-1a over the bits of the map: equal across builds (-O2, -O3, -march=native,
    // -ffp-contract=fast) when the maps are bit-identical.
    std::uint64_t hash = 14695981039346656037ull;
    for (int y = 0; y < d.height(); ++y)
        for (int x = 0; x < d.width(); ++x) {
            std::uint32_t bits = 0;
            std::memcpy(&bits, &d(x, y), sizeof bits);
            hash = (hash ^ bits) * 1099511628211ull;
        }
    std::printf("%s: %s, disparity at the centre %.2f, map hash %016llx\n", c.name.c_str(), which.c_str(),
                d(d.width() / 2, d.height() / 2), static_cast<unsigned long long>(hash));
}

}  // namespace

int main(int argc, char** argv) {
    cv::setNumThreads(1);
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "--accuracy" || mode == "--tune" || mode.rfind("--once=", 0) == 0) {
        const std::string only = argc > 2 ? argv[2] : "";  // "motorcycle" or "Aloe": one pair
        for (const char* pair : {"motorcycle", "Aloe"}) {
            if (!only.empty() && only != pair) continue;
            stereo_case c;
            if (!load(pair, c)) continue;
            if (mode == "--accuracy") accuracy(c);
            else if (mode == "--tune") tune(c);
            else once(c, mode.substr(7));
        }
        return 0;
    }
    vigil_bench::harness h(argc, argv, "bench_stereo: census 9x7 + SGM (vigil) vs cv::StereoSGBM 5x5, one thread, cost computation included");
    add_cases(h, "motorcycle");
    add_cases(h, "Aloe");
    return h.finish();
}
#else
int main() {
    std::printf("SKIPPED: OpenCV not installed\n");
    return 0;
}
#endif
