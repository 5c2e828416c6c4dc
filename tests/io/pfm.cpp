// Tests of vigil/io/pfm.hpp: hand-made PFM bytes (both byte orders, rows bottom to top), a round
// trip, every malformed-header case giving vigil::error, and the real Middlebury file.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vigil/io/pfm.hpp>

#include "error_forms.hpp"
#include "samples.hpp"
#include "padded_buffer.hpp"
#include "test_data.hpp"

using namespace vigil;

namespace {
std::string little(float v) {
    std::uint32_t w;
    std::memcpy(&w, &v, 4);
    std::string s(4, '\0');
    for (int i = 0; i < 4; ++i) s[static_cast<std::size_t>(i)] = static_cast<char>((w >> (8 * i)) & 0xff);
    return s;
}
std::string big(float v) {
    std::string s = little(v);
    return {s[3], s[2], s[1], s[0]};
}
}  // namespace

TEST_CASE("pfm: hand-made little-endian file, rows bottom to top") {
    // 2 x 2: the file's first row is the image's bottom row.
    const std::string file = "Pf\n2 2\n-1.0\n" + little(3) + little(4) + little(1) + little(2);
    const image<float> img = parse_pfm(file);
    REQUIRE(img.width() == 2);
    REQUIRE(img.height() == 2);
    CHECK(img(0, 0) == 1.0f);
    CHECK(img(1, 0) == 2.0f);
    CHECK(img(0, 1) == 3.0f);
    CHECK(img(1, 1) == 4.0f);
}

TEST_CASE("pfm: big-endian file and infinity kept as stored") {
    const std::string file = "Pf 3 1 1.0\n" + big(0.5f) + big(std::numeric_limits<float>::infinity()) + big(-2.25f);
    const image<float> img = parse_pfm(file);
    CHECK(img(0, 0) == 0.5f);
    CHECK(std::isinf(img(1, 0)));
    CHECK(img(2, 0) == -2.25f);
}

TEST_CASE("pfm: round trip through format_pfm") {
    image<float> a(3, 2);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x) a(x, y) = static_cast<float>(10 * y + x) + 0.25f;
    const std::string bytes = format_pfm(a);
    CHECK(bytes.rfind("Pf\n3 2\n-1\n", 0) == 0);
    const image<float> b = parse_pfm(bytes);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x) CHECK(b(x, y) == a(x, y));
}

TEST_CASE("padded rows: format_pfm and write_pfm", "[padded]") {
    // Float rows of 148 bytes padded to 152: the same file as the contiguous image.
    const auto src = vigil_test::random_buffer<float>(37, 9, 1, [](std::mt19937& r) {
        return std::uniform_real_distribution<float>(-100.f, 100.f)(r);
    });
    const auto padded = vigil_test::padded_copy(src.cview());
    REQUIRE(padded.cview().stride_bytes() == 152);
    const std::string bytes = format_pfm(padded.cview());
    CHECK(bytes == format_pfm(src.cview()));
    const auto path = std::filesystem::temp_directory_path() / "vigil_padded.pfm";
    write_pfm(path, padded.cview());
    CHECK(vigil_test::same_pixels(read_pfm(path).cview(), src.cview()));
    std::filesystem::remove(path);
}

