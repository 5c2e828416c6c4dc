// Pixel types: 8-bit grey, 8-bit RGB and BGR, float grey; the `pixel` concept.
#pragma once

#include <cstdint>
#include <iosfwd>  // operator<< below are templates: whoever has a stream has <ostream>
#include <type_traits>

#include "vigil/core/config.hpp"

namespace vigil::inline VIGIL_ABI {

using gray8 = std::uint8_t;
using gray32f = float;

/// 8-bit colour in R, G, B memory order (stb_image, PNG).
struct rgb8 {
    std::uint8_t r{}, g{}, b{};
    friend constexpr bool operator==(const rgb8&, const rgb8&) = default;
};

/// 8-bit colour in B, G, R memory order (OpenCV's default).
struct bgr8 {
    std::uint8_t b{}, g{}, r{};
    friend constexpr bool operator==(const bgr8&, const bgr8&) = default;
};

static_assert(sizeof(rgb8) == 3 && sizeof(bgr8) == 3, "colour pixels must be packed triplets");

/// A pixel is any trivially copyable value type: images are plain arrays of them.
template <class T>
concept pixel = std::is_trivially_copyable_v<T> && std::is_default_constructible_v<T>;

template <class Char, class Traits>
std::basic_ostream<Char, Traits>& operator<<(std::basic_ostream<Char, Traits>& os, const rgb8& p) {
    return os << "rgb(" << int(p.r) << ", " << int(p.g) << ", " << int(p.b) << ')';
}
template <class Char, class Traits>
std::basic_ostream<Char, Traits>& operator<<(std::basic_ostream<Char, Traits>& os, const bgr8& p) {
    return os << "bgr(" << int(p.b) << ", " << int(p.g) << ", " << int(p.r) << ')';
}

}  // namespace vigil::inline VIGIL_ABI
