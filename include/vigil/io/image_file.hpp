// vigil/io/image_file.hpp — OPT-IN image files: read PNG, JPEG, BMP (stb_image) and PGM/PPM (our own
// reader, as cv::imread reads them), write PNG
// (stb_image_write). This is the only library header that includes a third-party header.
//
// It compiles stb's decoders into the including translation unit as static functions
// (STB_IMAGE_STATIC), so nothing needs linking: put the stb headers on the include path
// (Debian: libstb-dev, /usr/include/stb; CMake: link vigil::io). A program that already compiles
// stb_image itself defines VIGIL_STB_EXTERNAL before including this header, and provides
// STB_IMAGE_IMPLEMENTATION / STB_IMAGE_WRITE_IMPLEMENTATION in one of its own files.
//
// Decoded JPEG pixels can differ by a grey level or two from other decoders (libjpeg, as used by
// OpenCV): compare detectors on the same decoded pixels, not on the same file.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "vigil/core/error.hpp"
#include "vigil/core/file.hpp"
#include "vigil/core/image.hpp"
#include "vigil/core/image_view.hpp"
#include "vigil/core/pixel.hpp"

#ifndef VIGIL_STB_EXTERNAL
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wcast-qual"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#pragma GCC diagnostic ignored "-Wpedantic"
#if defined(__clang__)
#pragma GCC diagnostic ignored "-Wunused-but-set-variable"
#pragma GCC diagnostic ignored "-Wcomma"
#endif
#endif
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_NO_STDIO  // we read files ourselves, to name them in errors
// Only the formats vigil documents: every other stb decoder (GIF, PSD, TGA, HDR, PIC, and its PNM
// reader, which vigil replaces) is code a corrupt file could reach for nothing.
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_ONLY_BMP
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#endif
#include <stb_image.h>
#include <stb_image_write.h>
#ifndef VIGIL_STB_EXTERNAL
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
#endif

