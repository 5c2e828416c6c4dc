// Known answers shared by the Catch2 tests (tests/haar/) and the no-exceptions program
// (tests/noexcept/haar.cpp), which cannot run OpenCV or catch: detections that
// tests/haar/detect.cpp checks against cv::CascadeClassifier live (so they are OpenCV's, not our
// own output written down), and malformed cascades with their full messages, which
// tests/haar/load.cpp checks are thrown by the plain forms and returned by the try_ forms.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace vigil_test {

/// cv::CascadeClassifier::detectMultiScale(grey, rects, neighbours, scale_factor, min_neighbors)
/// of OpenCV 4.6 on a data image: x, y, width, height, neighbours.
struct reference_detection {
    const char* image;    // under VIGIL_DATA, read as grey (PGM: the same pixels as cv::imread)
    const char* cascade;  // under VIGIL_DATA
    double scale_factor;
    int min_neighbors;
    std::vector<std::array<int, 5>> boxes;
};

inline const std::vector<reference_detection>& reference_detections() {
    static const std::vector<reference_detection> list{
        {"yale_faces_original/pgm/01_normal.pgm", "opencv_cascades/haarcascades/haarcascade_frontalface_default.xml", 1.1, 3,
         {{103, 50, 157, 157, 63}}},
        {"yale_faces_original/pgm/07_glasses.pgm", "opencv_cascades/lbpcascades/lbpcascade_frontalface_improved.xml", 1.2, 3,
         {{118, 102, 95, 95, 17}}},
    };
    return list;
}

/// A malformed cascade text and the message parse_cascade(text, "t.xml") gives for it.
struct cascade_error_case {
    std::string text;
    std::string message;
};

inline const std::vector<cascade_error_case>& cascade_error_cases() {
    static const std::vector<cascade_error_case> list{
        {"", "t.xml:1: no root element (empty or truncated file)"},
        {"<html></html>", "t.xml:1: <html>: expected <opencv_storage> as the root element"},
        {"<opencv_storage><a></b></opencv_storage>", "t.xml:1: </b> closes <a> opened at line 1"},
        {"<opencv_storage>\n<x><y>1</y></x></opencv_storage>",
         "t.xml:2: <x>: neither an opencv-cascade-classifier (no <stageType>) nor an old haartraining cascade (no <size> and "
         "<stages>)"},
        {"<opencv_storage><c><stageType>GAB</stageType></c></opencv_storage>",
         "t.xml:1: <stageType>: only BOOST cascades are supported, got GAB"},
        {"<opencv_storage><c><size>20 x</size><stages></stages></c></opencv_storage>",
         "t.xml:1: <size>: 'x' is not an integer"},
        {"<opencv_storage><c><size>20 20</size><stages></stages></c></opencv_storage>", "t.xml: no stages"},
    };
    return list;
}

}  // namespace vigil_test
