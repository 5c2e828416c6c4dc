// Drawing for examples and reports: rectangles, filled boxes, lines and a 5x7 bitmap font.
// Everything is clipped to the image: drawing partly or wholly outside is never an error.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "vigil/core/config.hpp"
#include "vigil/core/geometry.hpp"
#include "vigil/core/image_view.hpp"

namespace vigil::inline VIGIL_ABI {

/// Sets pixel (x, y) when it lies inside the image.
template <class Pixel>
constexpr void plot(const image_view<Pixel>& img, int x, int y, const Pixel& color) noexcept {
    if (x >= 0 && y >= 0 && x < img.width() && y < img.height()) img.row_ptr(y)[x] = color;
}

/// Fills `r` (clipped).
template <class Pixel>
constexpr void fill_rect(const image_view<Pixel>& img, const rect<int>& r, const Pixel& color) noexcept {
    const rect<int> c = intersection(r, img.bounds());
    for (int y = c.y; y < c.bottom(); ++y)
        for (int x = c.x; x < c.right(); ++x) img.row_ptr(y)[x] = color;
}

/// Outlines `r` with a border `thickness` pixels wide drawn inside it (clipped).
template <class Pixel>
constexpr void draw_rect(const image_view<Pixel>& img, const rect<int>& r, const Pixel& color, int thickness = 1) noexcept {
    const int t = std::max(1, std::min({thickness, (r.width + 1) / 2, (r.height + 1) / 2}));
    if (r.empty()) return;
    fill_rect(img, {r.x, r.y, r.width, t}, color);
    fill_rect(img, {r.x, r.bottom() - t, r.width, t}, color);
    fill_rect(img, {r.x, r.y, t, r.height}, color);
    fill_rect(img, {r.right() - t, r.y, t, r.height}, color);
}

/// A one-pixel line from a to b inclusive (Bresenham), clipped.
template <class Pixel>
constexpr void draw_line(const image_view<Pixel>& img, point<int> a, point<int> b, const Pixel& color) noexcept {
    const int dx = std::abs(b.x - a.x), dy = -std::abs(b.y - a.y);
    const int sx = a.x < b.x ? 1 : -1, sy = a.y < b.y ? 1 : -1;
    int err = dx + dy;
    for (;;) {
        plot(img, a.x, a.y, color);
        if (a.x == b.x && a.y == b.y) break;
        const int e2 = 2 * err;
        if (e2 >= dy) err += dy, a.x += sx;
        if (e2 <= dx) err += dx, a.y += sy;
    }
}

namespace detail {
// 5x7 glyphs for ASCII 32..95 (lower case is drawn as upper case); row bits, MSB = left column.
inline constexpr std::array<std::array<std::uint8_t, 7>, 64> font5x7{{
    {0, 0, 0, 0, 0, 0, 0},                          // ' '
    {4, 4, 4, 4, 4, 0, 4},                          // !
    {10, 10, 0, 0, 0, 0, 0},                        // "
    {10, 10, 31, 10, 31, 10, 10},                   // #
    {4, 15, 20, 14, 5, 30, 4},                      // $
    {24, 25, 2, 4, 8, 19, 3},                       // %
    {12, 18, 20, 8, 21, 18, 13},                    // &
    {4, 4, 0, 0, 0, 0, 0},                          // '
    {2, 4, 8, 8, 8, 4, 2},                          // (
    {8, 4, 2, 2, 2, 4, 8},                          // )
    {0, 4, 21, 14, 21, 4, 0},                       // *
    {0, 4, 4, 31, 4, 4, 0},                         // +
    {0, 0, 0, 0, 12, 4, 8},                         // ,
    {0, 0, 0, 31, 0, 0, 0},                         // -
    {0, 0, 0, 0, 0, 12, 12},                        // .
    {0, 1, 2, 4, 8, 16, 0},                         // /
    {14, 17, 19, 21, 25, 17, 14},                   // 0
    {4, 12, 4, 4, 4, 4, 14},                        // 1
    {14, 17, 1, 2, 4, 8, 31},                       // 2
    {31, 2, 4, 2, 1, 17, 14},                       // 3
    {2, 6, 10, 18, 31, 2, 2},                       // 4
    {31, 16, 30, 1, 1, 17, 14},                     // 5
    {6, 8, 16, 30, 17, 17, 14},                     // 6
    {31, 1, 2, 4, 8, 8, 8},                         // 7
    {14, 17, 17, 14, 17, 17, 14},                   // 8
    {14, 17, 17, 15, 1, 2, 12},                     // 9
    {0, 12, 12, 0, 12, 12, 0},                      // :
    {0, 12, 12, 0, 12, 4, 8},                       // ;
    {2, 4, 8, 16, 8, 4, 2},                         // <
    {0, 0, 31, 0, 31, 0, 0},                        // =
    {8, 4, 2, 1, 2, 4, 8},                          // >
    {14, 17, 1, 2, 4, 0, 4},                        // ?
    {14, 17, 1, 13, 21, 21, 14},                    // @
    {14, 17, 17, 17, 31, 17, 17},                   // A
    {30, 17, 17, 30, 17, 17, 30},                   // B
    {14, 17, 16, 16, 16, 17, 14},                   // C
    {28, 18, 17, 17, 17, 18, 28},                   // D
    {31, 16, 16, 30, 16, 16, 31},                   // E
    {31, 16, 16, 30, 16, 16, 16},                   // F
    {14, 17, 16, 23, 17, 17, 15},                   // G
    {17, 17, 17, 31, 17, 17, 17},                   // H
    {14, 4, 4, 4, 4, 4, 14},                        // I
    {7, 2, 2, 2, 2, 18, 12},                        // J
    {17, 18, 20, 24, 20, 18, 17},                   // K
    {16, 16, 16, 16, 16, 16, 31},                   // L
    {17, 27, 21, 21, 17, 17, 17},                   // M
    {17, 17, 25, 21, 19, 17, 17},                   // N
    {14, 17, 17, 17, 17, 17, 14},                   // O
    {30, 17, 17, 30, 16, 16, 16},                   // P
    {14, 17, 17, 17, 21, 18, 13},                   // Q
    {30, 17, 17, 30, 20, 18, 17},                   // R
    {15, 16, 16, 14, 1, 1, 30},                     // S
    {31, 4, 4, 4, 4, 4, 4},                         // T
    {17, 17, 17, 17, 17, 17, 14},                   // U
    {17, 17, 17, 17, 17, 10, 4},                    // V
    {17, 17, 17, 21, 21, 21, 10},                   // W
    {17, 17, 10, 4, 10, 17, 17},                    // X
    {17, 17, 17, 10, 4, 4, 4},                      // Y
    {31, 1, 2, 4, 8, 16, 31},                       // Z
    {14, 8, 8, 8, 8, 8, 14},                        // [
    {0, 16, 8, 4, 2, 1, 0},                         // backslash
    {14, 2, 2, 2, 2, 2, 14},                        // ]
    {4, 10, 17, 0, 0, 0, 0},                        // ^
    {0, 0, 0, 0, 0, 0, 31},                         // _
}};

constexpr const std::array<std::uint8_t, 7>& glyph(char c) noexcept {
    int code = static_cast<unsigned char>(c);
    if (code >= 'a' && code <= 'z') code -= 'a' - 'A';
    if (code == '|') code = '!';  // close enough for a report
    if (code < 32 || code > 95) code = '?';
    return font5x7[static_cast<std::size_t>(code - 32)];
}
}  // namespace detail

/// Width and height in pixels of `text` drawn with draw_text at `scale` (6 x 8 pixels a character
/// cell at scale 1, one text line).
[[nodiscard]] constexpr extent<int> text_size(std::string_view text, int scale = 1) noexcept {
    return {static_cast<int>(text.size()) * 6 * scale, 8 * scale};
}

/// Draws `text` with its top-left corner at `origin` in the built-in 5x7 font, each font pixel a
/// scale x scale square (clipped).
template <class Pixel>
constexpr void draw_text(const image_view<Pixel>& img, point<int> origin, std::string_view text, const Pixel& color,
                         int scale = 1) noexcept {
    scale = std::max(1, scale);
    for (std::size_t i = 0; i < text.size(); ++i) {
        const auto& rows = detail::glyph(text[i]);
        const int x0 = origin.x + static_cast<int>(i) * 6 * scale;
        for (int gy = 0; gy < 7; ++gy)
            for (int gx = 0; gx < 5; ++gx)
                if (rows[static_cast<std::size_t>(gy)] & (16 >> gx))
                    fill_rect(img, {x0 + gx * scale, origin.y + gy * scale, scale, scale}, color);
    }
}

/// Text on a filled background box with a one-scale margin, for labelling detections.
template <class Pixel>
constexpr void draw_label(const image_view<Pixel>& img, point<int> origin, std::string_view text, const Pixel& ink,
                          const Pixel& background, int scale = 1) noexcept {
    const extent<int> s = text_size(text, scale);
    fill_rect(img, {origin.x, origin.y, s.width + 2 * scale, s.height + scale}, background);
    draw_text(img, {origin.x + scale, origin.y + scale}, text, ink, scale);
}

}  // namespace vigil::inline VIGIL_ABI
