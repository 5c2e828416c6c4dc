// Byte strides: every kernel of stereo/ that takes a view, on padded interleaved buffers (rows padded
// past the pixels, the padding poisoned) against the same kernel on a contiguous copy.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <vigil/stereo.hpp>

#include "padded_buffer.hpp"

using namespace vigil;
using vigil_test::check_padded;
using vigil_test::padded_copy;
using vigil_test::poisoned_buffer;

namespace {

constexpr int width = 101, height = 23;  // grey rows of 101 bytes padded to 104

/// A rectified pair: the right image is the left one shifted by 7 pixels, with noise.
struct stereo_pair {
    poisoned_buffer<gray8> left = vigil_test::random_buffer<gray8>(width, height, 1, vigil_test::random_byte);
    poisoned_buffer<gray8> right = poisoned_buffer<gray8>::contiguous(width, height);
    stereo_pair() {
        std::mt19937 rng(2);
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x)
                right.view()(x, y) = x + 7 < width ? static_cast<gray8>(left.cview()(x + 7, y) ^ (rng() & 3)) : vigil_test::random_byte(rng);
    }
};

/// Disparities 0 to 5.25 with a tenth invalid: speckles, holes and left-right mismatches for the
/// post-processing kernels.
poisoned_buffer<float> random_disparities(int w, int h, unsigned seed) {
    return vigil_test::random_buffer<float>(w, h, seed, [](std::mt19937& r) {
        const bool invalid = r() % 10 == 0;
        const auto whole = r() % 6, quarter = r() % 2;
        return invalid ? invalid_disparity : static_cast<float>(whole) + (quarter ? 0.25f : 0.f);
    });
}

bool same_volume(const cost_volume& a, const cost_volume& b) {
    if (a.width() != b.width() || a.height() != b.height() || !(a.range() == b.range())) return false;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
            if (std::memcmp(a.costs(x, y), b.costs(x, y), static_cast<std::size_t>(a.padded_count())) != 0) return false;
    return true;
}

}  // namespace

TEST_CASE("padded rows: census_transform", "[padded]") {
    const stereo_pair pair;
    const auto padded = padded_copy(pair.left.cview());
    for (const census_reference reference : {census_reference::centre, census_reference::mean}) {
        census_options o;
        o.reference = reference;
        const census_image a = census_transform(padded.cview(), o), b = census_transform(pair.left.cview(), o);
        CHECK(vigil_test::same_pixels(a.less.cview(), b.less.cview()));
        CHECK(vigil_test::same_pixels(a.greater.cview(), b.greater.cview()));
    }
    CHECK(padded.padding_intact());
}

TEST_CASE("padded rows: census_cost_volume", "[padded]") {
    const stereo_pair pair;
    const auto left = padded_copy(pair.left.cview()), right = padded_copy(pair.right.cview());
    for (const census_comparison comparison :
         {census_comparison::binary, census_comparison::ternary_hamming, census_comparison::ternary_eq_3_24}) {
        census_options o;
        o.comparison = comparison;
        const disparity_range range{2, 20};
        const cost_volume a = census_cost_volume(left.cview(), right.cview(), range, o);
        cost_volume b;
        census_cost_volume(pair.left.cview(), pair.right.cview(), range, o, b);
        CHECK(same_volume(a, b));
    }
}

TEST_CASE("padded rows: ssd and ssd_cost_volume (Eq. 3.22)", "[padded]") {
    const stereo_pair pair;
    const auto left = padded_copy(pair.left.cview()), right = padded_copy(pair.right.cview());
    const disparity_range range{0, 16};
    CHECK(same_volume(ssd_cost_volume(left.cview(), right.cview(), range), ssd_cost_volume(pair.left.cview(), pair.right.cview(), range)));
    long bad = 0;
    for (int y = 0; y < height; y += 2)
        for (int x = 9; x < width; x += 3)
            bad += ssd(left.cview(), right.cview(), x, y, 9, 2) != ssd(pair.left.cview(), pair.right.cview(), x, y, 9, 2);
    CHECK(bad == 0);
}

TEST_CASE("padded rows: left_right_check", "[padded]") {
    const auto right = random_disparities(37, 9, 3);
    const auto padded_right = padded_copy(right.cview());
    std::size_t removed[2] = {};
    int run = 0;
    check_padded<float>(random_disparities(37, 9, 4).cview(), 37, 9, [&](auto in, auto out) {
        copy(in, out);
        removed[run] = left_right_check(out, run == 0 ? padded_right.cview() : right.cview());
        ++run;
    });
    CHECK(removed[0] == removed[1]);
    CHECK(removed[0] > 0);
}

TEST_CASE("padded rows: disparity_to_depth", "[padded]") {
    const canonical_stereo rig{700, 0.5, 0, 0, 3};
    check_padded<float>(random_disparities(37, 9, 5).cview(), 37, 9,
                        [&](auto in, auto out) { disparity_to_depth(in, rig, out); });
    const auto disparities = random_disparities(37, 9, 6);
    const auto padded = padded_copy(disparities.cview());
    CHECK(vigil_test::same_pixels(disparity_to_depth(padded.cview(), rig).cview(), disparity_to_depth(disparities.cview(), rig).cview()));
}

TEST_CASE("padded rows: fill_invalid_disparities", "[padded]") {
    check_padded<float>(random_disparities(37, 9, 7).cview(), 37, 9, [](auto in, auto out) {
        copy(in, out);
        CHECK(fill_invalid_disparities(out) > 0);
    });
}

TEST_CASE("padded rows: remove_speckles", "[padded]") {
    check_padded<float>(random_disparities(37, 9, 8).cview(), 37, 9, [](auto in, auto out) {
        copy(in, out);
        CHECK(remove_speckles(out, 3, 0.5f) > 0);
    });
}

TEST_CASE("padded rows: decode_disparity (8 and 16 bits)", "[padded]") {
    const auto bytes = vigil_test::random_buffer<std::uint8_t>(37, 9, 9, vigil_test::random_byte);
    const auto words = vigil_test::random_buffer<std::uint16_t>(37, 9, 10, [](std::mt19937& r) { return static_cast<std::uint16_t>(r() % 4000); });
    const auto padded_bytes = padded_copy(bytes.cview());
    const auto padded_words = padded_copy(words.cview());
    CHECK(vigil_test::same_pixels(decode_disparity(padded_bytes.cview()).cview(), decode_disparity(bytes.cview()).cview()));
    CHECK(vigil_test::same_pixels(decode_disparity(padded_words.cview(), 256.f).cview(), decode_disparity(words.cview(), 256.f).cview()));
}

TEST_CASE("padded rows: compare_disparities", "[padded]") {
    const auto computed = random_disparities(37, 9, 11), truth = random_disparities(37, 9, 12);
    const auto padded_computed = padded_copy(computed.cview()), padded_truth = padded_copy(truth.cview());
    const disparity_errors a = compare_disparities(padded_computed.cview(), padded_truth.cview(), 1.f, 1);
    const disparity_errors b = compare_disparities(computed.cview(), truth.cview(), 1.f, 1);
    CHECK(a.known > 0);
    CHECK(a.known == b.known);
    CHECK(a.bad == b.bad);
    CHECK(a.missing == b.missing);
    CHECK(a.absolute_error_sum == b.absolute_error_sum);
}
