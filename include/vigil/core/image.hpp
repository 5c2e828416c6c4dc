// image<T>: an owning image with 64-byte aligned rows, for convenience (algorithms take views).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <string>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/image_view.hpp"
#include "vigil/core/pixel.hpp"

namespace vigil::inline VIGIL_ABI {

/// Owns width x height pixels of T, zero-initialised, each row starting on a 64-byte boundary
/// when sizeof(T) divides 64 (grey, float); packed otherwise (3-byte colour). Deep-copies.
template <pixel T>
class image {
public:
    static constexpr std::size_t row_alignment = 64;

    image() = default;
    /// Throws vigil::error for a negative size or one whose byte count does not fit in memory.
    image(int width, int height) : width_(width), height_(height), stride_(padded_stride(width)) {
        if (width < 0 || height < 0)
            fail("image: size " + std::to_string(width) + "x" + std::to_string(height) + " is negative");
        const std::size_t count = static_cast<std::size_t>(stride_) * static_cast<std::size_t>(height);
        if (height > 0 && count / static_cast<std::size_t>(height) != static_cast<std::size_t>(stride_))
            fail("image: size " + std::to_string(width) + "x" + std::to_string(height) + " overflows");
        if (count > 0) {
            data_.reset(static_cast<T*>(::operator new(count * sizeof(T), std::align_val_t{row_alignment})));
            std::memset(static_cast<void*>(data_.get()), 0, count * sizeof(T));
        }
    }
    image(int width, int height, const T& value) : image(width, height) { fill(view(), value); }
    /// A deep copy of the pixels of `source`.
    explicit image(image_view<const T> source) : image(source.width(), source.height()) {
        copy(source, view());
    }

    image(const image& other) : image(other.view()) {}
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
    [[nodiscard]] std::ptrdiff_t stride() const noexcept { return stride_; }
    [[nodiscard]] extent<int> size() const noexcept { return {width_, height_}; }
    [[nodiscard]] bool empty() const noexcept { return width_ == 0 || height_ == 0; }
    [[nodiscard]] T& operator()(int x, int y) { return view()(x, y); }
    [[nodiscard]] const T& operator()(int x, int y) const { return cview()(x, y); }

private:
    struct aligned_delete {
        void operator()(T* p) const noexcept { ::operator delete(p, std::align_val_t{row_alignment}); }
    };
    static constexpr std::ptrdiff_t padded_stride(int width) noexcept {
        if (width <= 0) return 0;
        if constexpr (row_alignment % sizeof(T) != 0) {
            return width;
        } else {
            constexpr std::ptrdiff_t per_line = row_alignment / sizeof(T);
            return (width + per_line - 1) / per_line * per_line;
        }
    }
    image_view<T> view_of(T* p) const noexcept {
        return image_view<T>(p, width_, height_, stride_);
    }

    std::unique_ptr<T[], aligned_delete> data_;
    int width_ = 0;
    int height_ = 0;
    std::ptrdiff_t stride_ = 0;
};

}  // namespace vigil::inline VIGIL_ABI
