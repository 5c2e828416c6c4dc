// Tests of vigil/learn/hog.hpp: the book's worked gradient (Fig. 4.10, Eq. 4.10-4.12), the 25-degree
// vote split of Sect. 4.2.2, hand-computed blocks, invariances, and identity with cv::HOGDescriptor
// on windows cut from real images.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

#include "padded_buffer.hpp"
#include "test_data.hpp"
#include "vigil/core/image.hpp"
#include "vigil/learn/hog.hpp"

#if VIGIL_HAVE_OPENCV
#include <opencv2/imgcodecs.hpp>
#include <opencv2/objdetect.hpp>
#endif

namespace {

// Fig. 4.10a as read from Eq. 4.10: the centre pixel has I(x-1,y) = 56, I(x+1,y) = 94,
// I(x,y-1) = 52, I(x,y+1) = 90 (other pixels do not matter for the centre's gradient).
vigil::image<vigil::gray8> fig_4_10(int add, int multiply) {
    const int values[3][3] = {{60, 52, 70}, {56, 75, 94}, {65, 90, 99}};
    vigil::image<vigil::gray8> im(3, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 3; ++x) im(x, y) = static_cast<vigil::gray8>(values[y][x] * multiply + add);
    return im;
}

}  // namespace

TEST_CASE("HOG: gradient of Fig. 4.10 (Eq. 4.10-4.12) and its brightness/contrast behaviour", "[learn][hog]") {
    const auto a = vigil::central_gradient(fig_4_10(0, 1).view(), 1, 1);
    CHECK(a.dx == 38.0);  // 94 - 56
    CHECK(a.dy == 38.0);  // 90 - 52
    CHECK(a.magnitude() == Approx(53.74).margin(0.005));  // sqrt(38^2 + 38^2)
    CHECK(a.angle_degrees() == Approx(45.0));             // arctan(38/38) = 0.785 rad
    // Fig. 4.10c: all intensities + 50: same vector, same magnitude.
    const auto c = vigil::central_gradient(fig_4_10(50, 1).view(), 1, 1);
    CHECK(c.dx == 38.0);
    CHECK(c.dy == 38.0);
    // Fig. 4.10d: more contrast (x2): same direction, twice the magnitude.
    const auto d = vigil::central_gradient(fig_4_10(0, 2).view(), 1, 1);
    CHECK(d.angle_degrees() == Approx(45.0));
    CHECK(d.magnitude() == Approx(2 * 53.74).margin(0.01));
    // Signed differences: a falling x edge points left (angle 180 - 45 = 135).
    vigil::image<vigil::gray8> mirrored(3, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 3; ++x) mirrored(x, y) = fig_4_10(0, 1)(2 - x, y);
    CHECK(vigil::central_gradient(mirrored.view(), 1, 1).angle_degrees() == Approx(135.0));
}

TEST_CASE("HOG: bilinear orientation votes (Sect. 4.2.2)", "[learn][hog]") {
    // 12 gradients at 25 degrees: 75% (9 votes) to the 30-degree bin, 25% (3 votes) to the 10-degree bin.
    const auto v = vigil::hog_vote(25.0);
    CHECK(v.bin[0] == 0);  // defining direction 10 degrees
    CHECK(v.bin[1] == 1);  // defining direction 30 degrees
    CHECK(12 * v.weight[0] == Approx(3.0));
    CHECK(12 * v.weight[1] == Approx(9.0));
    // On a defining direction the whole vote goes to its bin: 70 degrees is bin 3.
    const auto w = vigil::hog_vote(70.0);
    CHECK(w.bin[0] == 3);
    CHECK(w.weight[0] == Approx(1.0));
    // Between 170 and 10 (+180) degrees the vote wraps: 5 degrees is 3/4 bin 0, 1/4 bin 8.
    const auto x = vigil::hog_vote(5.0);
    CHECK(x.bin[0] == 8);
    CHECK(x.bin[1] == 0);
    CHECK(x.weight[0] == Approx(0.25));
    CHECK(x.weight[1] == Approx(0.75));
    // Unsigned: 205 degrees votes like 25.
    CHECK(vigil::hog_vote(205.0).bin[1] == 1);
    CHECK(vigil::hog_vote(205.0).weight[1] == Approx(0.75));
    // Signed (0-360, 40-degree bins): 25 degrees is 1/8 into bin 0 (centre 20): 7/8 bin 0, 1/8 bin 1.
    const auto s = vigil::hog_vote(25.0, 9, true);
    CHECK(s.bin[0] == 0);
    CHECK(s.weight[0] == Approx(0.875));
}

