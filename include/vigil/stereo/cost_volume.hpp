// The data-cost volume of Sect. 3.6-3.7: one 8-bit cost E_data(p, d) per pixel p of the base
// (left) image and per disparity d of a range, the input of every matcher in vigil/stereo.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <string>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/image_view.hpp"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace vigil::inline VIGIL_ABI {

namespace detail {
/// Owning, uninitialised storage for the large buffers of the matchers (cost volumes, summed
/// path costs: tens to hundreds of MB). Buffers of 4 MiB and more are aligned to 2 MiB and, on
/// Linux, marked for transparent huge pages: first-touch page faults of 4 KiB pages otherwise
/// cost as much time as the matching itself. Smaller ones are 64-byte aligned.
template <class T>
class large_buffer {
public:
    large_buffer() = default;
    explicit large_buffer(std::size_t count) : count_(count) {
        const std::size_t bytes = count * sizeof(T);
        if (count && bytes / count != sizeof(T)) fail("large_buffer: size overflows");
        align_ = bytes >= (std::size_t{4} << 20) ? (std::size_t{2} << 20) : std::size_t{64};
        const std::size_t rounded = (bytes + align_ - 1) / align_ * align_;
        if (rounded)
            data_ = std::unique_ptr<T[], deleter>(static_cast<T*>(::operator new(rounded, std::align_val_t{align_})),
                                                  deleter{align_});
#if defined(__linux__) && defined(MADV_HUGEPAGE)
        if (align_ > 64) (void)::madvise(static_cast<void*>(data_.get()), rounded, MADV_HUGEPAGE);
#endif
    }
    [[nodiscard]] T* get() const noexcept { return data_.get(); }
    [[nodiscard]] std::size_t size() const noexcept { return count_; }
    [[nodiscard]] explicit operator bool() const noexcept { return static_cast<bool>(data_); }

private:
    struct deleter {
        std::size_t align = 64;
        void operator()(T* p) const noexcept { ::operator delete(static_cast<void*>(p), std::align_val_t{align}); }
    };
    std::unique_ptr<T[], deleter> data_{nullptr, deleter{}};
    std::size_t count_ = 0;
    std::size_t align_ = 64;
};
}  // namespace detail

/// The disparities min_disparity, min_disparity + 1, ..., min_disparity + count - 1.
/// Convention (as Middlebury and cv::StereoSGBM): the LEFT image is the base image; left pixel
/// (x, y) with disparity d corresponds to right pixel (x - d, y). The book's Eq. 3.22 writes the
/// mirror image (base R, match L at x + d); both describe the same pairs of pixels.
struct disparity_range {
    int min_disparity = 0;
    int count = 64;
    [[nodiscard]] constexpr int max_disparity() const noexcept { return min_disparity + count - 1; }
    friend constexpr bool operator==(const disparity_range&, const disparity_range&) = default;
};

/// A disparity map holds this where no disparity was found (left-right check failed, not unique,
/// no match possible at the image border). Test with is_valid_disparity().
inline constexpr float invalid_disparity = std::numeric_limits<float>::quiet_NaN();
[[nodiscard]] inline bool is_valid_disparity(float d) noexcept { return !std::isnan(d); }

/// Throws vigil::error unless left and right are non-empty, of the same size, and the range is
/// usable on them: count >= 1, min_disparity >= 0 and min_disparity + count <= width.
template <class A, class B>
void require_stereo_pair(const image_view<A>& left, const image_view<B>& right, disparity_range range,
                         const char* what) {
    require_non_empty(left, what);
    require_non_empty(right, what);
    if (left.width() != right.width() || left.height() != right.height())
        fail(std::string(what) + ": left image is " + std::to_string(left.width()) + "x" +
             std::to_string(left.height()) + " but right image is " + std::to_string(right.width()) + "x" +
             std::to_string(right.height()) + "; a rectified pair has equal sizes");
    if (range.count < 1)
        fail(std::string(what) + ": disparity count " + std::to_string(range.count) + " must be at least 1");
    if (range.min_disparity < 0)
        fail(std::string(what) + ": minimum disparity " + std::to_string(range.min_disparity) +
             " is negative; only min_disparity >= 0 is supported");
    if (range.count > left.width() - range.min_disparity)
        fail(std::string(what) + ": disparity range [" + std::to_string(range.min_disparity) + ", " +
             std::to_string(range.max_disparity()) + "] does not fit the image width " +
             std::to_string(left.width()) + " (need min_disparity + count <= width)");
}

