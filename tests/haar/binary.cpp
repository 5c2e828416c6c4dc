// Tests of the vigil cascade format (vigil/haar/binary.hpp): the byte layout against a cascade
// encoded by hand (bytes and checksum worked out with Python's struct and zlib.crc32, see the
// comment at `tiny_bytes`), the checksum against the CRC-32 check value, a round trip of every
// cascade of the data folders (== value for value, and detections equal to OpenCV's on the XML),
// and damaged files: every truncation, every bit flip, patched checksums, hostile counts.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>
#include <vigil/haar/binary.hpp>
#include <vigil/haar/detect.hpp>
#include <vigil/haar/load.hpp>

#include "error_forms.hpp"
#include "test_data.hpp"
#if VIGIL_HAVE_OPENCV
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/objdetect.hpp>
#endif

using namespace vigil;
using Catch::Matchers::Contains;

namespace {

// A one-stage Haar cascade on a 4x2 window: one stump on a two-rectangle feature.
cascade tiny_cascade() {
    cascade c;
    c.window = {4, 2};
    c.stages = {{0, 1, -0.5f}};
    c.trees = {{0, 1, 0}};
    c.nodes = {{0, 0.25f, 0, -1}};
    c.leaves = {-1.0f, 1.0f};
    haar_feature f;
    f.count = 2;
    f.rects[0] = {{0, 0, 4, 2}, -1.0f};
    f.rects[1] = {{2, 0, 2, 2}, 2.0f};
    c.haar_features = {f};
    return c;
}

// tiny_cascade() by the layout of binary.hpp, written independently of the encoder with Python:
//   b = magic + pack('<I',1) + bytes(4) + pack('<HHHH',4,2,0,0) + pack('<IIII',1,1,1,1)
//     + pack('<If',1,-0.5) + pack('<I',1) + pack('<Ifii',0,0.25,0,-1) + pack('<ff',-1,1)
//     + bytes([2,0]) + pack('<hhhhf',0,0,4,2,-1) + pack('<hhhhf',2,0,2,2,2)
//   zlib.crc32(b) == 0x8B08094D, appended little-endian.
constexpr std::array<std::uint8_t, 106> tiny_bytes{
    0x89, 0x56, 0x47, 0x43, 0x0D, 0x0A, 0x1A, 0x0A,  // magic
    0x01, 0x00, 0x00, 0x00,                          // version 1
    0x00, 0x00, 0x00, 0x00,                          // Haar, reserved
    0x04, 0x00, 0x02, 0x00, 0x00, 0x00, 0x00, 0x00,  // window 4x2, categories 0, reserved
    0x01, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00,  // 1 stage, 1 tree
    0x01, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00,  // 1 node, 1 feature
    0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xBF,  // stage: 1 tree, threshold -0.5
    0x01, 0x00, 0x00, 0x00,                          // tree: 1 node
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x3E,  // node: feature 0, threshold 0.25
    0x00, 0x00, 0x00, 0x00, 0xFF, 0xFF, 0xFF, 0xFF,  //       left 0, right -1
    0x00, 0x00, 0x80, 0xBF, 0x00, 0x00, 0x80, 0x3F,  // leaves -1, 1
    0x02, 0x00,                                      // feature: 2 rectangles, upright
    0x00, 0x00, 0x00, 0x00, 0x04, 0x00, 0x02, 0x00, 0x00, 0x00, 0x80, 0xBF,  // [0 0 4 2] x -1
    0x02, 0x00, 0x00, 0x00, 0x02, 0x00, 0x02, 0x00, 0x00, 0x00, 0x00, 0x40,  // [2 0 2 2] x 2
    0x4D, 0x09, 0x08, 0x8B};                                                 // CRC-32

std::vector<std::uint8_t> with_crc(std::vector<std::uint8_t> b) {
    const std::uint32_t c = crc32(std::span<const std::uint8_t>(b).first(b.size() - 4));
    for (int k = 0; k < 4; ++k) b[b.size() - 4 + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(c >> (8 * k));
    return b;
}

void put_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) b[at + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(v >> (8 * k));
}

std::vector<std::filesystem::path> data_cascades() {
    std::vector<std::filesystem::path> out;
    const auto root = vigil_test::data_root();
    if (!root) return out;
    for (const char* folder : {"opencv_cascades/haarcascades", "opencv_cascades/lbpcascades", "vehicle_cascade_cars_xml",
                               "vehicle_cascade_vbajpai"}) {
        if (!std::filesystem::is_directory(*root / folder)) continue;
        for (const auto& e : std::filesystem::directory_iterator(*root / folder))
            if (e.path().extension() == ".xml") out.push_back(e.path());
    }
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace

TEST_CASE("vgc: CRC-32 check value") {
    // The standard check value of CRC-32/ISO-HDLC (zlib's crc32): "123456789" -> 0xCBF43926.
    constexpr std::array<std::uint8_t, 9> digits{'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    static_assert(crc32(digits) == 0xCBF43926u);
    CHECK(crc32({}) == 0u);
}

TEST_CASE("vgc: the byte layout of a hand-encoded cascade") {
    const auto bytes = encode_cascade(tiny_cascade());
    CHECK(std::vector<std::uint8_t>(tiny_bytes.begin(), tiny_bytes.end()) == bytes);
    const cascade back = decode_cascade(tiny_bytes);
    CHECK(back == tiny_cascade());
    CHECK(is_cascade_binary(tiny_bytes));
}

TEST_CASE("vgc: every data cascade round-trips value for value, through memory and files") {
    const auto files = data_cascades();
    if (files.empty()) {
        vigil_test::skipped("no cascade folders in the data");
        return;
    }
    const auto dir = std::filesystem::temp_directory_path() / "vigil_test_vgc";
    std::filesystem::create_directories(dir);
    int lbp = 0, trees = 0;
    for (const auto& xml : files) {
        INFO(xml.string());
        const cascade c = load_cascade(xml.string());
        const auto bytes = encode_cascade(c);
        CHECK(decode_cascade(bytes) == c);
        const auto vgc = (dir / xml.filename()).replace_extension(".vgc").string();
        save_cascade(c, vgc);
        CHECK(load_cascade_binary(vgc) == c);
        CHECK(load_cascade(vgc) == c);  // the format-sniffing loader
        CHECK(std::filesystem::file_size(vgc) == bytes.size());
        CHECK(bytes.size() * 3 < std::filesystem::file_size(xml));  // far smaller than its XML
        lbp += c.kind == feature_kind::lbp;
        trees += !c.stump_based();
    }
    std::filesystem::remove_all(dir);
    CHECK(files.size() >= 20);
    CHECK(lbp >= 3);    // the LBP layout (subsets, blocks) is covered
    CHECK(trees >= 3);  // and trees of more than one node
}

#if VIGIL_HAVE_OPENCV
TEST_CASE("vgc: a cascade read from .vgc detects what OpenCV detects with the XML") {
    const auto xml = vigil_test::data_file("opencv_cascades/lbpcascades/lbpcascade_frontalface_improved.xml");
    const auto photo = vigil_test::data_file("yale_faces_original/pgm/03_normal.pgm");
    if (!xml || !photo) return;
    const auto vgc = (std::filesystem::temp_directory_path() / "vigil_test_lbp.vgc").string();
    save_cascade(load_cascade(xml->string()), vgc);
    const cascade c = load_cascade(vgc);
    std::filesystem::remove(vgc);
    const cv::Mat grey = cv::imread(photo->string(), cv::IMREAD_GRAYSCALE);
    REQUIRE_FALSE(grey.empty());
    const image_view<const gray8> view(grey.data, grey.cols, grey.rows, byte_stride(grey.step));
    detect_params p;
    p.min_neighbors = 0;
    std::vector<std::array<int, 4>> ours, theirs;
    for (const auto& d : detect(c, view, p)) ours.push_back({d.box.x, d.box.y, d.box.width, d.box.height});
    cv::setNumThreads(1);
    cv::CascadeClassifier opencv(xml->string());
    std::vector<cv::Rect> r;
    opencv.detectMultiScale(grey, r, 1.1, 0, 0);
    for (const auto& b : r) theirs.push_back({b.x, b.y, b.width, b.height});
    std::sort(ours.begin(), ours.end());
    std::sort(theirs.begin(), theirs.end());
    CHECK(ours == theirs);
    CHECK(ours.size() > 3);
}
#endif

TEST_CASE("validate: tree branches that would loop or overflow") {
    // A two-node tree: node 0 goes to node 1 or leaf 0; node 1 to leaves 1 and 2.
    cascade c = tiny_cascade();
    c.trees = {{0, 2, 0}};
    c.nodes = {{0, 0.25f, 1, 0}, {0, 0.5f, -1, -2}};
    c.leaves = {1.0f, 2.0f, 3.0f};
    CHECK_NOTHROW(validate(c));
    SECTION("a branch back to the node itself (detect would walk the tree forever)") {
        c.nodes[1].left = 1;
        CHECK_THROWS_WITH(validate(c, "loop"), Contains("loop: tree 0 node 1: branch back to node 1"));
    }
    SECTION("a leaf index of INT_MIN (found by fuzzing: -branch overflowed)") {
        c.nodes[1].right = std::numeric_limits<int>::min();
        CHECK_THROWS_WITH(validate(c, "min"), Contains("leaf 2147483648 outside the tree"));
    }
}

TEST_CASE("vgc: try_decode_cascade returns what decode_cascade throws, for every truncation and byte value") {
    const std::vector<std::uint8_t> good(tiny_bytes.begin(), tiny_bytes.end());
    for (std::size_t n = 0; n < good.size(); ++n) {
        const auto cut = std::span<const std::uint8_t>(good).first(n);
        vigil_test::same_failure(try_decode_cascade(cut, "cut.vgc"), [&] { return decode_cascade(cut, "cut.vgc"); }, "cut.vgc: ");
    }
    int errors = 0, valid = 0;
    for (std::size_t i = 0; i + 4 < good.size(); ++i)
        for (int v = 0; v < 256; ++v) {
            auto b = good;
            b[i] = static_cast<std::uint8_t>(v);
            b = with_crc(b);
            const auto tried = try_decode_cascade(b, "patched.vgc");
            if (!tried) {
                ++errors;
                vigil_test::same_failure(tried, [&] { return decode_cascade(b, "patched.vgc"); }, "patched.vgc: ");
            } else {
                ++valid;
                CHECK(*tried == decode_cascade(b, "patched.vgc"));
            }
        }
    CHECK(errors > 0);
    CHECK(valid > 0);
    cascade too_wide = decode_cascade(good, "tiny.vgc");
    too_wide.window.width = 70000;
    too_wide.haar_features.clear();  // invalid already: try_encode_cascade reports validate's error
    vigil_test::same_failure(try_encode_cascade(too_wide), [&] { return encode_cascade(too_wide); }, "encode_cascade: ");
    vigil_test::same_failure(try_load_cascade_binary("/nonexistent/c.vgc"), [] { return load_cascade_binary("/nonexistent/c.vgc"); },
                             "load_cascade_binary: cannot open '/nonexistent/c.vgc': no such file");
}

TEST_CASE("vgc: damaged files give vigil::error naming the offset") {
    const std::vector<std::uint8_t> good(tiny_bytes.begin(), tiny_bytes.end());

    SECTION("every truncation") {
        for (std::size_t n = 0; n < good.size(); ++n)
            CHECK_THROWS_AS(decode_cascade(std::span<const std::uint8_t>(good).first(n), "cut.vgc"), error);
        CHECK_THROWS_WITH(decode_cascade(std::span<const std::uint8_t>(good).first(50), "cut.vgc"),
                          Contains("cut.vgc: offset") && Contains("checksum"));
    }
    SECTION("every single-bit flip is caught by the checksum") {
        for (std::size_t i = 0; i < good.size(); ++i)
            for (int bit = 0; bit < 8; ++bit) {
                auto b = good;
                b[i] ^= static_cast<std::uint8_t>(1u << bit);
                CHECK_THROWS_AS(decode_cascade(b, "flip.vgc"), error);
            }
    }
    SECTION("every byte value at every position, checksum patched: an error or a valid cascade") {
        for (std::size_t i = 0; i + 4 < good.size(); ++i)
            for (int v = 0; v < 256; ++v) {
                auto b = good;
                b[i] = static_cast<std::uint8_t>(v);
                b = with_crc(b);
                try {
                    const cascade c = decode_cascade(b, "patched.vgc");  // validated by decode
                    CHECK(encode_cascade(c) == b);  // and there is one encoding per cascade
                } catch (const error&) {
                }
            }
    }
    SECTION("wrong magic: an XML file handed to the binary reader") {
        const std::string text = "<?xml version=\"1.0\"?><opencv_storage></opencv_storage>";
        const std::vector<std::uint8_t> b(text.begin(), text.end());
        CHECK_THROWS_WITH(decode_cascade(b, "face.xml"), Contains("face.xml") && Contains("magic"));
    }
    SECTION("a newer version") {
        auto b = good;
        put_u32(b, 8, 2);
        CHECK_THROWS_WITH(decode_cascade(with_crc(b), "v2.vgc"), Contains("offset 8") && Contains("version 2"));
    }
    SECTION("hostile counts are refused before anything is allocated") {
        auto b = good;
        put_u32(b, 24, 0xFFFFFFFFu);  // 4 billion stages in a 106-byte file
        CHECK_THROWS_WITH(decode_cascade(with_crc(b), "big.vgc"), Contains("4294967295 stages cannot fit"));
        b = good;
        put_u32(b, 32, 0x10000000u);  // nodes: each fits alone, the tables together do not
        CHECK_THROWS_WITH(decode_cascade(with_crc(b), "big.vgc"), Contains("cannot fit") || Contains("need at least"));
    }
    SECTION("trailing bytes") {
        auto b = good;
        b.insert(b.end() - 4, 0x00);
        CHECK_THROWS_WITH(decode_cascade(with_crc(b), "long.vgc"), Contains("1 bytes after the last table"));
    }
    SECTION("a consistent file with an inconsistent cascade fails validate()") {
        auto b = good;
        b[80] = 0x05;  // the first rectangle's y: [0 5 4 2] leaves the 4x2 window
        CHECK_THROWS_WITH(decode_cascade(with_crc(b), "wide.vgc"), Contains("wide.vgc") && Contains("leaves the 4x2 window"));
    }
    SECTION("encoding refuses what the format cannot hold") {
        cascade c = tiny_cascade();
        c.window = {70000, 2};
        c.haar_features[0].rects[0].box.width = 70000;
        c.haar_features[0].rects[1].box.x = 2;
        CHECK_THROWS_AS(encode_cascade(c), error);
        CHECK_THROWS_WITH(encode_cascade(cascade{}), Contains("window"));
    }
    SECTION("a file that cannot be opened") {
        CHECK_THROWS_WITH(load_cascade_binary("/nonexistent/face.vgc"), Contains("cannot open '/nonexistent/face.vgc': no such file"));
    }
}
