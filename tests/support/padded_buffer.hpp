// Padded interleaved buffers for the byte-stride tests of every kernel that takes a view: the
// pixels of a w x h image in a byte buffer whose rows are padded (as cameras and cv::Mat hand them
// out), with every byte outside the pixels set to a poison value. A kernel that reads the padding
// gives a result different from the same kernel on a contiguous copy; one that writes it is caught
// by padding_intact().
#pragma once

#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <type_traits>
#include <vector>
#include <vigil/core/image_view.hpp>

namespace vigil_test {

/// The byte the padding is filled with (and checked for).
inline constexpr unsigned char poison = 0xA5;

/// A padded row of `width` pixels of T: the row's bytes plus 1 to max(4, alignof(T)) bytes, a
/// multiple of max(4, alignof(T)). rgb8, width 101: 304 bytes (not a whole number of pixels);
/// gray8, width 37: 40; float, width 37: 152.
template <class T>
constexpr std::ptrdiff_t padded_stride(int width) {
    constexpr std::ptrdiff_t unit = alignof(T) > 4 ? alignof(T) : 4;
    const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(width) * static_cast<std::ptrdiff_t>(sizeof(T));
    return (row + 1 + unit - 1) / unit * unit;
}

/// A width x height image of T whose rows are `stride` bytes apart, starting `lead` bytes into a
/// poisoned byte buffer (so that row 0 is not where an allocator would put it) that ends 16
/// poisoned bytes after the last row (to catch writes past it).
template <class T>
class poisoned_buffer {
    static_assert(alignof(T) <= __STDCPP_DEFAULT_NEW_ALIGNMENT__, "std::vector's storage must align T");

public:
    poisoned_buffer(int width, int height, std::ptrdiff_t stride, std::ptrdiff_t lead)
        : width_(width), height_(height), stride_(stride), lead_(lead),
          bytes_(static_cast<std::size_t>(lead + stride * height + 16), poison) {}

    /// Rows padded to padded_stride<T>(width), starting alignof(T) bytes in.
    static poisoned_buffer padded(int width, int height) {
        return poisoned_buffer(width, height, padded_stride<T>(width), alignof(T));
    }
    /// Rows without padding (the independent layout to compare with).
    static poisoned_buffer contiguous(int width, int height) {
        return poisoned_buffer(width, height, static_cast<std::ptrdiff_t>(width) * static_cast<std::ptrdiff_t>(sizeof(T)), 0);
    }

    [[nodiscard]] vigil::image_view<T> view() {
        return {reinterpret_cast<T*>(bytes_.data() + lead_), width_, height_, vigil::byte_stride(stride_)};
    }
    [[nodiscard]] vigil::image_view<const T> cview() const {
        return {reinterpret_cast<const T*>(bytes_.data() + lead_), width_, height_, vigil::byte_stride(stride_)};
    }

    /// True when every byte outside the pixels still holds the poison.
    [[nodiscard]] bool padding_intact() const {
        const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(width_) * static_cast<std::ptrdiff_t>(sizeof(T));
        for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(bytes_.size()); ++i) {
            const std::ptrdiff_t at = i - lead_;
            const bool pixel = at >= 0 && at / stride_ < height_ && at % stride_ < row;
            if (!pixel && bytes_[static_cast<std::size_t>(i)] != poison) return false;
        }
        return true;
    }

private:
    int width_, height_;
    std::ptrdiff_t stride_, lead_;
    std::vector<unsigned char> bytes_;
};

/// A padded copy of `source` (rows padded_stride<T>(width) bytes apart).
template <class T>
poisoned_buffer<T> padded_copy(vigil::image_view<const T> source) {
    auto out = poisoned_buffer<T>::padded(source.width(), source.height());
    vigil::copy(source, out.view());
    return out;
}

/// A contiguous copy of `source`.
template <class T>
poisoned_buffer<T> contiguous_copy(vigil::image_view<const T> source) {
    auto out = poisoned_buffer<T>::contiguous(source.width(), source.height());
    vigil::copy(source, out.view());
    return out;
}

/// True when both views have the same size and bit-identical pixels (NaN equals the same NaN).
template <class A, class B>
bool same_pixels(vigil::image_view<A> a, vigil::image_view<B> b) {
    static_assert(std::is_same_v<std::remove_const_t<A>, std::remove_const_t<B>>);
    if (a.width() != b.width() || a.height() != b.height()) return false;
    for (int y = 0; y < a.height(); ++y)
        if (std::memcmp(a.row_ptr(y), b.row_ptr(y), static_cast<std::size_t>(a.width()) * sizeof(A)) != 0) return false;
    return true;
}

/// A contiguous width x height buffer of the pixels make(rng) gives, row by row, from a fixed seed.
template <class T, class Make>
poisoned_buffer<T> random_buffer(int width, int height, unsigned seed, Make make) {
    auto out = poisoned_buffer<T>::contiguous(width, height);
    std::mt19937 rng(seed);
    const vigil::image_view<T> v = out.view();
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) v(x, y) = make(rng);
    return out;
}

/// A uniformly random byte (std::mt19937 is the same on every platform).
inline std::uint8_t random_byte(std::mt19937& rng) { return static_cast<std::uint8_t>(rng() & 0xff); }

/// The output of a kernel run on padded rows equals its output on contiguous rows, bit for bit,
/// and neither run wrote outside its pixels (the padding, or past the last row).
template <class T>
void check_same_output(const poisoned_buffer<T>& padded, const poisoned_buffer<T>& contiguous) {
    CHECK(same_pixels(padded.cview(), contiguous.cview()));
    CHECK(padded.padding_intact());
    CHECK(contiguous.padding_intact());
}

/// The byte-stride test of a kernel `run(in, out)` that writes one out_width x out_height view of
/// Out: run on a padded copy of `input` into a padded output, and on a contiguous copy into a
/// contiguous output (the independent truth), it gives the same pixels, writes no padding and
/// leaves its input's padding alone. An in-place kernel is run as `copy(in, out); kernel(out)`.
template <class Out, class In, class Run>
void check_padded(vigil::image_view<const In> input, int out_width, int out_height, Run run) {
    auto padded_in = padded_copy(input), contiguous_in = contiguous_copy(input);
    auto padded_out = poisoned_buffer<Out>::padded(out_width, out_height);
    auto contiguous_out = poisoned_buffer<Out>::contiguous(out_width, out_height);
    run(padded_in.cview(), padded_out.view());
    run(contiguous_in.cview(), contiguous_out.view());
    check_same_output(padded_out, contiguous_out);
    CHECK(padded_in.padding_intact());
}

}  // namespace vigil_test
