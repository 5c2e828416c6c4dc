// The file formats without exceptions or RTTI: the try_ forms of the .pts, PFM and image readers
// return the messages the normal tests see thrown (tests/io/samples.hpp), and read valid files:
// a hand-written .pts and PFM, and a real PGM whose size the data set documents.
#include <string>
#include <vigil/io/image_file.hpp>
#include <vigil/io/pfm.hpp>
#include <vigil/io/pts.hpp>

#include "../io/samples.hpp"
#include "../support/test_data.hpp"
#include "check.hpp"

static_assert(!VIGIL_EXCEPTIONS, "vigil detects -fno-exceptions");

int main() {
    for (const auto& c : vigil_test::pts_error_cases()) NOEXCEPT_CHECK_EQUAL(vigil::try_parse_pts(c.text).message(), c.message);
    for (const auto& c : vigil_test::pfm_error_cases())
        NOEXCEPT_CHECK_EQUAL(vigil::try_parse_pfm(c.text, "disp.pfm").message(), c.message);
    NOEXCEPT_CHECK_EQUAL(vigil::try_read_rgb("/nonexistent/a.png").message(),
                         "read_rgb: cannot open '/nonexistent/a.png': no such file");

    const auto pts = vigil::try_parse_pts("version: 1\nn_points: 2\n{\n1 2\n3.5 -4\n}\n");
    if (NOEXCEPT_CHECK(pts.has_value()))
        NOEXCEPT_CHECK(pts->size() == 2 && (*pts)[1].x == 3.5 && (*pts)[1].y == -4);
    const std::string pfm = std::string("Pf\n1 1\n-1\n") + '\0' + '\0' + '\xC0' + '\x3F';  // 1.5f little-endian
    const auto disparity = vigil::try_parse_pfm(pfm, "one.pfm");
    if (NOEXCEPT_CHECK(disparity.has_value())) NOEXCEPT_CHECK(disparity->cview()(0, 0) == 1.5f);
    if (const auto face = vigil_test::data_file("yale_faces_original/pgm/01_normal.pgm")) {
        const auto grey = vigil::try_read_gray(*face);  // the Yale faces are 320x243 (SOURCE.txt)
        if (NOEXCEPT_CHECK(grey.has_value())) NOEXCEPT_CHECK(grey->width() == 320 && grey->height() == 243);
    }
    return noexcept_report();
}
