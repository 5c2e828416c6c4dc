// Real Middlebury pairs from ../shared/data, downscaled so that the test stays fast under ASan:
// census SGM must reach a sensible bad-pixel rate against the ground truth, and (where OpenCV is
// installed) be at least as good as cv::StereoSGBM on the same decoded, downscaled pixels.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <vigil/io/pfm.hpp>
#include <vigil/stereo.hpp>

#include "test_data.hpp"
#if VIGIL_HAVE_STB
#include <vigil/io/image_file.hpp>
#endif
#if VIGIL_HAVE_OPENCV
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#endif

using namespace vigil;

namespace {

// Mean of each 2x2 block (rounded), an independent and exact downscale.
image<gray8> half(const image<gray8>& src) {
    image<gray8> out(src.width() / 2, src.height() / 2);
    for (int y = 0; y < out.height(); ++y)
        for (int x = 0; x < out.width(); ++x)
            out(x, y) = static_cast<gray8>(
                (src(2 * x, 2 * y) + src(2 * x + 1, 2 * y) + src(2 * x, 2 * y + 1) + src(2 * x + 1, 2 * y + 1) + 2) / 4);
    return out;
}
// Ground truth at half size: the top-left sample of each block, disparity halved; unknown stays unknown.
image<float> half_truth(const image<float>& t) {
    image<float> out(t.width() / 2, t.height() / 2);
    for (int y = 0; y < out.height(); ++y)
        for (int x = 0; x < out.width(); ++x) {
            const float v = t(2 * x, 2 * y);
            out(x, y) = std::isfinite(v) && v > 0 ? v / 2 : 0.0f;
        }
    return out;
}

int disparities_for(const image<float>& truth) {
    float m = 0;
    for (int y = 0; y < truth.height(); ++y)
        for (int x = 0; x < truth.width(); ++x)
            if (std::isfinite(truth(x, y))) m = std::max(m, truth(x, y));
    return (static_cast<int>(std::ceil(m)) + 1 + 15) / 16 * 16;
}

// Our pipeline: 9x7 census, SGM over 8 paths, uniqueness 10 %, speckles <= 100 px removed,
// invalid pixels filled from the background (as Middlebury evaluates sparse results).
image<float> vigil_disparity(const image<gray8>& l, const image<gray8>& r, int count) {
    sgm_options o;
    o.uniqueness_ratio = 10;
    image<float> d = semi_global_matching(census_cost_volume(l, r, {0, count}), o);
    remove_speckles(d.view(), 100, 2);
    fill_invalid_disparities(d.view());
    return d;
}

#if VIGIL_HAVE_OPENCV
image<float> sgbm_disparity(const image<gray8>& l, const image<gray8>& r, int count) {
    cv::setNumThreads(1);
    const cv::Mat ml(l.height(), l.width(), CV_8U, const_cast<gray8*>(l.data()), static_cast<std::size_t>(l.stride_bytes()));
    const cv::Mat mr(r.height(), r.width(), CV_8U, const_cast<gray8*>(r.data()), static_cast<std::size_t>(r.stride_bytes()));
    auto sgbm = cv::StereoSGBM::create(0, count, 5, 8 * 25, 32 * 25, 1, 63, 10, 100, 32, cv::StereoSGBM::MODE_HH);
    cv::Mat d16;
    sgbm->compute(ml, mr, d16);
    image<float> d(l.width(), l.height());
    for (int y = 0; y < d.height(); ++y)
        for (int x = 0; x < d.width(); ++x) {
            const short v = d16.at<short>(y, x);
            d(x, y) = v < 0 ? invalid_disparity : v / 16.0f;
        }
    fill_invalid_disparities(d.view());
    return d;
}
#endif

void check_pair(const char* name, const image<gray8>& l, const image<gray8>& r, const image<float>& truth,
                double bound) {
    const int count = disparities_for(truth);
    const image<float> ours = vigil_disparity(l, r, count);
    const disparity_errors e2 = compare_disparities(ours, truth, 2.0f), e1 = compare_disparities(ours, truth, 1.0f);
    std::printf("%s %dx%d, %d disparities: vigil census SGM bad1 %.2f%% bad2 %.2f%%\n", name, l.width(), l.height(),
                count, 100 * e1.bad_rate(), 100 * e2.bad_rate());
    CHECK(e2.known > static_cast<std::size_t>(l.width() * l.height() / 2));
    CHECK(e2.bad_rate() < bound);
#if VIGIL_HAVE_OPENCV
    const image<float> theirs = sgbm_disparity(l, r, count);
    const disparity_errors s2 = compare_disparities(theirs, truth, 2.0f);
    std::printf("%s: cv::StereoSGBM (HH, 5x5) bad2 %.2f%%\n", name, 100 * s2.bad_rate());
    CHECK(e2.bad_rate() <= s2.bad_rate());
#else
    vigil_test::skipped("OpenCV not installed");
#endif
}

}  // namespace

TEST_CASE("real data: Middlebury motorcycle at half of the quarter size") {
#if VIGIL_HAVE_STB
    const auto l = vigil_test::data_file("skimage_faces_stereo/motorcycle_left.png");
    const auto r = vigil_test::data_file("skimage_faces_stereo/motorcycle_right.png");
    const auto t = vigil_test::data_file("skimage_faces_stereo/motorcycle_disp.pfm");
    if (!l || !r || !t) return;
    // SOURCE.txt: float disparity of the left view, inf = no ground truth.
    check_pair("motorcycle", half(read_gray(*l)), half(read_gray(*r)), half_truth(read_pfm(*t)), 0.12);
#else
    vigil_test::skipped("stb_image not installed");
#endif
}

TEST_CASE("real data: Middlebury Aloe at a quarter of the full size") {
#if VIGIL_HAVE_STB
    const auto l = vigil_test::data_file("opencv_samples_stereo_calib/aloeL.jpg");
    const auto r = vigil_test::data_file("opencv_samples_stereo_calib/aloeR.jpg");
    const auto t = vigil_test::data_file("opencv_samples_stereo_calib/aloeGT.png");
    if (!l || !r || !t) return;
    // SOURCE.txt: 8-bit PNG, value = disparity in px at full size, 0 = unknown.
    const image<gray8> g = read_gray(*t);
    const image<float> truth = decode_disparity(g.cview());
    check_pair("Aloe", half(half(read_gray(*l))), half(half(read_gray(*r))), half_truth(half_truth(truth)), 0.12);
#else
    vigil_test::skipped("stb_image not installed");
#endif
}
