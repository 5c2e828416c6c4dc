// image<T>: an owning image with aligned rows, for convenience (algorithms take views).
#pragma once

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <type_traits>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/image_view.hpp"
#include "vigil/core/pixel.hpp"

namespace vigil::inline VIGIL_ABI {

/// The byte boundary every row of an owning image starts on: a power of two, a multiple of the
/// pixel type's alignment. image<rgb8>(101, 20, row_alignment(4)) has rows of 304 bytes, the
/// layout of a Windows bitmap or of OpenGL's default GL_UNPACK_ALIGNMENT.
struct row_alignment {
    std::size_t value = 0;
    constexpr explicit row_alignment(std::size_t bytes) noexcept : value(bytes) {}
};

/// Owns width x height pixels of T, zero-initialised (the row padding too). By default each row
/// starts on a 64-byte boundary (a cache line; vector stores at a row's start are aligned) when
/// sizeof(T) divides 64 (grey, float), and rows are packed otherwise (3-byte colour: one block, as
/// image files and most APIs hold it); row_alignment(n) asks for n-byte aligned rows instead.
/// Deep-copies, keeping the alignment.
template <pixel T>
class image {
public:
    static constexpr std::size_t default_row_alignment = 64 % sizeof(T) == 0 ? 64 : alignof(T);

    image() = default;
    /// Fails (vigil::error) for a negative size or one whose byte count does not fit in memory.
    image(int width, int height) : image(width, height, row_alignment(default_row_alignment)) {}
    /// Rows starting on `alignment`-byte boundaries; fails as above, and for an alignment that is
    /// not a power of two or not a multiple of alignof(T).
    image(int width, int height, row_alignment alignment)
        : width_(width), height_(height), alignment_(alignment.value) {
        if (width < 0 || height < 0)
            fail("image: size " + std::to_string(width) + "x" + std::to_string(height) + " is negative");
        if (!std::has_single_bit(alignment_) || alignment_ % alignof(T) != 0)
            fail("image: row alignment " + std::to_string(alignment_) + " is not a power of two that " +
                 std::to_string(alignof(T)) + ", the alignment of the pixel type, divides");
        const std::size_t row = static_cast<std::size_t>(width) * sizeof(T);
        if (row > static_cast<std::size_t>(std::numeric_limits<std::ptrdiff_t>::max()) - alignment_)
            fail("image: size " + std::to_string(width) + "x" + std::to_string(height) + " overflows");
        const std::size_t stride = (row + alignment_ - 1) / alignment_ * alignment_;
        const std::size_t count = stride * static_cast<std::size_t>(height);
        if (height > 0 && count / static_cast<std::size_t>(height) != stride)
            fail("image: size " + std::to_string(width) + "x" + std::to_string(height) + " overflows");
        stride_bytes_ = static_cast<std::ptrdiff_t>(stride);
        if (count > 0) {
            data_ = std::unique_ptr<T[], aligned_delete>(
                static_cast<T*>(::operator new(count, std::align_val_t{allocation_alignment()})),
                aligned_delete{allocation_alignment()});
            std::memset(static_cast<void*>(data_.get()), 0, count);
        }
    }
    image(int width, int height, const T& value) : image(width, height) { fill(view(), value); }
    /// A deep copy of the pixels of `source`, with the default row alignment.
    explicit image(image_view<const T> source) : image(source.width(), source.height()) {
        copy(source, view());
    }

    image(const image& other) : image(other.width_, other.height_, row_alignment(other.alignment_)) {
        copy(other.view(), view());
    }
    image& operator=(const image& other) {
        if (this != &other) *this = image(other);
        return *this;
    }
    image(image&&) noexcept = default;
    image& operator=(image&&) noexcept = default;

    [[nodiscard]] image_view<T> view() noexcept { return view_of(data_.get()); }
    [[nodiscard]] image_view<const T> view() const noexcept { return cview(); }
    [[nodiscard]] image_view<const T> cview() const noexcept {
        return image_view<const T>(view_of(data_.get()));
    }
    operator image_view<T>() noexcept { return view(); }               // NOLINT(google-explicit-constructor)
    operator image_view<const T>() const noexcept { return cview(); }  // NOLINT(google-explicit-constructor)

    [[nodiscard]] T* data() noexcept { return data_.get(); }
    [[nodiscard]] const T* data() const noexcept { return data_.get(); }
    [[nodiscard]] int width() const noexcept { return width_; }
    [[nodiscard]] int height() const noexcept { return height_; }
    /// Bytes from the start of one row to the start of the next.
    [[nodiscard]] std::ptrdiff_t stride_bytes() const noexcept { return stride_bytes_; }
    [[nodiscard]] extent<int> size() const noexcept { return {width_, height_}; }
    [[nodiscard]] bool empty() const noexcept { return width_ == 0 || height_ == 0; }
    [[nodiscard]] T& operator()(int x, int y) { return view()(x, y); }
    [[nodiscard]] const T& operator()(int x, int y) const { return cview()(x, y); }

private:
    struct aligned_delete {
        std::size_t alignment = 0;
        void operator()(T* p) const noexcept { ::operator delete(p, std::align_val_t{alignment}); }
    };
    // The block starts on a cache line at least, so that row 0 is as aligned as the others.
    std::size_t allocation_alignment() const noexcept { return std::max<std::size_t>(alignment_, 64); }
    image_view<T> view_of(T* p) const noexcept {
        return image_view<T>(p, width_, height_, byte_stride(stride_bytes_));
    }

    std::unique_ptr<T[], aligned_delete> data_;
    int width_ = 0;
    int height_ = 0;
    std::size_t alignment_ = default_row_alignment;
    std::ptrdiff_t stride_bytes_ = 0;
};

// ---- image-like arguments ------------------------------------------------------------------
// The kernels are templates over the pixel type, written for views: integral(image_view<const
// Src>, image_view<Sum>). Template deduction does not look through conversions, so an owning
// image or a mutable view would not match them; the overloads for those (next to each kernel)
// turn their arguments into views with these two functions first.

/// The read-only view of a view (of any constness) or of an image.
template <class T>
[[nodiscard]] constexpr image_view<const T> as_const_view(const image_view<T>& v) noexcept {
    return v;
}
template <class T>
[[nodiscard]] image_view<const T> as_const_view(const image<T>& i) noexcept {
    return i.cview();
}
/// The writable view of a mutable view or of an image.
template <class T>
    requires(!std::is_const_v<T>)
[[nodiscard]] constexpr image_view<T> as_mutable_view(const image_view<T>& v) noexcept {
    return v;
}
template <class T>
[[nodiscard]] image_view<T> as_mutable_view(image<T>& i) noexcept {
    return i.view();
}

/// Something the kernels read: an image_view<T> or image_view<const T>, or an image<T>.
template <class X>
concept readable_image = requires(const X& x) { as_const_view(x); };
/// Something the kernels write: an image_view<T> of non-const T, or an image<T>.
template <class X>
concept writable_image = requires(X& x) { as_mutable_view(x); };

}  // namespace vigil::inline VIGIL_ABI