TEST_CASE("HOG: descriptor sizes (3,780 for 64x128)", "[learn][hog]") {
    CHECK(vigil::hog_parameters::book().descriptor_size() == 3780);  // 7 x 15 blocks x 36
    CHECK(vigil::hog_parameters::book().blocks() == vigil::extent<int>{7, 15});
    CHECK(vigil::hog_parameters::book({64, 64}).descriptor_size() == 1764);  // 7 x 7 x 36
    CHECK(vigil::hog(vigil::hog_parameters::opencv()).descriptor_size() == 3780);
}

TEST_CASE("HOG: the book's L2 blocks on a ramp, by hand", "[learn][hog]") {
    // I(x, y) = x + y: inside the window every gradient is (2, 2), magnitude 2 sqrt 2, 45 degrees,
    // which votes 1/4 to bin 1 (30 deg) and 3/4 to bin 2 (50 deg). An interior block's 4 cells all
    // hold [0, m/4, 3m/4, 0, ...]; the unit vector has 1/sqrt(40) and 3/sqrt(40) in those bins.
    vigil::image<vigil::gray8> ramp(64, 128);
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 64; ++x) ramp(x, y) = static_cast<vigil::gray8>(x + y);
    const vigil::hog h(vigil::hog_parameters::book());
    const auto d = h.compute(ramp.view());
    const std::size_t block = (2 * 15 + 3) * 36;  // block (bx = 2, by = 3): pixels 16..31 x 24..39
    for (int cell = 0; cell < 4; ++cell)
        for (int bin = 0; bin < 9; ++bin) {
            const double expected = bin == 1 ? 1 / std::sqrt(40.0) : bin == 2 ? 3 / std::sqrt(40.0) : 0.0;
            CHECK(d[block + static_cast<std::size_t>(cell * 9 + bin)] == Approx(expected).margin(1e-6));
        }
    // Block (0, 0): column x = 0 mirrors (reflect-101), so dx = I(1) - I(1) = 0 there and its
    // 7 pixels (y = 1..7) of cell (0,0) have (0, 2): 90 degrees = bin 4 whole; (0,0) has (0,0).
    // Cell (0,0): 49 interior-like pixels... rows y = 0 likewise give (2, 0): 0 degrees = half bin 8,
    // half bin 0. Cell (0,0) sums: bin 0: 7 * 1, bin 8: 7 * 1, bin 4: 7 * 2, bins 1/2: 49 * m/4, 49 * 3m/4.
    const double m = 2 * std::sqrt(2.0);
    const double c00[9] = {7.0, 49 * m / 4, 49 * 3 * m / 4, 0, 14.0, 0, 0, 0, 7.0};
    // Cells (1,0) [x 8..15, y 0..7]: row y = 0 has (2, 0) for 8 pixels: 8 to bin 0 and 8 to bin 8,
    // the other 56 are interior. Cell (0,1) [x 0..7, y 8..15]: column x = 0 (8 pixels) gives 16 to bin 4.
    const double c10[9] = {8.0, 56 * m / 4, 56 * 3 * m / 4, 0, 0, 0, 0, 0, 8.0};
    const double c01[9] = {0, 56 * m / 4, 56 * 3 * m / 4, 0, 16.0, 0, 0, 0, 0};
    const double c11[9] = {0, 64 * m / 4, 64 * 3 * m / 4, 0, 0, 0, 0, 0, 0};
    double norm = 0;
    for (const double* c : {c00, c01, c10, c11})
        for (int b = 0; b < 9; ++b) norm += c[b] * c[b];
    norm = std::sqrt(norm);
    // Layout: cells column by column: (0,0), (0,1), (1,0), (1,1).
    const double* cells[4] = {c00, c01, c10, c11};
    for (int cell = 0; cell < 4; ++cell)
        for (int b = 0; b < 9; ++b)
            CHECK(d[static_cast<std::size_t>(cell * 9 + b)] == Approx(cells[cell][b] / norm).margin(1e-6));
}

