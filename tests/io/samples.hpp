// Malformed .pts and PFM texts with their full messages, shared by the Catch2 tests (tests/io/,
// which check that the plain forms throw them and the try_ forms return them) and the
// no-exceptions program tests/noexcept/io.cpp.
#pragma once

#include <string>
#include <vector>

namespace vigil_test {

struct io_error_case {
    std::string text;
    std::string message;
};

/// parse_pts(text) (source name "pts text").
inline const std::vector<io_error_case>& pts_error_cases() {
    static const std::vector<io_error_case> list{
        {"", "read_pts: pts text line 0: unexpected end of file"},
        {"version: 2\n", "read_pts: pts text line 1: expected 'version: 1', got 'version: 2'"},
        {"version: 1\nn_points: 1\n{\n1 2\n3 4\n}", "read_pts: pts text line 5: more points than the 1 declared"},
        {"version: 1\nn_points: 2\n{\n1 2\n}", "read_pts: pts text line 5: '}' after 1 points, 2 declared"},
    };
    return list;
}

/// parse_pfm(text, "disp.pfm").
inline const std::vector<io_error_case>& pfm_error_cases() {
    static const std::vector<io_error_case> list{
        {"", "read_pfm: disp.pfm: expected the magic 'Pf' of a grey PFM file (at byte 0)"},
        {"Pf\nx 1\n-1\n", "read_pfm: disp.pfm: expected the width as a decimal integer, got 'x' (at byte 4)"},
        {"Pf\n2 1\n-1\n", "read_pfm: disp.pfm: expected 8 data bytes for 2x1 floats, got 0 (at byte 10)"},
    };
    return list;
}

}  // namespace vigil_test
