// Tests of vigil/interop/opencv.hpp: views of cv::Mat pixels (continuous, a sub-matrix with its
// parent's step, const), cv::Mat headers over vigil views, the type checks, and rectangle / point
// conversions, each against OpenCV's own view of the same memory.
#include <catch2/catch.hpp>

#if VIGIL_HAVE_OPENCV
#include <opencv2/imgproc.hpp>
#include <vigil/core/color.hpp>
#include <vigil/core/image.hpp>
#include <vigil/core/integral.hpp>
#include <vigil/interop/opencv.hpp>

using namespace vigil;
namespace io = vigil::interop;

TEST_CASE("interop: a view of a cv::Mat sees OpenCV's pixels, sub-matrices with the parent's step") {
    cv::Mat m(7, 11, CV_8UC3);
    cv::randu(m, 0, 256);
    const auto v = io::view_of<bgr8>(m);
    REQUIRE(v.width() == 11);
    REQUIRE(v.height() == 7);
    CHECK(v.data() == reinterpret_cast<bgr8*>(m.data));  // zero copy
    for (int y = 0; y < 7; ++y)
        for (int x = 0; x < 11; ++x) {
            const cv::Vec3b p = m.at<cv::Vec3b>(y, x);
            CHECK(v(x, y) == bgr8{p[0], p[1], p[2]});
        }
    const cv::Mat part = m(cv::Rect(2, 1, 5, 4));  // not continuous: step 33 bytes, rows of 15
    REQUIRE_FALSE(part.isContinuous());
    const auto pv = io::view_of<bgr8>(part);
    CHECK(pv.stride_bytes() == 33);
    CHECK(pv(4, 3) == v(6, 4));
    // OpenCV's and vigil's grey of the same padded pixels agree (bit-exact, docs/core-color.md).
    cv::Mat grey;
    cv::cvtColor(part, grey, cv::COLOR_BGR2GRAY);
    image<gray8> ours(5, 4);
    to_gray(pv, ours.view());
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 5; ++x) CHECK(int(ours(x, y)) == int(grey.at<std::uint8_t>(y, x)));
    // A writable view writes into the Mat.
    io::view_of<bgr8>(m)(0, 0) = {1, 2, 3};
    CHECK(m.at<cv::Vec3b>(0, 0) == cv::Vec3b(1, 2, 3));
}

TEST_CASE("interop: a cv::Mat over a vigil view is OpenCV's view of the same memory") {
    image<gray8> img(37, 5, row_alignment(8));  // rows of 40 bytes
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 37; ++x) img(x, y) = static_cast<gray8>(x * 7 + y);
    const cv::Mat m = io::to_mat(img.cview());
    CHECK(m.type() == CV_8UC1);
    CHECK(m.step[0] == 40);
    CHECK(m.data == img.data());
    // cv::integral over the Mat equals vigil's integral of the image.
    cv::Mat theirs;
    cv::integral(m, theirs, CV_32S);
    image<std::int32_t> sum(38, 6);
    integral(img, sum);
    for (int y = 0; y < 6; ++y)
        for (int x = 0; x < 38; ++x) CHECK(sum(x, y) == theirs.at<std::int32_t>(y, x));
    CHECK(io::to_mat(image_view<const float>()).empty());
}

TEST_CASE("interop: a wrong type or shape is an error naming both types") {
    cv::Mat f(3, 3, CV_32FC1);
    CHECK_THROWS_WITH(io::view_of<gray8>(f), Catch::Contains("type CV_32FC1, expected CV_8UC1"));
    CHECK(io::view_of<float>(f).width() == 3);
    const int sizes[] = {2, 2, 2};
    cv::Mat cube(3, sizes, CV_8UC1);
    CHECK_THROWS_WITH(io::view_of<gray8>(cube), Catch::Contains("3 dimensions, expected 2"));
    CHECK(io::view_of<gray8>(cv::Mat()).empty());
    const cv::Mat c(2, 2, CV_16SC1, cv::Scalar(-5));
    const image_view<const std::int16_t> cv16 = io::view_of<std::int16_t>(c);  // const Mat: read-only view
    CHECK(cv16(1, 1) == -5);
}

TEST_CASE("interop: rectangles, points and sizes both ways") {
    const rect<int> r{3, 4, 10, 20};
    CHECK(io::to_cv(r) == cv::Rect(3, 4, 10, 20));
    CHECK(io::from_cv(cv::Rect(3, 4, 10, 20)) == r);
    CHECK(io::from_cv(io::to_cv(point<int>{-2, 9})) == point<int>{-2, 9});
    CHECK(io::to_cv(point<double>{0.5, 1.5}) == cv::Point2d(0.5, 1.5));
    CHECK(io::to_cv(extent<int>{640, 480}) == cv::Size(640, 480));
}
#else
#include "test_data.hpp"
TEST_CASE("interop: needs OpenCV") { vigil_test::skipped("OpenCV not installed"); }
#endif
