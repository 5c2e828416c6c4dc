// Tests of vigil/core/image_view.hpp and vigil/core/image.hpp.
#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>
#include <vigil/core/image.hpp>
#include <vigil/core/image_view.hpp>
#include <vigil/core/pixel.hpp>

#include "padded_buffer.hpp"

using namespace vigil;

TEST_CASE("image_view: strided access, rows and sub-views address the right pixels") {
    // A 4x3 image stored with a stride of 5 elements: value = 10*y + x, column 4 is padding (99).
    std::array<int, 15> px{0, 1, 2, 3, 99, 10, 11, 12, 13, 99, 20, 21, 22, 23, 99};
    image_view<int> v(px.data(), 4, 3, element_stride(5));
    CHECK(v.stride_bytes() == 5 * 4);
    CHECK(v(3, 2) == 23);
    CHECK(v.row(1)[2] == 12);
    CHECK(v.row(1).size() == 4);
    CHECK_FALSE(v.contiguous());
    const auto s = sub(v, {1, 1, 2, 2});
    CHECK(s.width() == 2);
    CHECK(s.stride_bytes() == 20);
    CHECK(s(0, 0) == 11);
    CHECK(s(1, 1) == 22);
    s(1, 0) = -1;  // writes through to the parent
    CHECK(px[7] == -1);
    image_view<const int> c = v;  // const conversion
    CHECK(c(2, 1) == -1);
    CHECK(c.stride_bytes() == 20);
    // The same view from its byte stride.
    const image_view<int> b(px.data(), 4, 3, byte_stride(20));
    CHECK(&b(3, 2) == &v(3, 2));
    STATIC_REQUIRE(!std::is_convertible_v<image_view<const int>, image_view<int>>);
    // A stride is a byte_stride or an element_stride, never a bare integer: no unit mix-ups.
    STATIC_REQUIRE(!std::is_constructible_v<image_view<int>, int*, int, int, int>);
    STATIC_REQUIRE(!std::is_constructible_v<image_view<int>, int*, int, int, std::ptrdiff_t>);
    STATIC_REQUIRE(!std::is_convertible_v<std::ptrdiff_t, byte_stride>);
    STATIC_REQUIRE(!std::is_convertible_v<element_stride, byte_stride>);
}

TEST_CASE("image_view: rgb8 rows 304 bytes apart (width 101, 4-byte row alignment) address the right bytes") {
    // 101 * 3 = 303 bytes of pixels and one of padding per row: not a whole number of pixels.
    constexpr int w = 101, h = 4;
    constexpr std::ptrdiff_t stride = 304;
    std::vector<unsigned char> bytes(stride * h, vigil_test::poison);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int k = 0; k < 3; ++k) bytes[static_cast<std::size_t>(y * stride + 3 * x + k)] = static_cast<unsigned char>(y * 7 + x + k);
    const image_view<rgb8> v(reinterpret_cast<rgb8*>(bytes.data()), w, h, byte_stride(stride));
    CHECK(v.stride_bytes() == 304);
    CHECK_FALSE(v.contiguous());
    for (int y = 0; y < h; ++y) {
        CHECK(reinterpret_cast<unsigned char*>(v.row_ptr(y)) == bytes.data() + y * stride);
        CHECK(reinterpret_cast<unsigned char*>(v.row(y).data()) == bytes.data() + y * stride);
        CHECK(reinterpret_cast<unsigned char*>(&v(100, y)) == bytes.data() + y * stride + 300);
    }
    CHECK(v(100, 3) == rgb8{121, 122, 123});
    const image_view<const rgb8> s = sub(image_view<const rgb8>(v), {99, 1, 2, 3});
    CHECK(s.stride_bytes() == 304);
    CHECK(reinterpret_cast<const unsigned char*>(&s(1, 2)) == bytes.data() + 3 * stride + 300);
    // copy and fill touch the pixels only: the padding byte of every row keeps its poison.
    std::vector<rgb8> packed(static_cast<std::size_t>(w * h));
    const image_view<rgb8> contiguous(packed.data(), w, h);
    CHECK(contiguous.contiguous());
    copy(image_view<const rgb8>(v), contiguous);
    CHECK(packed[static_cast<std::size_t>(3 * w + 100)] == v(100, 3));
    fill(v, rgb8{1, 2, 3});
    for (int y = 0; y < h; ++y) CHECK(bytes[static_cast<std::size_t>(y * stride + 303)] == vigil_test::poison);
    copy(image_view<const rgb8>(contiguous), v);
    CHECK(v(100, 3) == rgb8{121, 122, 123});
    for (int y = 0; y < h; ++y) CHECK(bytes[static_cast<std::size_t>(y * stride + 303)] == vigil_test::poison);
}