TEST_CASE("HOG: L2 descriptor is invariant to brightness and contrast (Fig. 4.10c-d)", "[learn][hog]") {
    // A textured window with values in 0..100: adding 50 leaves every difference unchanged, doubling
    // doubles every gradient, so after L2 block normalisation the descriptor is the same.
    vigil::image<vigil::gray8> base(64, 128), brighter(64, 128), contrast(64, 128);
    std::uint32_t s = 1;
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 64; ++x) {
            s = s * 1103515245u + 12345u;
            const int v = static_cast<int>((s >> 16) % 101);
            base(x, y) = static_cast<vigil::gray8>(v);
            brighter(x, y) = static_cast<vigil::gray8>(v + 50);
            contrast(x, y) = static_cast<vigil::gray8>(2 * v);
        }
    const vigil::hog h;
    const auto a = h.compute(base.view()), b = h.compute(brighter.view()), c = h.compute(contrast.view());
    CHECK(a == b);
    for (std::size_t i = 0; i < a.size(); ++i) REQUIRE(c[i] == Approx(a[i]).margin(1e-6));
    // Every block is a unit vector (the book: "generates a unit vector with 36 components").
    for (std::size_t blk = 0; blk < 105; ++blk) {
        double n = 0;
        for (std::size_t i = 0; i < 36; ++i) n += double(a[blk * 36 + i]) * a[blk * 36 + i];
        REQUIRE(std::sqrt(n) == Approx(1.0).epsilon(1e-5));
    }
    // A flat window has no gradients: every block stays zero (documented result, no NaN).
    const vigil::image<vigil::gray8> flat(64, 128, vigil::gray8{77});
    for (float v : h.compute(flat.view())) REQUIRE(v == 0.f);
}

TEST_CASE("padded rows: central_gradient", "[learn][hog][padded]") {
    // 37 x 9 grey in rows of 40 bytes: every pixel's gradient, the mirrored edges included.
    const auto src = vigil_test::random_buffer<vigil::gray8>(37, 9, 1, vigil_test::random_byte);
    const auto padded = vigil_test::padded_copy(src.cview());
    long bad = 0;
    for (int y = 0; y < 9; ++y)
        for (int x = 0; x < 37; ++x) {
            const auto a = vigil::central_gradient(padded.cview(), x, y), b = vigil::central_gradient(src.cview(), x, y);
            bad += a.dx != b.dx || a.dy != b.dy;
        }
    CHECK(bad == 0);
}

TEST_CASE("padded rows: hog::compute, of a window and at a position in an image", "[learn][hog][padded]") {
    // A 101 x 150 image in rows of 104 bytes; windows at the image's edges read mirrored pixels,
    // windows inside read pixels beyond the window: both through the stride.
    const auto src = vigil_test::random_buffer<vigil::gray8>(101, 150, 2, vigil_test::random_byte);
    const auto padded = vigil_test::padded_copy(src.cview());
    for (const auto& params : {vigil::hog_parameters::book(), vigil::hog_parameters::opencv({64, 128}, true)}) {
        const vigil::hog h(params);
        std::vector<float> a(h.descriptor_size()), b(h.descriptor_size());
        for (const vigil::point<int> at : {vigil::point<int>{0, 0}, vigil::point<int>{37, 22}, vigil::point<int>{18, 5}}) {
            h.compute(padded.cview(), at, a);
            h.compute(src.cview(), at, b);
            INFO("window at (" << at.x << ", " << at.y << ")");
            CHECK(a == b);
        }
        const auto window = vigil_test::padded_copy(vigil::sub(src.cview(), {30, 10, 64, 128}));
        const auto contiguous = vigil_test::contiguous_copy(vigil::sub(src.cview(), {30, 10, 64, 128}));
        CHECK(h.compute(window.cview()) == h.compute(contiguous.cview()));
    }
}