/// Owns width x height x count 8-bit costs, stored pixel by pixel with the disparities of one pixel
/// contiguous (padded to a multiple of `lanes`, 64-byte aligned rows of pixels), so that the inner
/// loops of the matchers run over disparities with SIMD. Entry i of pixel (x, y) is the cost of
/// disparity range().min_disparity + i; padding entries hold `invalid_cost()`.
class cost_volume {
public:
    static constexpr int lanes = 16;

    cost_volume() = default;
    /// Throws vigil::error for a non-positive size or count or a volume too large for memory.
    cost_volume(int width, int height, disparity_range range, std::uint8_t invalid_cost = 255) {
        reshape(width, height, range, invalid_cost);
    }

    /// Makes this a width x height x range.count volume with every entry invalid_cost, reusing the
    /// memory when it is large enough (repeated matching of same-sized frames allocates nothing).
    void reshape(int width, int height, disparity_range range, std::uint8_t invalid_cost = 255) {
        reshape_for_overwrite(width, height, range, invalid_cost);
        std::memset(data_.get(), invalid_cost, static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
                                                   static_cast<std::size_t>(padded_));
    }
    /// reshape() without setting the entries: they hold whatever they held (unspecified), for a
    /// producer that writes every entry, padding included (census_cost_volume does).
    void reshape_for_overwrite(int width, int height, disparity_range range, std::uint8_t invalid_cost = 255) {
        if (width <= 0 || height <= 0 || range.count <= 0)
            fail("cost_volume: size " + std::to_string(width) + "x" + std::to_string(height) + "x" +
                 std::to_string(range.count) + " must be positive");
        const int padded = (range.count + lanes - 1) / lanes * lanes;
        const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(padded);
        if (n / static_cast<std::size_t>(padded) / static_cast<std::size_t>(width) != static_cast<std::size_t>(height))
            fail("cost_volume: size overflows");
        if (data_.size() < n) data_ = detail::large_buffer<std::uint8_t>(n);
        width_ = width;
        height_ = height;
        range_ = range;
        padded_ = padded;
        invalid_ = invalid_cost;
    }

    [[nodiscard]] int width() const noexcept { return width_; }
    [[nodiscard]] int height() const noexcept { return height_; }
    [[nodiscard]] disparity_range range() const noexcept { return range_; }
    /// Elements per pixel: range().count rounded up to a multiple of `lanes`.
    [[nodiscard]] int padded_count() const noexcept { return padded_; }
    /// The cost written where no match exists (x - d < 0) and in the padding: the largest cost.
    [[nodiscard]] std::uint8_t invalid_cost() const noexcept { return invalid_; }
    [[nodiscard]] bool empty() const noexcept { return width_ == 0; }

    /// The padded_count() costs of pixel (x, y), index i for disparity min_disparity + i.
    [[nodiscard]] std::uint8_t* costs(int x, int y) noexcept {
        return data_.get() + (static_cast<std::size_t>(y) * width_ + static_cast<std::size_t>(x)) * padded_;
    }
    [[nodiscard]] const std::uint8_t* costs(int x, int y) const noexcept {
        return data_.get() + (static_cast<std::size_t>(y) * width_ + static_cast<std::size_t>(x)) * padded_;
    }
    /// Cost of disparity d (an actual disparity inside range()) at (x, y); checked.
    [[nodiscard]] std::uint8_t at(int x, int y, int d) const {
        if (x < 0 || y < 0 || x >= width_ || y >= height_ || d < range_.min_disparity || d > range_.max_disparity())
            fail("cost_volume::at: (" + std::to_string(x) + ", " + std::to_string(y) + ", d=" + std::to_string(d) +
                 ") outside the " + std::to_string(width_) + "x" + std::to_string(height_) + " volume of range [" +
                 std::to_string(range_.min_disparity) + ", " + std::to_string(range_.max_disparity()) + "]");
        return costs(x, y)[d - range_.min_disparity];
    }

private:
    detail::large_buffer<std::uint8_t> data_;
    int width_ = 0;
    int height_ = 0;
    disparity_range range_{};
    int padded_ = 0;
    std::uint8_t invalid_ = 255;
};

}  // namespace vigil::inline VIGIL_ABI