TEST_CASE("image_view: bad input gives vigil::error") {
    std::array<int, 4> px{};
    CHECK_THROWS_WITH(image_view<int>(px.data(), -1, 2), Catch::Contains("negative"));
    CHECK_THROWS_WITH(image_view<int>(px.data(), 4, 1, element_stride(3)),
                      Catch::Contains("stride of 3 elements is smaller than the width 4"));
    CHECK_THROWS_WITH(image_view<int>(px.data(), 4, 1, byte_stride(12)),
                      Catch::Contains("stride of 12 bytes is smaller than a row of 4 x 4 = 16 bytes"));
    CHECK_THROWS_WITH(image_view<int>(px.data(), 1, 2, byte_stride(6)),
                      Catch::Contains("stride of 6 bytes is not a multiple of 4, the alignment of the pixel type"));
    CHECK_THROWS_AS(image_view<int>(px.data(), 0, 2, byte_stride(-4)), vigil::error);
    CHECK_THROWS_AS(image_view<int>(nullptr, 2, 2), vigil::error);
    image_view<int> v(px.data(), 2, 2);
    CHECK_THROWS_WITH(sub(v, {1, 1, 2, 1}), Catch::Contains("is not inside the 2x2 image"));
    CHECK_THROWS_AS(sub(v, {-1, 0, 1, 1}), vigil::error);
    CHECK_THROWS_AS(sub(v, {0, 0, -1, 1}), vigil::error);
#if VIGIL_CHECKED
    CHECK_THROWS_WITH(v(2, 0), Catch::Contains("outside 2x2"));
    CHECK_THROWS_AS(v.row(2), vigil::error);
#endif
    // An empty sub-view is allowed and empty.
    CHECK(sub(v, {1, 1, 0, 0}).empty());
}

TEST_CASE("image: aligned rows, zero-initialised, deep copies") {
    image<std::uint8_t> a(70, 3);
    CHECK(a.stride_bytes() == 128);  // 70 bytes padded to two 64-byte lines
    CHECK(reinterpret_cast<std::uintptr_t>(a.data()) % 64 == 0);
    CHECK(reinterpret_cast<std::uintptr_t>(a.view().row_ptr(1)) % 64 == 0);
    CHECK(a(69, 2) == 0);
    a(5, 1) = 7;
    image<std::uint8_t> b = a;
    b(5, 1) = 9;
    CHECK(a(5, 1) == 7);
    image<float> f(3, 2, 1.5f);
    CHECK(f(2, 1) == 1.5f);
    CHECK(f.stride_bytes() == 64);
    CHECK(image<rgb8>(101, 2).stride_bytes() == 303);  // 3-byte pixels: packed rows
    image<std::uint8_t> moved = std::move(b);
    CHECK(moved(5, 1) == 9);
    CHECK_THROWS_AS(image<std::uint8_t>(-3, 2), vigil::error);
    image<std::uint8_t> empty;
    CHECK(empty.view().empty());
}

TEST_CASE("image: a chosen row alignment, kept by copies") {
    image<rgb8> a(101, 3, row_alignment(4));  // a Windows bitmap's rows
    CHECK(a.stride_bytes() == 304);
    CHECK(a.view().stride_bytes() == 304);
    CHECK(reinterpret_cast<std::uintptr_t>(a.data()) % 64 == 0);
    a(100, 2) = rgb8{1, 2, 3};
    const auto* bytes = reinterpret_cast<const unsigned char*>(a.data());
    CHECK(bytes[2 * 304 + 300] == 1);
    CHECK(bytes[2 * 304 + 302] == 3);
    const image<rgb8> b = a;
    CHECK(b.stride_bytes() == 304);
    CHECK(b(100, 2) == rgb8{1, 2, 3});
    const image<float> page(10, 2, row_alignment(4096));
    CHECK(page.stride_bytes() == 4096);
    CHECK(reinterpret_cast<std::uintptr_t>(page.view().row_ptr(1)) % 4096 == 0);
    CHECK_THROWS_WITH(image<rgb8>(4, 4, row_alignment(12)), Catch::Contains("row alignment 12 is not a power of two"));
    CHECK_THROWS_WITH(image<float>(4, 4, row_alignment(2)),
                      Catch::Contains("row alignment 2 is not a power of two that 4, the alignment of the pixel type, divides"));
}

TEST_CASE("copy and fill: same-size check") {
    image<int> a(3, 3, 4), b(3, 3), c(2, 3);
    copy(a.cview(), b.view());
    CHECK(b(2, 2) == 4);
    CHECK_THROWS_WITH(copy(a.cview(), c.view()), Catch::Contains("sizes differ, 3x3 and 2x3"));
}
