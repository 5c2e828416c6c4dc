// image_view<T>: a non-owning, strided window onto pixels (DESIGN.md, "Views, not owners").
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <type_traits>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/geometry.hpp"

namespace vigil::inline VIGIL_ABI {

/// The distance from one row to the next in bytes, as cv::Mat::step, Boost.GIL and camera
/// drivers give it: image_view(data, width, height, byte_stride(304)). A type of its own so that a
/// stride is never taken in the wrong unit: a plain integer is neither a byte_stride nor an
/// element_stride.
struct byte_stride {
    std::ptrdiff_t value = 0;
    constexpr explicit byte_stride(std::ptrdiff_t bytes) noexcept : value(bytes) {}
};

/// The distance from one row to the next in elements (pixels of the view's type), for buffers
/// laid out as arrays of T: image_view(data, width, height, element_stride(5)).
struct element_stride {
    std::ptrdiff_t value = 0;
    constexpr explicit element_stride(std::ptrdiff_t elements) noexcept : value(elements) {}
};

/// A width x height grid of T at `data`; row y starts y * stride_bytes() bytes after `data`.
/// The stride is at least a row (width * sizeof(T) bytes) and a multiple of alignof(T), so that
/// every pixel is aligned; it need not be a multiple of sizeof(T): an rgb8 row of 101 pixels
/// (303 bytes) padded to 304 bytes is a valid view. Copying a view copies the pointer, never the
/// pixels. image_view<const T> is the read-only view; every image_view<T> converts to it implicitly.
///
/// Constant expressions: a view over a std::array works in constexpr code when its rows are a
/// whole number of pixels apart (stride_bytes() a multiple of sizeof(T)), which every stride of a
/// type whose size is its alignment (grey, integers, float) is. Constant expressions cannot
/// address bytes, so a view of rgb8 rows that are 304 bytes apart works at run time only (its
/// construction in a constant expression fails to compile).
template <class T>
class image_view {
public:
    using element_type = T;
    using value_type = std::remove_cv_t<T>;

    constexpr image_view() noexcept = default;

    /// Rows `stride` bytes apart. Fails (vigil::error) for a negative size, a stride shorter than
    /// a row or not a multiple of alignof(T), or a null pointer with a non-empty size.
    constexpr image_view(T* data, int width, int height, byte_stride stride)
        : data_(data), width_(width), height_(height), stride_bytes_(stride.value),
          stride_pixels_(stride.value / pixel_bytes) {
        if (width < 0 || height < 0)
            fail("image_view: size " + std::to_string(width) + "x" + std::to_string(height) +
                 " is negative");
        const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(width) * pixel_bytes;
        if (stride.value < row)
            fail("image_view: stride of " + std::to_string(stride.value) + " bytes is smaller than a row of " +
                 std::to_string(width) + " x " + std::to_string(pixel_bytes) + " = " + std::to_string(row) + " bytes");
        if (stride.value % static_cast<std::ptrdiff_t>(alignof(T)) != 0)
            fail("image_view: stride of " + std::to_string(stride.value) + " bytes is not a multiple of " +
                 std::to_string(alignof(T)) + ", the alignment of the pixel type: its rows would be misaligned");
        if (std::is_constant_evaluated() && stride.value % pixel_bytes != 0)
            fail("image_view: in a constant expression the stride must be a whole number of pixels");
        if (data == nullptr && width > 0 && height > 0) fail("image_view: null data for a non-empty view");
    }
    /// Rows `stride` elements (pixels) apart; fails as above, and for a stride below the width.
    constexpr image_view(T* data, int width, int height, element_stride stride)
        : image_view(data, width, height, byte_stride(checked_bytes(stride, width))) {}
    /// Contiguous rows: stride = width * sizeof(T) bytes.
    constexpr image_view(T* data, int width, int height)
        : image_view(data, width, height, byte_stride(static_cast<std::ptrdiff_t>(width) * pixel_bytes)) {}

    /// image_view<T> -> image_view<const T>.
    template <class U>
        requires(std::is_same_v<const U, T> && !std::is_same_v<U, T>)
    constexpr image_view(const image_view<U>& other) noexcept  // NOLINT(google-explicit-constructor)
        : data_(other.data_), width_(other.width_), height_(other.height_), stride_bytes_(other.stride_bytes_),
          stride_pixels_(other.stride_pixels_) {}

    [[nodiscard]] constexpr T* data() const noexcept { return data_; }
    [[nodiscard]] constexpr int width() const noexcept { return width_; }
    [[nodiscard]] constexpr int height() const noexcept { return height_; }
    /// Bytes from the start of one row to the start of the next.
    [[nodiscard]] constexpr std::ptrdiff_t stride_bytes() const noexcept { return stride_bytes_; }
    [[nodiscard]] constexpr extent<int> size() const noexcept { return {width_, height_}; }
    [[nodiscard]] constexpr rect<int> bounds() const noexcept { return {0, 0, width_, height_}; }
    [[nodiscard]] constexpr bool empty() const noexcept { return width_ == 0 || height_ == 0; }
    /// True when rows follow each other without padding (the pixels are one array).
    [[nodiscard]] constexpr bool contiguous() const noexcept {
        return height_ <= 1 || stride_bytes_ == static_cast<std::ptrdiff_t>(width_) * pixel_bytes;
    }

