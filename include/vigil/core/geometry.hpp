// Points, sizes and axis-aligned rectangles, and the overlap ratio of Eq. 4.2.
#pragma once

#include <algorithm>
#include <iosfwd>  // operator<< below are templates: whoever has a stream has <ostream>
#include <type_traits>

#include "vigil/core/config.hpp"

namespace vigil::inline VIGIL_ABI {

template <class T = int>
struct point {
    T x{};
    T y{};
    friend constexpr bool operator==(const point&, const point&) = default;
};

template <class T = int>
struct extent {
    T width{};
    T height{};
    [[nodiscard]] constexpr T area() const noexcept { return width * height; }
    friend constexpr bool operator==(const extent&, const extent&) = default;
};

/// An axis-aligned rectangle: top-left corner (x, y), width and height; it covers the pixels
/// x <= u < x + width, y <= v < y + height (the convention of cv::Rect).
template <class T = int>
struct rect {
    T x{};
    T y{};
    T width{};
    T height{};

    [[nodiscard]] constexpr T right() const noexcept { return x + width; }    // one past the last column
    [[nodiscard]] constexpr T bottom() const noexcept { return y + height; }  // one past the last row
    [[nodiscard]] constexpr T area() const noexcept { return width * height; }
    [[nodiscard]] constexpr bool empty() const noexcept { return width <= 0 || height <= 0; }
    [[nodiscard]] constexpr bool contains(point<T> p) const noexcept {
        return p.x >= x && p.x < right() && p.y >= y && p.y < bottom();
    }
    /// True when `inner` lies entirely inside this rectangle.
    [[nodiscard]] constexpr bool contains(const rect& inner) const noexcept {
        return inner.x >= x && inner.y >= y && inner.right() <= right() && inner.bottom() <= bottom();
    }
    friend constexpr bool operator==(const rect&, const rect&) = default;
};

/// The common part of two rectangles; an empty rect (all zero) when they do not overlap.
template <class T>
[[nodiscard]] constexpr rect<T> intersection(const rect<T>& a, const rect<T>& b) noexcept {
    const T x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
    const T x1 = std::min(a.right(), b.right()), y1 = std::min(a.bottom(), b.bottom());
    if (x1 <= x0 || y1 <= y0) return {};
    return {x0, y0, x1 - x0, y1 - y0};
}

/// The smallest rectangle that holds both (the bounding box of their union).
template <class T>
[[nodiscard]] constexpr rect<T> bounding_rect(const rect<T>& a, const rect<T>& b) noexcept {
    if (a.empty()) return b;
    if (b.empty()) return a;
    const T x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y);
    const T x1 = std::max(a.right(), b.right()), y1 = std::max(a.bottom(), b.bottom());
    return {x0, y0, x1 - x0, y1 - y0};
}

/// Overlap ratio of Eq. 4.2: area(D ∩ T) / area(D ∪ T), where the union is the set union
/// (area(D) + area(T) - area(D ∩ T)), not the bounding box. 0 when both are empty.
template <class T>
[[nodiscard]] constexpr double overlap_ratio(const rect<T>& detection, const rect<T>& truth) noexcept {
    const double common = static_cast<double>(intersection(detection, truth).area());
    const double a = detection.empty() ? 0.0 : static_cast<double>(detection.area());
    const double b = truth.empty() ? 0.0 : static_cast<double>(truth.area());
    const double joint = a + b - common;
    return joint > 0.0 ? common / joint : 0.0;
}

template <class Char, class Traits, class T>
std::basic_ostream<Char, Traits>& operator<<(std::basic_ostream<Char, Traits>& os, const point<T>& p) {
    return os << '(' << p.x << ", " << p.y << ')';
}
template <class Char, class Traits, class T>
std::basic_ostream<Char, Traits>& operator<<(std::basic_ostream<Char, Traits>& os, const extent<T>& s) {
    return os << s.width << 'x' << s.height;
}
template <class Char, class Traits, class T>
std::basic_ostream<Char, Traits>& operator<<(std::basic_ostream<Char, Traits>& os, const rect<T>& r) {
    return os << '[' << r.x << ", " << r.y << ", " << r.width << 'x' << r.height << ']';
}

}  // namespace vigil::inline VIGIL_ABI
