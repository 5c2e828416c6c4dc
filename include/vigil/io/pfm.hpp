// vigil/io/pfm.hpp — grey Portable Float Map files ("Pf"), the format of Middlebury's ground-truth
// disparities:
//
//   Pf\n            (PF would be three channels: rejected, vigil reads grey maps only)
//   <width> <height>\n
//   <scale>\n       (negative: little-endian floats, positive: big-endian; |scale| is not applied)
//   width * height 32-bit floats, rows from the BOTTOM of the image to the top
//
// The parser is strict and bounded, so that it can be fuzzed: every deviation (bad magic, missing
// or non-numeric header fields, sizes outside [1, 65536] or above 2^28 pixels, zero or non-finite
// scale, too few or too many data bytes) is a vigil::error naming the source and what was
// expected. Values are kept as stored: +infinity marks unknown disparities in Middlebury files.
#pragma once

#include <bit>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "vigil/core/error.hpp"
#include "vigil/core/file.hpp"
#include "vigil/core/image.hpp"
#include "vigil/core/image_view.hpp"

namespace vigil::inline VIGIL_ABI {

namespace detail {
struct pfm_header_reader {
    std::string_view data;
    const std::string& name;
    std::size_t pos = 0;

    [[noreturn]] void error(const std::string& what) const {
        fail("read_pfm: " + name + ": " + what + " (at byte " + std::to_string(pos) + ")");
    }
    static bool blank(char c) noexcept { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
    void skip_blanks() {
        while (pos < data.size() && blank(data[pos])) ++pos;
    }
    /// The next whitespace-delimited token, at most 32 characters.
    std::string_view token(const char* what) {
        skip_blanks();
        const std::size_t start = pos;
        while (pos < data.size() && !blank(data[pos]) && pos - start <= 32) ++pos;
        if (pos == start) error(std::string("expected ") + what + ", got the end of the file");
        if (pos - start > 32) error(std::string("expected ") + what + ", got an over-long token");
        return data.substr(start, pos - start);
    }
    int dimension(const char* what) {
        const std::string_view t = token(what);
        int value = 0;
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
        if (ec != std::errc{} || end != t.data() + t.size())
            error(std::string("expected ") + what + " as a decimal integer, got '" + std::string(t) + "'");
        if (value < 1 || value > 65536)
            error(std::string(what) + " " + std::to_string(value) + " is outside [1, 65536]");
        return value;
    }
    double scale() {
        const std::string_view t = token("the scale (negative for little-endian)");
        // std::from_chars for double is not in every standard library we support: strtod on a copy.
        const std::string copy(t);
        char* end = nullptr;
        const double value = std::strtod(copy.c_str(), &end);
        if (end != copy.c_str() + copy.size() || !std::isfinite(value) || value == 0)
            error("expected a finite, non-zero scale, got '" + copy + "'");
        return value;
    }
};
}  // namespace detail

/// Parses a grey PFM held in memory; `name` appears in error messages. Row 0 of the result is
/// the top of the image (the file's last row).
[[nodiscard]] inline image<float> parse_pfm(std::string_view data, const std::string& name = "<memory>") {
    detail::pfm_header_reader r{data, name};
    if (data.size() < 2 || data[0] != 'P' || (data[1] != 'f' && data[1] != 'F'))
        r.error("expected the magic 'Pf' of a grey PFM file");
    if (data[1] == 'F') r.error("colour PFM ('PF') is not supported, expected grey 'Pf'");
    r.pos = 2;
    if (r.pos >= data.size() || !detail::pfm_header_reader::blank(data[r.pos]))
        r.error("expected white space after 'Pf'");
    const int width = r.dimension("the width");
    const int height = r.dimension("the height");
    if (static_cast<std::int64_t>(width) * height > (std::int64_t{1} << 28))
        r.error("image " + std::to_string(width) + "x" + std::to_string(height) + " has more than 2^28 pixels");
    const double scale = r.scale();
    // Exactly one white-space character separates the header from the data.
    if (r.pos >= data.size() || !detail::pfm_header_reader::blank(data[r.pos]))
        r.error("expected one white-space character after the scale");
    ++r.pos;
    const std::size_t expected = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4;
    const std::size_t available = data.size() - r.pos;
    if (available != expected)
        r.error("expected " + std::to_string(expected) + " data bytes for " + std::to_string(width) + "x" +
                std::to_string(height) + " floats, got " + std::to_string(available));
    const bool little = scale < 0;
    const bool swap = little != (std::endian::native == std::endian::little);
    image<float> out(width, height);
    const char* bytes = data.data() + r.pos;
    for (int y = 0; y < height; ++y) {
        float* row = out.view().row_ptr(height - 1 - y);
        for (int x = 0; x < width; ++x) {
            std::uint32_t word;
            std::memcpy(&word, bytes + (static_cast<std::size_t>(y) * width + static_cast<std::size_t>(x)) * 4, 4);
            if (swap)
                word = (word >> 24) | ((word >> 8) & 0xff00u) | ((word << 8) & 0xff0000u) | (word << 24);
            std::memcpy(&row[x], &word, 4);
        }
    }
    return out;
}

/// Reads a grey PFM file. Throws vigil::error when the file cannot be read or is malformed.
[[nodiscard]] inline image<float> read_pfm(const std::filesystem::path& path) {
    return parse_pfm(read_file(path.string(), "read_pfm"), path.string());
}

/// The PFM bytes of a grey float image (little-endian, scale -1, rows bottom to top).
[[nodiscard]] inline std::string format_pfm(image_view<const float> img) {
    require_non_empty(img, "format_pfm");
    std::string out = "Pf\n" + std::to_string(img.width()) + " " + std::to_string(img.height()) + "\n-1\n";
    const std::size_t header = out.size();
    out.resize(header + static_cast<std::size_t>(img.width()) * static_cast<std::size_t>(img.height()) * 4);
    for (int y = 0; y < img.height(); ++y) {
        const float* row = img.row_ptr(img.height() - 1 - y);
        for (int x = 0; x < img.width(); ++x) {
            std::uint32_t word;
            std::memcpy(&word, &row[x], 4);
            if constexpr (std::endian::native != std::endian::little)
                word = (word >> 24) | ((word >> 8) & 0xff00u) | ((word << 8) & 0xff0000u) | (word << 24);
            std::memcpy(out.data() + header + (static_cast<std::size_t>(y) * img.width() + static_cast<std::size_t>(x)) * 4,
                        &word, 4);
        }
    }
    return out;
}

/// Writes a grey float image as a PFM file. Throws vigil::error when the file cannot be written.
inline void write_pfm(const std::filesystem::path& path, image_view<const float> img) {
    const std::string data = format_pfm(img);
    std::ofstream out(path, std::ios::binary);
    if (!out.write(data.data(), static_cast<std::streamsize>(data.size())))
        fail("write_pfm: cannot write " + path.string());
}

}  // namespace vigil::inline VIGIL_ABI