TEST_CASE("HOG: bad input gets a clear vigil::error", "[learn][hog]") {
    const vigil::hog h;
    const vigil::image<vigil::gray8> small(32, 64);
    CHECK_THROWS_WITH(h.compute(small.view()), Catch::Contains("differs from the window 64x128"));
    const vigil::image<vigil::gray8> big(100, 200);
    std::vector<float> out(3780);
    CHECK_THROWS_WITH(h.compute(big.view(), {50, 10}, out), Catch::Contains("not inside"));
    std::vector<float> wrong(10);
    CHECK_THROWS_WITH(h.compute(big.view(), {0, 0}, wrong), Catch::Contains("3780"));
    vigil::hog_parameters p;
    p.window = {60, 128};  // (60 - 16) is not a multiple of 8
    CHECK_THROWS_WITH(vigil::hog{p}, Catch::Contains("multiple of the block stride"));
    p = {};
    p.bins = 0;
    CHECK_THROWS_AS(vigil::hog{p}, vigil::error);
    p = {};
    p.window = {8, 8};
    CHECK_THROWS_WITH(vigil::hog{p}, Catch::Contains("larger than the window"));
    CHECK_THROWS_AS(vigil::hog_vote(std::nan("")), vigil::error);
    CHECK_THROWS_AS(vigil::central_gradient(small.view(), 40, 0), vigil::error);
}

#if VIGIL_HAVE_OPENCV
namespace {

struct comparison {
    std::size_t values = 0, within = 0;
    double max_difference = 0;
};

void compare(const std::vector<float>& ours, const std::vector<float>& theirs, comparison& c) {
    REQUIRE(ours.size() == theirs.size());
    for (std::size_t i = 0; i < ours.size(); ++i) {
        const double d = std::abs(double(ours[i]) - theirs[i]);
        c.max_difference = std::max(c.max_difference, d);
        c.within += d <= 1e-5;
        ++c.values;
    }
}

vigil::image_view<const vigil::gray8> view_of(const cv::Mat& m) {
    return {m.ptr<vigil::gray8>(), m.cols, m.rows, vigil::byte_stride(m.step)};
}

}  // namespace
#endif

