// The cascade benchmarks' input (bench/bench_cascade.cpp, bench/detect_once.cpp): a photo in grey,
// resized to VGA with cv::resize, so that both measure the same image.
#pragma once

#include <cstdio>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace vigil_test {

/// The default photo: seven faces (dlib_faces_landmarks/2008_002470.jpg) under the data folder.
inline std::string cascade_photo_path(const std::string& data) { return data + "/dlib_faces_landmarks/2008_002470.jpg"; }

/// `photo` in grey at 640x480, or an empty image (after a SKIPPED line) when it cannot be read.
inline cv::Mat vga_grey(const std::string& photo) {
    const cv::Mat grey = cv::imread(photo, cv::IMREAD_GRAYSCALE);
    cv::Mat vga;
    if (grey.empty()) std::printf("SKIPPED: cannot read %s\n", photo.c_str());
    else cv::resize(grey, vga, cv::Size(640, 480), 0, 0, cv::INTER_LINEAR);
    return vga;
}

}  // namespace vigil_test
