// Tests of vigil/core/integral.hpp against brute-force sums of the definitions (Eq. 3.4-3.6)
// and, where OpenCV is installed, value for value against cv::integral on real images.
#include <catch2/catch.hpp>

#include <cstdint>
#include <random>
#include <vigil/core/image.hpp>
#include <vigil/core/integral.hpp>
#include <vigil/core/statistics.hpp>

#include "test_data.hpp"
#include "test_images.hpp"
#if VIGIL_HAVE_OPENCV
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#endif

using namespace vigil;

namespace {

using vigil_test::random_image;

// The definitions, summed pixel by pixel.
std::int64_t brute_sum(const image<gray8>& img, int X, int Y, bool squared) {
    std::int64_t s = 0;
    for (int y = 0; y < Y; ++y)
        for (int x = 0; x < X; ++x) s += squared ? std::int64_t(img(x, y)) * img(x, y) : img(x, y);
    return s;
}
std::int64_t brute_tilted(const image<gray8>& img, int X, int Y) {
    std::int64_t s = 0;
    for (int y = 0; y < Y; ++y)
        for (int x = 0; x < img.width(); ++x)
            if (std::abs(x - X + 1) <= Y - 1 - y) s += img(x, y);
    return s;
}

}  // namespace

TEST_CASE("integral: a 3x2 image by hand") {
    // 1 2 3      sum:  0 0 0  0
    // 4 5 6            0 1 3  6
    //                  0 5 12 21
    const std::uint8_t px[] = {1, 2, 3, 4, 5, 6};
    image_view<const gray8> v(px, 3, 2);
    image<std::int32_t> sum(4, 3);
    image<double> sq(4, 3);
    integral(v, sum.view(), sq.view());
    CHECK(sum(1, 1) == 1);
    CHECK(sum(3, 1) == 6);
    CHECK(sum(2, 2) == 12);
    CHECK(sum(3, 2) == 21);
    CHECK(sq(3, 2) == 1 + 4 + 9 + 16 + 25 + 36);
    // Eq. 3.5: the right column 3 + 6 and the centre pixel 5 in three operations.
    CHECK(rect_sum(sum.cview(), {2, 0, 1, 2}) == 9);
    CHECK(rect_sum(sum.cview(), {1, 1, 1, 1}) == 5);
    // Tilted by hand: T(X,1) = I(X-1,0); T(2,2) = I(1,1) + I(0,0) + I(1,0) + I(2,0) = 5+1+2+3.
    image<std::int32_t> t(4, 3);
    tilted_integral(v, t.view());
    CHECK(t(1, 1) == 1);
    CHECK(t(3, 1) == 3);
    CHECK(t(2, 2) == 11);
    CHECK(t(0, 2) == t(1, 1));
}

TEST_CASE("integral: owning images and mutable views are accepted where views are (the 3x2 image by hand)") {
    // The same sums as the hand-worked test above, reached without spelling out const views.
    image<gray8> img(3, 2);
    const std::uint8_t px[] = {1, 2, 3, 4, 5, 6};
    for (int i = 0; i < 6; ++i) img(i % 3, i / 3) = px[i];
    image<std::int32_t> sum(4, 3), tilted(4, 3);
    image<double> sq(4, 3);
    integral(img, sum);                      // owning source and output
    CHECK(sum(3, 2) == 21);
    integral(img.view(), sum.view(), sq);    // mutable source view, mixed outputs
    CHECK(sum(2, 2) == 12);
    CHECK(sq(3, 2) == 1 + 4 + 9 + 16 + 25 + 36);
    tilted_integral(img, tilted);
    CHECK(tilted(2, 2) == 11);
    CHECK(rect_sum(sum, {2, 0, 1, 2}) == 9);         // owning integral
    CHECK(rect_sum(sum.view(), {1, 1, 1, 1}) == 5);  // mutable view of it
    CHECK(tilted_rect_sum(tilted, {1, 0, 1, 1}) == 1 + 4);  // pixels (0, 0) and (0, 1) by the definition above tilted_rect_sum
    const integral_image<> from_image(img);
    CHECK(from_image.sum({0, 0, 3, 2}) == 21);
    CHECK(mean(img) == 3.5);                  // 21 / 6
    CHECK(variance(img.view()) == Approx(35.0 / 12));  // (1..6): E[x^2] - E[x]^2 = 91/6 - 12.25
}

TEST_CASE("integral: every entry equals the brute-force definition") {
    for (auto [w, h] : {std::pair{1, 1}, {1, 7}, {7, 1}, {2, 2}, {13, 9}, {9, 13}, {31, 17}}) {
        const auto img = random_image(w, h, unsigned(w * 100 + h));
        image<std::int32_t> sum(w + 1, h + 1), tilted(w + 1, h + 1);
        image<double> sq(w + 1, h + 1);
        integral(img.cview(), sum.view(), sq.view(), tilted.view());
        for (int Y = 0; Y <= h; ++Y)
            for (int X = 0; X <= w; ++X) {
                INFO(w << "x" << h << " at " << X << "," << Y);
                REQUIRE(sum(X, Y) == brute_sum(img, X, Y, false));
                REQUIRE(sq(X, Y) == double(brute_sum(img, X, Y, true)));
                REQUIRE(tilted(X, Y) == brute_tilted(img, X, Y));
            }
    }
}

