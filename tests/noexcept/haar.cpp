// The cascade engine without exceptions or RTTI: the try_ forms of the XML and .vgc readers return
// the messages the normal tests see thrown (tests/haar/reference.hpp), a real cascade loads, goes
// through the .vgc format unchanged, and detects OpenCV's rectangles (stored in reference.hpp and
// checked against cv::CascadeClassifier by tests/haar/detect.cpp).
#include <algorithm>
#include <array>
#include <vector>
#include <vigil/haar.hpp>
#include <vigil/io/image_file.hpp>

#include "../haar/reference.hpp"
#include "../support/test_data.hpp"
#include "check.hpp"

static_assert(!VIGIL_EXCEPTIONS, "vigil detects -fno-exceptions");

namespace {

void malformed_cascades() {
    for (const auto& c : vigil_test::cascade_error_cases()) {
        const auto r = vigil::try_parse_cascade(c.text, "t.xml");
        NOEXCEPT_CHECK(!r.has_value());
        NOEXCEPT_CHECK_EQUAL(r.message(), c.message);
    }
    NOEXCEPT_CHECK_EQUAL(vigil::try_load_cascade("/nonexistent/c.xml").message(),
                         "load_cascade: cannot open '/nonexistent/c.xml': no such file");
    const std::vector<std::uint8_t> junk{0x89, 'V', 'G', 'C', '\r', '\n', 0x1A, '\n', 1, 2};
    NOEXCEPT_CHECK_EQUAL(vigil::try_decode_cascade(junk, "j.vgc").message(),
                         "j.vgc: offset 0: file of 10 bytes is shorter than the header");
}

std::vector<std::array<int, 5>> sorted(const std::vector<vigil::detection>& d) {
    std::vector<std::array<int, 5>> out;
    for (const auto& x : d) out.push_back({x.box.x, x.box.y, x.box.width, x.box.height, x.neighbors});
    std::sort(out.begin(), out.end());
    return out;
}

void reference_detections() {
    for (const auto& r : vigil_test::reference_detections()) {
        const auto image_path = vigil_test::data_file(r.image);
        const auto cascade_path = vigil_test::data_file(r.cascade);
        if (!image_path || !cascade_path) return;  // SKIPPED printed
        const auto loaded = vigil::try_load_cascade(*cascade_path);
        const auto grey = vigil::try_read_gray(*image_path);
        if (!NOEXCEPT_CHECK(loaded.has_value() && grey.has_value())) return;
        // Through the .vgc format and back: the same cascade.
        const auto bytes = vigil::try_encode_cascade(*loaded);
        if (!NOEXCEPT_CHECK(bytes.has_value())) return;
        const auto decoded = vigil::try_decode_cascade(*bytes, "memory");
        if (!NOEXCEPT_CHECK(decoded.has_value())) return;
        NOEXCEPT_CHECK(*decoded == *loaded);
        vigil::detect_params p;
        p.scale_factor = r.scale_factor;
        p.min_neighbors = r.min_neighbors;
        NOEXCEPT_CHECK(sorted(vigil::detect(*decoded, grey->cview(), p)) == r.boxes);
    }
}

}  // namespace

int main() {
    malformed_cascades();
    reference_detections();
    return noexcept_report();
}
