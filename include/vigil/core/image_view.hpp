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

/// A width x height grid of T at `data`, row y starting at data + y * stride (stride counted in
/// elements, stride >= width). Copying a view copies the pointer, never the pixels.
/// image_view<const T> is the read-only view; every image_view<T> converts to it implicitly.
/// Usable in constant expressions over a std::array buffer.
template <class T>
class image_view {
public:
    using element_type = T;
    using value_type = std::remove_cv_t<T>;

    constexpr image_view() noexcept = default;

    /// Throws vigil::error for a negative size, a stride smaller than the width, or a null
    /// pointer with a non-empty size.
    constexpr image_view(T* data, int width, int height, std::ptrdiff_t stride)
        : data_(data), width_(width), height_(height), stride_(stride) {
        if (width < 0 || height < 0)
            fail("image_view: size " + std::to_string(width) + "x" + std::to_string(height) +
                 " is negative");
        if (stride < width)
            fail("image_view: stride " + std::to_string(stride) + " is smaller than the width " +
                 std::to_string(width));
        if (data == nullptr && width > 0 && height > 0) fail("image_view: null data for a non-empty view");
    }
    /// A contiguous view: stride = width.
    constexpr image_view(T* data, int width, int height) : image_view(data, width, height, width) {}

    /// image_view<T> -> image_view<const T>.
    template <class U>
        requires(std::is_same_v<const U, T> && !std::is_same_v<U, T>)
    constexpr image_view(const image_view<U>& other) noexcept  // NOLINT(google-explicit-constructor)
        : data_(other.data()), width_(other.width()), height_(other.height()), stride_(other.stride()) {}

    [[nodiscard]] constexpr T* data() const noexcept { return data_; }
    [[nodiscard]] constexpr int width() const noexcept { return width_; }
    [[nodiscard]] constexpr int height() const noexcept { return height_; }
    [[nodiscard]] constexpr std::ptrdiff_t stride() const noexcept { return stride_; }
    [[nodiscard]] constexpr extent<int> size() const noexcept { return {width_, height_}; }
    [[nodiscard]] constexpr rect<int> bounds() const noexcept { return {0, 0, width_, height_}; }
    [[nodiscard]] constexpr bool empty() const noexcept { return width_ == 0 || height_ == 0; }
    /// True when rows follow each other without padding.
    [[nodiscard]] constexpr bool contiguous() const noexcept { return stride_ == width_ || height_ <= 1; }

    /// Pixel at column x, row y. Bounds-checked when VIGIL_CHECKED (debug builds).
    [[nodiscard]] constexpr T& operator()(int x, int y) const {
        if constexpr (VIGIL_CHECKED) {
            if (x < 0 || y < 0 || x >= width_ || y >= height_)
                fail("image_view: pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                     ") outside " + std::to_string(width_) + "x" + std::to_string(height_));
        }
        return data_[y * stride_ + x];
    }
    [[nodiscard]] constexpr T& operator()(point<int> p) const { return (*this)(p.x, p.y); }

    /// Row y as a span of `width` pixels. Bounds-checked when VIGIL_CHECKED.
    [[nodiscard]] constexpr std::span<T> row(int y) const {
        if constexpr (VIGIL_CHECKED) {
            if (y < 0 || y >= height_)
                fail("image_view: row " + std::to_string(y) + " outside height " + std::to_string(height_));
        }
        return {data_ + y * stride_, static_cast<std::size_t>(width_)};
    }
    /// Unchecked pointer to the first pixel of row y, for inner loops.
    [[nodiscard]] constexpr T* row_ptr(int y) const noexcept { return data_ + y * stride_; }

private:
    T* data_ = nullptr;
    int width_ = 0;
    int height_ = 0;
    std::ptrdiff_t stride_ = 0;
};

template <class T>
image_view(T*, int, int, std::ptrdiff_t) -> image_view<T>;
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

/// Zero-copy sub-view of `view` covering `r`; throws vigil::error when `r` is not inside the view.
template <class T>
[[nodiscard]] constexpr image_view<T> sub(const image_view<T>& view, const rect<int>& r) {
    require_inside(r, view.bounds(), "sub");
    if (r.width == 0 || r.height == 0) return image_view<T>(view.data(), 0, 0, 0);
    return image_view<T>(view.row_ptr(r.y) + r.x, r.width, r.height, view.stride());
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

/// Copies `from` into `to` (same size), pixel by pixel.
template <class A, class B>
constexpr void copy(const image_view<A>& from, const image_view<B>& to) {
    require_same_size(from, to, "copy");
    for (int y = 0; y < from.height(); ++y) {
        const A* s = from.row_ptr(y);
        B* d = to.row_ptr(y);
        for (int x = 0; x < from.width(); ++x) d[x] = s[x];
    }
}

/// Sets every pixel of `to` to `value`.
template <class T>
constexpr void fill(const image_view<T>& to, const std::remove_cv_t<T>& value) {
    for (int y = 0; y < to.height(); ++y) {
        T* d = to.row_ptr(y);
        for (int x = 0; x < to.width(); ++x) d[x] = value;
    }
}

}  // namespace vigil::inline VIGIL_ABI