TEST_CASE("integral: tilted rectangle sums equal the rotated pixel set") {
    const auto img = random_image(24, 24, 7);
    image<std::int32_t> tilted(25, 25);
    tilted_integral(img.cview(), tilted.view());
    for (auto r : {rect<int>{5, 0, 3, 2}, {10, 2, 4, 4}, {8, 1, 6, 3}, {3, 3, 1, 1}}) {
        std::int64_t expected = 0;
        for (int v = 0; v < 24; ++v)
            for (int u = 0; u < 24; ++u) {
                const int d = u + v, e = v - u;
                if (d > r.x + r.y - 2 && d <= r.x + r.y + 2 * r.width - 2 && e > r.y - r.x &&
                    e <= r.y - r.x + 2 * r.height)
                    expected += img(u, v);
            }
        INFO(r);
        CHECK(tilted_rect_sum(tilted.cview(), r) == expected);
    }
}

TEST_CASE("integral: strided sub-view input and int64 / float accumulators") {
    const auto img = random_image(40, 30, 3);
    const auto part = sub(img.cview(), {5, 4, 20, 10});
    image<std::int64_t> s64(21, 11);
    image<float> sf(21, 11);
    integral(part, s64.view());
    integral(part, sf.view());
    std::int64_t total = 0;
    for (int y = 4; y < 14; ++y)
        for (int x = 5; x < 25; ++x) total += img(x, y);
    CHECK(s64(20, 10) == total);
    CHECK(sf(20, 10) == float(total));  // below 2^24: exact
}

TEST_CASE("integral_image: rect statistics") {
    const std::uint8_t px[] = {0, 10, 20, 30};
    integral_image<> ii(image_view<const gray8>(px, 2, 2));
    CHECK(ii.sum({0, 0, 2, 2}) == 60);
    CHECK(ii.mean({0, 0, 2, 2}) == Approx(15.0));
    CHECK(ii.variance({0, 0, 2, 2}) == Approx(125.0));  // (225+25+25+225)/4
    CHECK_THROWS_AS(ii.sum({1, 1, 2, 2}), vigil::error);
    CHECK_THROWS_AS(ii.mean({0, 0, 0, 2}), vigil::error);
}

TEST_CASE("integral: bad input") {
    const std::uint8_t px[] = {1, 2, 3, 4};
    image_view<const gray8> v(px, 2, 2);
    image<std::int32_t> wrong(2, 2);
    CHECK_THROWS_WITH(integral(v, wrong.view()), Catch::Contains("expected (W+1)x(H+1) = 3x3"));
    // An int32 squared sum overflows beyond 33,025 8-bit pixels: rejected before any work.
    image<gray8> big(200, 200);
    image<std::int32_t> s(201, 201), q(201, 201);
    CHECK_THROWS_WITH(integral(big.cview(), s.view(), q.view()), Catch::Contains("accumulator"));
    // An empty image has a 1x1 integral holding 0.
    image<std::int32_t> one(1, 1, 7);
    integral(image_view<const gray8>(), one.view());
    CHECK(one(0, 0) == 0);
}

#if VIGIL_HAVE_OPENCV
TEST_CASE("integral: identical to cv::integral on real images") {
    for (const char* name : {"kitti_object_sample/image_2/000000.png", "udacity_highway_rear/test1.jpg",
                             "skimage_faces_stereo/astronaut.png"}) {
        const auto path = vigil_test::data_file(name);
        if (!path) continue;
        cv::Mat grey = cv::imread(path->string(), cv::IMREAD_GRAYSCALE);
        REQUIRE(!grey.empty());
        cv::Mat cs, cq, ct;
        cv::integral(grey, cs, cq, ct, CV_32S, CV_64F);
        image_view<const gray8> v(grey.ptr<gray8>(), grey.cols, grey.rows, byte_stride(grey.step));
        image<std::int32_t> s(grey.cols + 1, grey.rows + 1), t(grey.cols + 1, grey.rows + 1);
        image<double> q(grey.cols + 1, grey.rows + 1);
        integral(v, s.view(), q.view(), t.view());
        long mismatches = 0;
        for (int y = 0; y <= grey.rows; ++y)
            for (int x = 0; x <= grey.cols; ++x)
                mismatches += s(x, y) != cs.at<int>(y, x) || q(x, y) != cq.at<double>(y, x) ||
                              t(x, y) != ct.at<int>(y, x);
        INFO(name);
        CHECK(mismatches == 0);
    }
}
#else
TEST_CASE("integral: identical to cv::integral on real images") { vigil_test::skipped("OpenCV not installed"); }
#endif
