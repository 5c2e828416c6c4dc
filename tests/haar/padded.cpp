// Byte strides: every kernel of haar/ that takes a view, on padded interleaved buffers (rows padded
// past the pixels, the padding poisoned) against the same kernel on a contiguous copy.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vigil/haar.hpp>

#include "padded_buffer.hpp"
#include "test_data.hpp"
#if VIGIL_HAVE_STB
#include <vigil/io/image_file.hpp>
#endif

using namespace vigil;
using vigil_test::padded_copy;
using vigil_test::poisoned_buffer;

TEST_CASE("padded rows: feature_value and lbp_code read padded integrals", "[padded]") {
    const int w = 37, h = 21;  // 38 x 22 integrals: 152-byte rows padded to 156
    const auto src = vigil_test::random_buffer<gray8>(w, h, 1, vigil_test::random_byte);
    auto sum = poisoned_buffer<std::int32_t>::padded(w + 1, h + 1), tilted = poisoned_buffer<std::int32_t>::padded(w + 1, h + 1);
    auto sum_c = poisoned_buffer<std::int32_t>::contiguous(w + 1, h + 1);
    auto tilted_c = poisoned_buffer<std::int32_t>::contiguous(w + 1, h + 1);
    integral(src.cview(), sum.view());
    tilted_integral(src.cview(), tilted.view());
    integral(src.cview(), sum_c.view());
    tilted_integral(src.cview(), tilted_c.view());
    const haar_shape shapes[] = {haar_shapes::edge_horizontal, haar_shapes::edge_vertical, haar_shapes::line_horizontal,
                                 haar_shapes::line_vertical, haar_shapes::centre_surround, haar_shapes::diagonal};
    long compared = 0, bad = 0;
    for (const haar_shape& shape : shapes) {
        const haar_feature f = make_feature(shape, 0, 0, {2, 3});
        for (int y = 0; y + shape.cells.height * 3 <= h; ++y)
            for (int x = 0; x + shape.cells.width * 2 <= w; ++x, ++compared)
                bad += feature_value(f, sum.cview(), {x, y}) != feature_value(f, sum_c.cview(), {x, y});
    }
    // The tilted edge on 2x2 cells at (6, 0) reads tilted entries in columns 4..10 and rows 0..8.
    const haar_feature t = make_feature(haar_shapes::tilted_edge, 6, 0, {2, 2});
    for (int y = 0; y + 9 <= h; ++y)
        for (int x = 0; x + 13 <= w; ++x, ++compared)
            bad += feature_value(t, tilted.cview(), {x, y}) != feature_value(t, tilted_c.cview(), {x, y});
    const lbp_feature l{{0, 0, 3, 2}};
    for (int y = 0; y + 6 <= h; ++y)
        for (int x = 0; x + 9 <= w; ++x, ++compared)
            bad += lbp_code(l, sum.cview(), {x, y}) != lbp_code(l, sum_c.cview(), {x, y});
    INFO(compared << " feature values");
    CHECK(compared > 1000);
    CHECK(bad == 0);
}

#if VIGIL_HAVE_STB
namespace {
/// A photo with a face, cut to an odd width (301: rows of 301 bytes padded to 304).
std::optional<image<gray8>> face_photo() {
    const auto path = vigil_test::data_file("skimage_faces_stereo/astronaut.png");
    if (!path) return std::nullopt;
    const image<gray8> full = read_gray(*path);
    return image<gray8>(sub(full.cview(), {101, 0, 301, 300}));
}
std::optional<cascade> cascade_file(const std::string& name) {
    const auto path = vigil_test::data_file("opencv_cascades/" + name);
    if (!path) return std::nullopt;
    return load_cascade(path->string());
}
}  // namespace

TEST_CASE("padded rows: detect (Haar and LBP cascades, ROI, scalar and SIMD scanners)", "[padded]") {
    const auto photo = face_photo();
    if (!photo) return;
    const auto padded = padded_copy(photo->cview());
    const auto contiguous = vigil_test::contiguous_copy(photo->cview());
    REQUIRE(padded.cview().stride_bytes() == 304);
    for (const char* name : {"haarcascades/haarcascade_frontalface_alt2.xml", "lbpcascades/lbpcascade_frontalface_improved.xml"}) {
        const auto c = cascade_file(name);
        if (!c) continue;
        for (const bool simd : {false, true})
            for (const bool roi : {false, true}) {
                detect_params p;
                p.simd = simd;
                p.min_neighbors = 0;  // every raw window: the strictest comparison
                if (roi) p.roi = rect<int>{7, 5, 250, 271};
                const auto expected = detect(*c, contiguous.cview(), p);
                INFO(name << (simd ? ", SIMD" : ", scalar") << (roi ? ", ROI" : ""));
                CHECK_FALSE(expected.empty());
                CHECK(detect(*c, padded.cview(), p) == expected);
            }
    }
    CHECK(padded.padding_intact());
}

TEST_CASE("padded rows: evaluate_window", "[padded]") {
    const auto photo = face_photo();
    const auto c = cascade_file("haarcascades/haarcascade_frontalface_alt2.xml");
    if (!photo || !c) return;
    const auto padded = padded_copy(photo->cview());
    const auto contiguous = vigil_test::contiguous_copy(photo->cview());
    long compared = 0, bad = 0;
    int deepest = -1;
    for (int y = 0; y + c->window.height <= photo->height(); y += 7)
        for (int x = 0; x + c->window.width <= photo->width(); x += 7, ++compared) {
            const window_result a = evaluate_window(*c, padded.cview(), {x, y});
            const window_result b = evaluate_window(*c, contiguous.cview(), {x, y});
            bad += a.passed != b.passed || a.stage != b.stage || a.stage_sum != b.stage_sum;
            deepest = std::max(deepest, a.stage);
        }
    INFO(compared << " windows, the deepest reaching stage " << deepest);
    CHECK(bad == 0);
    CHECK(deepest >= 5);  // windows that got far: many features compared, not only stage 0
}
#else
TEST_CASE("padded rows: detect (Haar and LBP cascades, ROI, scalar and SIMD scanners)", "[padded]") {
    vigil_test::skipped("stb not installed: no photo to detect in");
}
TEST_CASE("padded rows: evaluate_window", "[padded]") { vigil_test::skipped("stb not installed: no photo"); }
#endif