TEST_CASE("HOG: identical to cv::HOGDescriptor on windows cut from real images", "[learn][hog][opencv]") {
#if VIGIL_HAVE_OPENCV
    const auto path = vigil_test::data_file("kitti_object_sample/image_2/000000.png");
    if (!path) return;
    const cv::Mat grey = cv::imread(path->string(), cv::IMREAD_GRAYSCALE);
    REQUIRE(!grey.empty());
    for (bool gamma : {false, true}) {
        // gamma = true is the default-constructed cv::HOGDescriptor().
        cv::HOGDescriptor cv_hog(cv::Size(64, 128), cv::Size(16, 16), cv::Size(8, 8), cv::Size(8, 8), 9);
        cv_hog.gammaCorrection = gamma;
        const vigil::hog ours(vigil::hog_parameters::opencv({64, 128}, gamma));
        comparison alone, inside;
        std::vector<cv::Point> locations;
        for (int y = 0; y + 128 <= grey.rows; y += 80)
            for (int x = 0; x + 64 <= grey.cols; x += 150) locations.emplace_back(x, y);
        for (const auto& p : locations) {
            // (a) the window as an image of its own: borders mirror.
            const cv::Mat window = grey(cv::Rect(p.x, p.y, 64, 128)).clone();
            std::vector<float> theirs;
            cv_hog.compute(window, theirs);
            compare(ours.compute(view_of(window)), theirs, alone);
            // (b) the window inside the frame: gradients at its edge see the frame's pixels.
            std::vector<float> theirs_inside;
            cv_hog.compute(grey, theirs_inside, cv::Size(), cv::Size(), std::vector<cv::Point>{p});
            std::vector<float> ours_inside(3780);
            ours.compute(view_of(grey), {p.x, p.y}, ours_inside);
            compare(ours_inside, theirs_inside, inside);
        }
        INFO("gamma " << gamma << ": " << locations.size() << " windows; alone " << alone.within << "/" << alone.values
                      << " within 1e-5, max diff " << alone.max_difference << "; inside " << inside.within << "/"
                      << inside.values << ", max diff " << inside.max_difference);
        CHECK(locations.size() >= 20);
        CHECK(alone.max_difference < 1e-5);
        CHECK(inside.max_difference < 1e-5);
        CHECK(alone.within == alone.values);
        CHECK(inside.within == inside.values);
    }
    // Other settings: signed gradients (cv signedGradient), 3x3-cell blocks of 24x24, 4 x 8 cells.
    struct variant {
        const char* name;
        cv::Size block, stride, cell;
        int bins;
        bool signed_gradient;
    };
    const variant variants[] = {{"signed 18 bins", {16, 16}, {8, 8}, {8, 8}, 18, true},
                                {"3x3 cells", {24, 24}, {8, 8}, {8, 8}, 9, false},
                                {"4x8 cells, stride 4x8", {8, 16}, {4, 8}, {4, 8}, 9, false}};
    for (const auto& v : variants) {
        cv::HOGDescriptor cv_hog(cv::Size(64, 128), v.block, v.stride, v.cell, v.bins);
        cv_hog.signedGradient = v.signed_gradient;
        vigil::hog_parameters p = vigil::hog_parameters::opencv();
        p.block_cells = {v.block.width / v.cell.width, v.block.height / v.cell.height};
        p.block_stride = {v.stride.width, v.stride.height};
        p.cell = {v.cell.width, v.cell.height};
        p.bins = v.bins;
        p.signed_gradient = v.signed_gradient;
        p.gaussian_sigma = (v.block.width + v.block.height) / 8.0;
        const vigil::hog ours(p);
        REQUIRE(ours.descriptor_size() == cv_hog.getDescriptorSize());
        comparison c;
        for (int x : {0, 300, 900}) {
            const cv::Mat window = grey(cv::Rect(x, 100, 64, 128)).clone();
            std::vector<float> theirs;
            cv_hog.compute(window, theirs);
            compare(ours.compute(view_of(window)), theirs, c);
        }
        INFO(v.name << ": " << c.within << "/" << c.values << ", max diff " << c.max_difference);
        CHECK(c.max_difference < 1e-5);
    }

    // 64x64 car patches (GTI) with a 64x64 window.
    const auto car = vigil_test::data_file("gti_vehicle_patches_64/vehicles/GTI_MiddleClose/image0000.png");
    if (!car) return;
    const cv::Mat patch = cv::imread(car->string(), cv::IMREAD_GRAYSCALE);
    REQUIRE(patch.size() == cv::Size(64, 64));
    cv::HOGDescriptor cv_hog(cv::Size(64, 64), cv::Size(16, 16), cv::Size(8, 8), cv::Size(8, 8), 9);
    std::vector<float> theirs;
    cv_hog.compute(patch, theirs);
    comparison c;
    compare(vigil::hog(vigil::hog_parameters::opencv({64, 64})).compute(view_of(patch)), theirs, c);
    INFO("64x64 patch: " << c.within << "/" << c.values << ", max diff " << c.max_difference);
    CHECK(c.max_difference < 1e-5);
#else
    vigil_test::skipped("OpenCV not installed");
#endif
}