namespace vigil::inline VIGIL_ABI {

namespace detail {

inline std::string read_image_bytes(const std::filesystem::path& path, const char* what) {
    std::string bytes = read_file(path.string(), what);
    if (bytes.empty()) fail(std::string(what) + ": " + in_quotes(path.string()) + " is empty");
    return bytes;
}

/// Decoded 8-bit pixels, interleaved: from stb (freed by stb) or from the PNM reader (std::free).
struct decoded_pixels {
    std::unique_ptr<unsigned char, void (*)(void*)> data{nullptr, stbi_image_free};
    int width = 0, height = 0;
    int channels = 0;  // of `data`: what stb was asked for, or the PNM's own (1 or 3)
};

inline decoded_pixels decode(std::span<const unsigned char> bytes, int channels, const std::string& name,
                         long long max_pixels);

}  // namespace detail

/// The largest image the readers decode (134 megapixels, e.g. 16384 x 8192); a file that declares
/// more is rejected before any pixel memory is allocated, so a corrupt header cannot exhaust memory.
inline constexpr long long image_file_max_pixels = 1LL << 27;

namespace detail {

/// A binary PGM (P5) or PPM (P6), read by vigil rather than stb_image: Debian's 2022 stb, fuzzed,
/// overflowed an int on long header numbers, returned uninitialised pixels for missing data,
/// passed a null pointer to memcpy for width 0, and read 16-bit samples byte-swapped and past its
/// buffer. The header follows the format (and stb): whitespace and '#' comments before each of
/// width, height and maximum value, the samples one character after the maximum value. Samples
/// become 8-bit pixels as cv::imread makes them: a byte as it is when maxval <= 255 (no
/// rescaling), else the high byte of the big-endian 16-bit sample.
inline decoded_pixels decode_pnm(std::span<const unsigned char> bytes, const std::string& name, long long max_pixels) {
    std::size_t i = 2;  // after "P5" / "P6"
    long long field[3] = {};  // width, height, maximum value
    for (long long& value : field) {
        for (;;) {  // whitespace and '#' comments before each number
            while (i < bytes.size() && (bytes[i] == ' ' || (bytes[i] >= '\t' && bytes[i] <= '\r'))) ++i;
            if (i < bytes.size() && bytes[i] == '#') {
                while (i < bytes.size() && bytes[i] != '\n' && bytes[i] != '\r') ++i;
                continue;
            }
            break;
        }
        while (i < bytes.size() && bytes[i] >= '0' && bytes[i] <= '9') {
            value = value * 10 + (bytes[i++] - '0');
            if (value > (1LL << 24))
                fail("decode_image: " + name + " has a PNM header number above 2^24 (width, height or maximum value)");
        }
    }
    const auto [width, height, maxval] = field;
    if (width * height > max_pixels)
        fail("decode_image: " + name + " declares " + std::to_string(width) + "x" + std::to_string(height) +
             " pixels, more than the limit of " + std::to_string(max_pixels));
    if (width <= 0 || height <= 0)
        fail("decode_image: " + name + " declares an empty " + std::to_string(width) + "x" + std::to_string(height) + " image");
    if (maxval <= 0 || maxval > 65535)
        fail("decode_image: " + name + " has a PNM maximum value of " + std::to_string(maxval) + ", expected 1 to 65535");
    decoded_pixels out;
    out.width = static_cast<int>(width);
    out.height = static_cast<int>(height);
    out.channels = bytes[1] == '6' ? 3 : 1;
    const std::size_t sample = maxval > 255 ? 2 : 1;
    const auto count = static_cast<std::size_t>(width * height * out.channels);  // < 2^27 * 3
    const std::size_t data = i + 1;
    const long long have = static_cast<long long>(bytes.size()) - static_cast<long long>(data);
    if (have < static_cast<long long>(count * sample))
        fail("decode_image: " + name + " is a truncated PNM: " + std::to_string(std::max(have, 0LL)) +
             " bytes of pixel data, " + std::to_string(count * sample) + " expected");
    out.data = {static_cast<unsigned char*>(std::malloc(count)), std::free};
    if (!out.data) fail("decode_image: " + name + ": out of memory");
    for (std::size_t k = 0; k < count; ++k) out.data.get()[k] = bytes[data + sample * k];  // the high byte
    return out;
}

/// stb_image (Debian's 2022 copy) builds a JPEG Huffman table from the 16 code counts of a DHT
/// segment without checking that they sum to at most 256: more codes write past its 257-entry
/// size table (found by fuzzing). We walk the JPEG's markers the way stb reads them - padding
/// bytes skipped between segments, the entropy-coded data after each SOS skipped up to the next
/// marker (FF 00 stuffing and RSTn are data) - and reject any table with more than 256 codes.
/// Every table stb could read is checked; a file where one of them is corrupt is corrupt anyway.
inline void check_jpeg_huffman_tables(std::span<const unsigned char> b, const std::string& name) {
    const std::size_t size = b.size();
    // SOI as stb finds it: FF, any number of FF fill bytes, D8 (found by fuzzing: FF FF D8).
    std::size_t i = 0;
    if (size < 2 || b[0] != 0xFF) return;
    while (i < size && b[i] == 0xFF) ++i;
    if (i >= size || b[i] != 0xD8) return;
    ++i;
    const auto at = [&](std::size_t k) -> unsigned { return k < size ? b[k] : 0u; };  // stb reads 0 past the end
    while (i < size) {
        if (b[i] != 0xFF) {  // padding between segments
            ++i;
            continue;
        }
        while (i < size && b[i] == 0xFF) ++i;  // fill bytes
        if (i >= size) return;
        const unsigned marker = b[i++];
        if (marker == 0xD9) return;                                                     // EOI
        if (marker == 0x00 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) continue;  // no length
        const std::size_t length = at(i) << 8 | at(i + 1);
        if (marker == 0xC4) {  // DHT: tables one after another, as stb's loop reads them
            long long left = static_cast<long long>(length) - 2;
            std::size_t p = i + 2;
            while (left > 0 && p < size) {
                unsigned codes = 0;
                for (std::size_t k = 1; k <= 16; ++k) codes += at(p + k);
                if (codes > 256)
                    fail("decode_image: " + name + " has a JPEG Huffman table of " + std::to_string(codes) +
                         " codes at byte " + std::to_string(p) + ", at most 256 are possible");
                p += 17 + codes;
                left -= 17 + static_cast<long long>(codes);
            }
        }
        i += length;
        if (marker == 0xDA) {  // SOS: entropy-coded data up to the next marker
            while (i < size) {
                if (b[i] != 0xFF) {
                    ++i;
                    continue;
                }
                std::size_t j = i + 1;
                while (j < size && b[j] == 0xFF) ++j;
                if (j >= size) return;
                if (b[j] == 0x00 || (b[j] >= 0xD0 && b[j] <= 0xD7)) {  // stuffed 0xFF or a restart marker
                    i = j + 1;
                    continue;
                }
                i = j - 1;  // the FF before the marker: the outer loop reads it
                break;
            }
        }
    }
}

/// Two guards for PNGs ahead of stb_image (Debian's 2022 copy), both found by fuzzing:
/// - a chunk longer than the rest of the file is an error: stb grows its buffer to a declared
///   IDAT length before reading the data, so a 16 KB file could make it allocate 2 GiB (the file is
///   truncated, and stb would fail on it after the allocation);
/// - empty IDAT chunks, which the format allows, before the first IDAT with data are left out:
///   stb allocates its data buffer at the first IDAT with data and would memcpy an empty one to a
///   null pointer. An empty IDAT holds none of the compressed stream, so no pixel changes.
/// The chunks (length, type, data, CRC) are walked as stb reads them, from IHDR to IEND; a file that
/// does not start with IHDR is left to stb, which rejects it. Returns the bytes for stb when empty
/// IDATs were left out, else an empty vector (then the file goes to stb as it is).
inline std::vector<unsigned char> checked_png(std::span<const unsigned char> b, const std::string& name) {
    if (b.size() < 16 || std::memcmp(b.data(), "\x89PNG\r\n\x1A\n", 8) != 0 || std::memcmp(b.data() + 12, "IHDR", 4) != 0)
        return {};
    std::vector<std::size_t> empty_idat;  // offsets of the 12-byte chunks to leave out
    bool data_seen = false;
    for (std::size_t p = 8; b.size() - p >= 8;) {  // a chunk's length and type are there
        const unsigned char* chunk = b.data() + p;
        const std::size_t length = std::size_t(chunk[0]) << 24 | std::size_t(chunk[1]) << 16 | std::size_t(chunk[2]) << 8 | chunk[3];
        const std::string type(reinterpret_cast<const char*>(chunk) + 4, 4);
        const std::size_t follow = b.size() - p - 8;  // for the data and the 4-byte CRC
        if (follow < 4 || follow - 4 < length) {  // (an empty IDAT cut inside its CRC reached stb too)
            std::string shown;  // the type as text, other bytes as '?'
            for (const char c : type) shown += (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ? c : '?';
            fail("decode_image: " + name + " is a truncated PNG: chunk '" + shown + "' at byte " + std::to_string(p) +
                 " declares " + std::to_string(length) + " bytes, " + std::to_string(follow) +
                 " follow its header (the data and a 4-byte CRC expected)");
        }
        if (type == "IDAT" && length == 0 && !data_seen) empty_idat.push_back(p);
        if (type == "IDAT" && length > 0) data_seen = true;
        if (type == "IEND") break;
        p += 12 + length;
    }
    if (empty_idat.empty()) return {};
    std::vector<unsigned char> out;
    out.reserve(b.size() - 12 * empty_idat.size());
    const unsigned char* from = b.data();
    for (const std::size_t p : empty_idat) {
        out.insert(out.end(), from, b.data() + p);
        from = b.data() + p + 12;
    }
    out.insert(out.end(), from, b.data() + b.size());
    return out;
}

inline decoded_pixels decode(std::span<const unsigned char> bytes, int channels, const std::string& name,
                         long long max_pixels) {
    if (bytes.size() > static_cast<std::size_t>(INT32_MAX)) fail("decode_image: " + name + " is larger than 2 GiB");
    if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '6')) return decode_pnm(bytes, name, max_pixels);
    const std::vector<unsigned char> png = checked_png(bytes, name);
    if (!png.empty()) bytes = png;  // the same image without its leading empty IDATs
    check_jpeg_huffman_tables(bytes, name);
    int declared_width = 0, declared_height = 0, declared_channels = 0;
    if (stbi_info_from_memory(bytes.data(), static_cast<int>(bytes.size()), &declared_width, &declared_height,
                              &declared_channels) &&
        static_cast<long long>(declared_width) * declared_height > max_pixels)
        fail("decode_image: " + name + " declares " + std::to_string(declared_width) + "x" +
             std::to_string(declared_height) + " pixels, more than the limit of " + std::to_string(max_pixels));
    decoded_pixels out;
    int file_channels = 0;
    out.data.reset(stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &out.width, &out.height,
                                         &file_channels, channels));
    out.channels = channels;
    if (!out.data)
        fail("decode_image: " + name + " is not a decodable PNG/JPEG/BMP/PGM/PPM image (" +
             std::string(stbi_failure_reason() ? stbi_failure_reason() : "unknown reason") + ")");
    // No reader may hand to_image an image without pixels: stb's PNM reader did for width 0 (found
    // by fuzzing); it is no longer compiled in, and this stays the guard for stb's other readers.
    if (out.width <= 0 || out.height <= 0)
        fail("decode_image: " + name + " declares an empty " + std::to_string(out.width) + "x" +
             std::to_string(out.height) + " image");
    return out;
}