TEST_CASE("pfm: malformed files give vigil::error") {
    const std::string data4 = little(1);
    const char* cases[] = {
        "",                    // empty
        "P",                   // truncated magic
        "P5\n1 1\n-1\n",       // not a PFM
        "PF\n1 1\n-1\n",       // colour
        "Pf1 1\n-1\n",         // no space after the magic
        "Pf\n",                // no width
        "Pf\n1\n",             // no height
        "Pf\nx 1\n-1\n",       // non-numeric width
        "Pf\n1 -1\n-1\n",      // negative height
        "Pf\n0 1\n-1\n",       // zero width
        "Pf\n70000 1\n-1\n",   // too wide
        "Pf\n65536 65536\n-1\n",  // too many pixels
        "Pf\n1 1\n",           // no scale
        "Pf\n1 1\n0\n",        // zero scale
        "Pf\n1 1\nnan\n",      // NaN scale
        "Pf\n1 1\n-1x\n",      // junk in the scale
        "Pf\n1 1\n-1",         // nothing after the scale
        "Pf\n2 1\n-1\n",       // no data
        "Pf\n1 1\n-1\n12345678901234567890123456789012345678901234567890",  // too much data
        "Pf\n11111111111111111111111111111111111111111111111111 1\n-1\n",  // over-long token
    };
    for (const char* c : cases) {
        INFO(c);
        CHECK_THROWS_AS(parse_pfm(c), vigil::error);
    }
    CHECK_THROWS_AS(parse_pfm("Pf\n1 1\n-1\n" + data4 + "x"), vigil::error);  // one byte too many
    CHECK_THROWS_AS(parse_pfm("Pf\n1 1\n-1\n" + data4.substr(0, 3)), vigil::error);  // one too few
    CHECK_NOTHROW(parse_pfm("Pf\n1 1\n-1\n" + data4));
    CHECK_THROWS_AS(read_pfm("/nonexistent/file.pfm"), vigil::error);
    try {
        (void)parse_pfm("Pf\n2 1\n-1\n", "disp.pfm");
    } catch (const vigil::error& e) {
        CHECK(std::string(e.what()).find("disp.pfm") != std::string::npos);
        CHECK(std::string(e.what()).find("8 data bytes") != std::string::npos);
    }
}

TEST_CASE("pfm: the shared malformed files give their full messages, thrown and returned") {
    for (const auto& c : vigil_test::pfm_error_cases()) {
        INFO(c.text);
        vigil_test::check_same_error([&] { return try_parse_pfm(c.text, "disp.pfm"); }, [&] { return parse_pfm(c.text, "disp.pfm"); }, c.message);
    }
}

TEST_CASE("pfm: try_parse_pfm and try_read_pfm return what parse_pfm and read_pfm throw") {
    const std::pair<std::string, const char*> bad[] = {
        {"", "read_pfm: disp.pfm: expected the magic 'Pf'"},
        {"PF\n1 1\n-1\n", "colour PFM ('PF') is not supported"},
        {"Pf\nx 1\n-1\n", "expected the width as a decimal integer, got 'x'"},
        {"Pf\n1 1\n0\n", "expected a finite, non-zero scale, got '0'"},
        {"Pf\n2 1\n-1\n", "expected 8 data bytes for 2x1 floats, got 0"},
    };
    for (const auto& [text, expected] : bad) {
        INFO(text);
        // clang 14 cannot capture a structured binding: by name
        vigil_test::same_failure(try_parse_pfm(text, "disp.pfm"), [&input = text] { return parse_pfm(input, "disp.pfm"); }, expected);
    }
    vigil_test::same_failure(try_read_pfm("/nonexistent/file.pfm"), [] { return read_pfm("/nonexistent/file.pfm"); },
                             "read_pfm: cannot open '/nonexistent/file.pfm': no such file");
    const auto one = try_parse_pfm("Pf\n1 1\n-1\n" + little(1));
    REQUIRE(one);
    CHECK(one->cview()(0, 0) == parse_pfm("Pf\n1 1\n-1\n" + little(1)).cview()(0, 0));
}

TEST_CASE("pfm: the Middlebury motorcycle ground truth") {
    const auto path = vigil_test::data_file("skimage_faces_stereo/motorcycle_disp.pfm");
    if (!path) return;
    const image<float> d = read_pfm(*path);
    CHECK(d.width() == 741);  // SOURCE.txt: float32 (500, 741)
    CHECK(d.height() == 500);
    // The first stored float (bytes 62 e5 6b 42 after the 16-byte header, little-endian) is
    // 0x426be562 = 58.974... and belongs to the bottom-left pixel.
    CHECK(d(0, 499) == Approx(58.974).margin(0.001));
    std::size_t unknown = 0;
    for (int y = 0; y < d.height(); ++y)
        for (int x = 0; x < d.width(); ++x) unknown += std::isinf(d(x, y));
    CHECK(unknown > 0);
    CHECK(unknown < 741 * 500 / 2);
}
