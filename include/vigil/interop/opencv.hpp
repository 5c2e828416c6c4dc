// vigil/interop/opencv.hpp — OPT-IN bridges between OpenCV's types and vigil's, for programs that
// benchmark vigil against OpenCV or migrate from it. Included by nothing else in vigil; usable
// where OpenCV 4's headers are on the include path (CMake: find_package(OpenCV) and link it).
//
// Zero-copy both ways: a view of a cv::Mat's pixels, and a cv::Mat header over a view's pixels
// (neither owns the other's memory: keep the owner alive while the other is used).
//
//   cv::Mat frame = cv::imread("road.png");                       // BGR, 8 bits
//   auto bgr = vigil::interop::view_of<vigil::bgr8>(frame);        // checked: CV_8UC3
//   cv::Mat grey;  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
//   auto faces = vigil::detect(cascade, vigil::interop::view_of<vigil::gray8>(grey));
//   cv::rectangle(frame, vigil::interop::to_cv(faces[0].box), {0, 255, 0});
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>

#include <opencv2/core.hpp>

#include "vigil/core/color.hpp"
#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/geometry.hpp"
#include "vigil/core/image_view.hpp"
#include "vigil/core/pixel.hpp"

namespace vigil::inline VIGIL_ABI::interop {

/// The cv::Mat type (depth and channels) that holds pixels of type T, e.g. CV_8UC1 for gray8,
/// CV_8UC3 for rgb8 and bgr8 (OpenCV does not record the channel order: cv::imread gives BGR),
/// CV_32FC1 for float. -1 for a type OpenCV has no matrix type for.
template <class T>
inline constexpr int cv_type_of = -1;
template <> inline constexpr int cv_type_of<std::uint8_t> = CV_8UC1;
template <> inline constexpr int cv_type_of<std::int8_t> = CV_8SC1;
template <> inline constexpr int cv_type_of<std::uint16_t> = CV_16UC1;
template <> inline constexpr int cv_type_of<std::int16_t> = CV_16SC1;
template <> inline constexpr int cv_type_of<std::int32_t> = CV_32SC1;
template <> inline constexpr int cv_type_of<float> = CV_32FC1;
template <> inline constexpr int cv_type_of<double> = CV_64FC1;
template <> inline constexpr int cv_type_of<rgb8> = CV_8UC3;
template <> inline constexpr int cv_type_of<bgr8> = CV_8UC3;
template <> inline constexpr int cv_type_of<hsv8> = CV_8UC3;
template <> inline constexpr int cv_type_of<rgb32f> = CV_32FC3;
template <> inline constexpr int cv_type_of<bgr32f> = CV_32FC3;
template <> inline constexpr int cv_type_of<hsv32f> = CV_32FC3;
template <> inline constexpr int cv_type_of<hsi32f> = CV_32FC3;

/// A view of `mat`'s pixels as T, without copying. Fails (vigil::error, a broken precondition)
/// unless `mat` is a 2-D matrix of type cv_type_of<T> (an empty matrix gives an empty view);
/// rows may be padded (a sub-matrix, a step with alignment): the view keeps mat.step.
template <class T>
    requires(cv_type_of<std::remove_const_t<T>> >= 0)
[[nodiscard]] image_view<T> view_of(std::conditional_t<std::is_const_v<T>, const cv::Mat&, cv::Mat&> mat) {
    if (mat.empty()) return {};
    if (mat.dims != 2)
        fail("interop::view_of: a cv::Mat of " + std::to_string(mat.dims) + " dimensions, expected 2 (an image)");
    if (mat.type() != cv_type_of<std::remove_const_t<T>>)
        fail("interop::view_of: a cv::Mat of type " + cv::typeToString(mat.type()) + ", expected " +
             cv::typeToString(cv_type_of<std::remove_const_t<T>>) + " for this pixel type");
    return image_view<T>(reinterpret_cast<T*>(mat.data), mat.cols, mat.rows,
                         byte_stride(static_cast<std::ptrdiff_t>(mat.step[0])));
}
/// The read-only view of a const cv::Mat.
template <class T>
    requires(!std::is_const_v<T> && cv_type_of<T> >= 0)
[[nodiscard]] image_view<const T> view_of(const cv::Mat& mat) {
    return view_of<const T>(mat);
}

/// A cv::Mat header over `view`'s pixels (no copy: the Mat does not own them, keep the view's
/// owner alive). A view of const pixels gives a Mat that must only be read (OpenCV has no const
/// Mat type); clone() it to get an owning copy.
template <class T>
    requires(cv_type_of<std::remove_const_t<T>> >= 0)
[[nodiscard]] cv::Mat to_mat(image_view<T> view) {
    if (view.empty()) return {};
    using value = std::remove_const_t<T>;
    return cv::Mat(view.height(), view.width(), cv_type_of<value>, const_cast<value*>(view.data()),
                   static_cast<std::size_t>(view.stride_bytes()));
}

/// Rectangles and points, both ways.
[[nodiscard]] inline cv::Rect to_cv(const rect<int>& r) { return {r.x, r.y, r.width, r.height}; }
[[nodiscard]] inline rect<int> from_cv(const cv::Rect& r) { return {r.x, r.y, r.width, r.height}; }
[[nodiscard]] inline cv::Point to_cv(const point<int>& p) { return {p.x, p.y}; }
[[nodiscard]] inline point<int> from_cv(const cv::Point& p) { return {p.x, p.y}; }
[[nodiscard]] inline cv::Point2d to_cv(const point<double>& p) { return {p.x, p.y}; }
[[nodiscard]] inline point<double> from_cv(const cv::Point2d& p) { return {p.x, p.y}; }
[[nodiscard]] inline cv::Size to_cv(const extent<int>& e) { return {e.width, e.height}; }
[[nodiscard]] inline extent<int> from_cv(const cv::Size& s) { return {s.width, s.height}; }

}  // namespace vigil::inline VIGIL_ABI::interop