template <class Pixel>
image<Pixel> to_image(const decoded_pixels& px) {
    image<Pixel> img(px.width, px.height);
    const image_view<Pixel> out = img.view();
    const auto width = static_cast<std::size_t>(px.width);
    const int want = static_cast<int>(sizeof(Pixel));
    for (int y = 0; y < px.height; ++y) {
        const unsigned char* src = px.data.get() + std::size_t(y) * width * static_cast<std::size_t>(px.channels);
        Pixel* row = out.row_ptr(y);
        if (px.channels == want) {
            std::memcpy(static_cast<void*>(row), src, width * sizeof(Pixel));
        } else if constexpr (std::is_same_v<Pixel, rgb8>) {  // grey to RGB: replicated, as stb converts
            for (std::size_t x = 0; x < width; ++x) row[x] = rgb8{src[x], src[x], src[x]};
        } else if (px.channels == 3) {  // RGB to grey with stb's weights (stbi__compute_y)
            for (std::size_t x = 0; x < width; ++x) {
                const unsigned char* p = src + 3 * x;
                row[x] = static_cast<gray8>((p[0] * 77 + p[1] * 150 + p[2] * 29) >> 8);
            }
        } else {
            fail("decode_image: cannot convert " + std::to_string(px.channels) + " channels to " + std::to_string(want));
        }
    }
    return img;
}

}  // namespace detail