    /// Pixel at column x, row y. Bounds-checked when VIGIL_CHECKED.
    [[nodiscard]] constexpr T& operator()(int x, int y) const {
        if constexpr (VIGIL_CHECKED) {
            if (x < 0 || y < 0 || x >= width_ || y >= height_)
                fail("image_view: pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                     ") outside " + std::to_string(width_) + "x" + std::to_string(height_));
        }
        return row_ptr(y)[x];
    }
    [[nodiscard]] constexpr T& operator()(point<int> p) const { return (*this)(p.x, p.y); }

    /// Row y as a span of `width` pixels. Bounds-checked when VIGIL_CHECKED.
    [[nodiscard]] constexpr std::span<T> row(int y) const {
        if constexpr (VIGIL_CHECKED) {
            if (y < 0 || y >= height_)
                fail("image_view: row " + std::to_string(y) + " outside height " + std::to_string(height_));
        }
        return {row_ptr(y), static_cast<std::size_t>(width_)};
    }
    /// Unchecked pointer to the first pixel of row y, for inner loops.
    [[nodiscard]] constexpr T* row_ptr(int y) const noexcept {
        // Rows a whole number of pixels apart are addressed in pixels, which constant expressions
        // allow: always for a type whose size is its alignment, and in a constant expression (the
        // constructor requires it there). Otherwise (rgb8 rows padded to 304 bytes) in bytes.
        if (sizeof(T) == alignof(T) || std::is_constant_evaluated()) return data_ + y * stride_pixels_;
        using byte = std::conditional_t<std::is_const_v<T>, const unsigned char, unsigned char>;
        return reinterpret_cast<T*>(reinterpret_cast<byte*>(data_) + y * stride_bytes_);
    }

private:
    template <class>
    friend class image_view;

    static constexpr auto pixel_bytes = static_cast<std::ptrdiff_t>(sizeof(T));

    static constexpr std::ptrdiff_t checked_bytes(element_stride stride, int width) {
        if (stride.value < width)
            fail("image_view: stride of " + std::to_string(stride.value) + " elements is smaller than the width " +
                 std::to_string(width));
        return stride.value * pixel_bytes;
    }

    T* data_ = nullptr;
    int width_ = 0;
    int height_ = 0;
    std::ptrdiff_t stride_bytes_ = 0;
    std::ptrdiff_t stride_pixels_ = 0;  // stride_bytes_ / sizeof(T): exact where row_ptr uses it
};

template <class T>
image_view(T*, int, int, byte_stride) -> image_view<T>;
template <class T>
image_view(T*, int, int, element_stride) -> image_view<T>;
template <class T>
image_view(T*, int, int) -> image_view<T>;

/// Throws vigil::error unless `r` is non-negative in size and lies inside `bounds`; `what`
/// names the caller in the message.
constexpr void require_inside(const rect<int>& r, const rect<int>& bounds, const char* what) {
    if (r.width < 0 || r.height < 0 || !bounds.contains(r))
        fail(std::string(what) + ": rect [" + std::to_string(r.x) + ", " + std::to_string(r.y) + ", " +
             std::to_string(r.width) + "x" + std::to_string(r.height) + "] is not inside the " +
             std::to_string(bounds.width) + "x" + std::to_string(bounds.height) + " image");
}

/// Zero-copy sub-view of `view` covering `r`, with the parent's stride; throws vigil::error when
/// `r` is not inside the view.
template <class T>
[[nodiscard]] constexpr image_view<T> sub(const image_view<T>& view, const rect<int>& r) {
    require_inside(r, view.bounds(), "sub");
    if (r.width == 0 || r.height == 0) return image_view<T>(view.data(), 0, 0);  // r.y may be past the last row
    return image_view<T>(view.row_ptr(r.y) + r.x, r.width, r.height, byte_stride(view.stride_bytes()));
}

/// Throws vigil::error unless both views have the same size; `what` names the caller.
template <class A, class B>
constexpr void require_same_size(const image_view<A>& a, const image_view<B>& b, const char* what) {
    if (a.width() != b.width() || a.height() != b.height())
        fail(std::string(what) + ": sizes differ, " + std::to_string(a.width()) + "x" +
             std::to_string(a.height()) + " and " + std::to_string(b.width()) + "x" +
             std::to_string(b.height()));
}

/// Throws vigil::error when the view has no pixels; `what` names the caller.
template <class T>
constexpr void require_non_empty(const image_view<T>& v, const char* what) {
    if (v.empty()) fail(std::string(what) + ": empty image (" + std::to_string(v.width()) + "x" +
                        std::to_string(v.height()) + ")");
}

/// Copies `from` into `to` (same size), pixel by pixel; the padding of `to` is not touched.
template <class A, class B>
constexpr void copy(const image_view<A>& from, const image_view<B>& to) {
    require_same_size(from, to, "copy");
    for (int y = 0; y < from.height(); ++y) {
        const A* s = from.row_ptr(y);
        B* d = to.row_ptr(y);
        for (int x = 0; x < from.width(); ++x) d[x] = s[x];
    }
}

/// Sets every pixel of `to` to `value`; the padding is not touched.
template <class T>
constexpr void fill(const image_view<T>& to, const std::remove_cv_t<T>& value) {
    for (int y = 0; y < to.height(); ++y) {
        T* d = to.row_ptr(y);
        for (int x = 0; x < to.width(); ++x) d[x] = value;
    }
}

}  // namespace vigil::inline VIGIL_ABI