/// Decodes an encoded image held in memory to 8-bit RGB. `name` appears in error messages; an
/// image that declares more than `max_pixels` pixels is rejected before it is decoded.
[[nodiscard]] inline image<rgb8> decode_rgb(std::span<const unsigned char> bytes, const std::string& name = "buffer",
                                            long long max_pixels = image_file_max_pixels) {
    return detail::to_image<rgb8>(detail::decode(bytes, 3, name, max_pixels));
}

/// Decodes an encoded image held in memory to 8-bit grey, with stb's grey weights for colour
/// images (see read_gray). Errors and `max_pixels` as decode_rgb.
[[nodiscard]] inline image<gray8> decode_gray(std::span<const unsigned char> bytes, const std::string& name = "buffer",
                                              long long max_pixels = image_file_max_pixels) {
    return detail::to_image<gray8>(detail::decode(bytes, 1, name, max_pixels));
}

/// Reads an image file as 8-bit RGB (grey files are replicated to three channels).
/// Throws vigil::error naming the file when it is missing, empty or not decodable.
[[nodiscard]] inline image<rgb8> read_rgb(const std::filesystem::path& path) {
    return decode_rgb(bytes_of(detail::read_image_bytes(path, "read_rgb")), in_quotes(path.string()));
}

/// Reads an image file as 8-bit grey with stb's own conversion for colour files,
/// (77 R + 150 G + 29 B) >> 8 — NOT OpenCV's: for cv::imread(IMREAD_GRAYSCALE)-compatible grey, read
/// RGB and convert with vigil::rgb_to_gray (vigil/core/color.hpp).
[[nodiscard]] inline image<gray8> read_gray(const std::filesystem::path& path) {
    return decode_gray(bytes_of(detail::read_image_bytes(path, "read_gray")), in_quotes(path.string()));
}

namespace detail {
template <class Pixel>
void write_png_pixels(const std::filesystem::path& path, image_view<const Pixel> view, int channels) {
    require_non_empty(view, "write_png");
    const int ok = stbi_write_png(path.string().c_str(), view.width(), view.height(), channels, view.data(),
                                  static_cast<int>(view.stride() * static_cast<std::ptrdiff_t>(sizeof(Pixel))));
    if (!ok) fail("write_png: cannot write '" + path.string() + "'");
}
}  // namespace detail

/// Writes an RGB image as PNG. Throws vigil::error when the file cannot be written.
inline void write_png(const std::filesystem::path& path, image_view<const rgb8> view) {
    detail::write_png_pixels(path, view, 3);
}
/// Writes a grey image as PNG.
inline void write_png(const std::filesystem::path& path, image_view<const gray8> view) {
    detail::write_png_pixels(path, view, 1);
}

}  // namespace vigil::inline VIGIL_ABI
