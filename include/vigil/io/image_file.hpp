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
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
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

inline result<std::string> read_image_bytes(const std::filesystem::path& path, const char* what) {
    auto bytes = try_read_file(path, what);
    if (bytes && bytes->empty()) return error(std::string(what) + ": " + in_quotes(path.string()) + " is empty");
    return bytes;
}

/// Decoded 8-bit pixels, interleaved: from stb (freed by stb) or from the PNM reader (std::free).
struct decoded_pixels {
    std::unique_ptr<unsigned char, void (*)(void*)> data{nullptr, stbi_image_free};
    int width = 0, height = 0;
    int channels = 0;  // of `data`: what stb was asked for, or the PNM's own (1 or 3)
};

inline result<decoded_pixels> decode(std::span<const unsigned char> bytes, int channels, const std::string& name,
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
inline result<decoded_pixels> decode_pnm(std::span<const unsigned char> bytes, const std::string& name, long long max_pixels) {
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
                return error("decode_image: " + name + " has a PNM header number above 2^24 (width, height or maximum value)");
        }
    }
    const auto [width, height, maxval] = field;
    if (width * height > max_pixels)
        return error("decode_image: " + name + " declares " + std::to_string(width) + "x" + std::to_string(height) +
                     " pixels, more than the limit of " + std::to_string(max_pixels));
    if (width <= 0 || height <= 0)
        return error("decode_image: " + name + " declares an empty " + std::to_string(width) + "x" + std::to_string(height) + " image");
    if (maxval <= 0 || maxval > 65535)
        return error("decode_image: " + name + " has a PNM maximum value of " + std::to_string(maxval) + ", expected 1 to 65535");
    decoded_pixels out;
    out.width = static_cast<int>(width);
    out.height = static_cast<int>(height);
    out.channels = bytes[1] == '6' ? 3 : 1;
    const std::size_t sample = maxval > 255 ? 2 : 1;
    const auto count = static_cast<std::size_t>(width * height * out.channels);  // < 2^27 * 3
    const std::size_t data = i + 1;
    const long long have = static_cast<long long>(bytes.size()) - static_cast<long long>(data);
    if (have < static_cast<long long>(count * sample))
        return error("decode_image: " + name + " is a truncated PNM: " + std::to_string(std::max(have, 0LL)) +
                     " bytes of pixel data, " + std::to_string(count * sample) + " expected");
    out.data = {static_cast<unsigned char*>(std::malloc(count)), std::free};
    if (!out.data) return error("decode_image: " + name + ": out of memory");
    for (std::size_t k = 0; k < count; ++k) out.data.get()[k] = bytes[data + sample * k];  // the high byte
    return out;
}

/// stb_image (Debian's 2022 copy) builds a JPEG Huffman table from the 16 code counts of a DHT
/// segment without checking that they sum to at most 256: more codes write past its 257-entry
/// size table (found by fuzzing). We walk the JPEG's markers the way stb reads them - padding
/// bytes skipped between segments, the entropy-coded data after each SOS skipped up to the next
/// marker (FF 00 stuffing and RSTn are data) - and reject any table with more than 256 codes.
/// Every table stb could read is checked; a file where one of them is corrupt is corrupt anyway.
inline result<void> check_jpeg_huffman_tables(std::span<const unsigned char> b, const std::string& name) {
    const std::size_t size = b.size();
    // SOI as stb finds it: FF, any number of FF fill bytes, D8 (found by fuzzing: FF FF D8).
    std::size_t i = 0;
    if (size < 2 || b[0] != 0xFF) return {};
    while (i < size && b[i] == 0xFF) ++i;
    if (i >= size || b[i] != 0xD8) return {};
    ++i;
    const auto at = [&](std::size_t k) -> unsigned { return k < size ? b[k] : 0u; };  // stb reads 0 past the end
    while (i < size) {
        if (b[i] != 0xFF) {  // padding between segments
            ++i;
            continue;
        }
        while (i < size && b[i] == 0xFF) ++i;  // fill bytes
        if (i >= size) return {};
        const unsigned marker = b[i++];
        if (marker == 0xD9) return {};                                                     // EOI
        if (marker == 0x00 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) continue;  // no length
        const std::size_t length = at(i) << 8 | at(i + 1);
        if (marker == 0xC4) {  // DHT: tables one after another, as stb's loop reads them
            long long left = static_cast<long long>(length) - 2;
            std::size_t p = i + 2;
            while (left > 0 && p < size) {
                unsigned codes = 0;
                for (std::size_t k = 1; k <= 16; ++k) codes += at(p + k);
                if (codes > 256)
                    return error("decode_image: " + name + " has a JPEG Huffman table of " + std::to_string(codes) +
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
                if (j >= size) return {};
                if (b[j] == 0x00 || (b[j] >= 0xD0 && b[j] <= 0xD7)) {  // stuffed 0xFF or a restart marker
                    i = j + 1;
                    continue;
                }
                i = j - 1;  // the FF before the marker: the outer loop reads it
                break;
            }
        }
    }
    return {};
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
/// IDATs were left out, else an empty vector (then the file goes to stb as it is), or the error.
inline result<std::vector<unsigned char>> checked_png(std::span<const unsigned char> b, const std::string& name) {
    if (b.size() < 16 || std::memcmp(b.data(), "\x89PNG\r\n\x1A\n", 8) != 0 || std::memcmp(b.data() + 12, "IHDR", 4) != 0)
        return std::vector<unsigned char>{};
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
            return error("decode_image: " + name + " is a truncated PNG: chunk '" + shown + "' at byte " + std::to_string(p) +
                         " declares " + std::to_string(length) + " bytes, " + std::to_string(follow) +
                         " follow its header (the data and a 4-byte CRC expected)");
        }
        if (type == "IDAT" && length == 0 && !data_seen) empty_idat.push_back(p);
        if (type == "IDAT" && length > 0) data_seen = true;
        if (type == "IEND") break;
        p += 12 + length;
    }
    if (empty_idat.empty()) return std::vector<unsigned char>{};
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

inline result<decoded_pixels> decode(std::span<const unsigned char> bytes, int channels, const std::string& name,
                                     long long max_pixels) {
    if (bytes.size() > static_cast<std::size_t>(INT32_MAX)) return error("decode_image: " + name + " is larger than 2 GiB");
    if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '6')) return decode_pnm(bytes, name, max_pixels);
    const auto png = checked_png(bytes, name);
    if (!png) return png.error();
    if (!png->empty()) bytes = *png;  // the same image without its leading empty IDATs
    if (auto tables = check_jpeg_huffman_tables(bytes, name); !tables) return tables.error();
    int declared_width = 0, declared_height = 0, declared_channels = 0;
    if (stbi_info_from_memory(bytes.data(), static_cast<int>(bytes.size()), &declared_width, &declared_height,
                              &declared_channels) &&
        static_cast<long long>(declared_width) * declared_height > max_pixels)
        return error("decode_image: " + name + " declares " + std::to_string(declared_width) + "x" +
                     std::to_string(declared_height) + " pixels, more than the limit of " + std::to_string(max_pixels));
    decoded_pixels out;
    int file_channels = 0;
    out.data.reset(stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &out.width, &out.height,
                                         &file_channels, channels));
    out.channels = channels;
    if (!out.data)
        return error("decode_image: " + name + " is not a decodable PNG/JPEG/BMP/PGM/PPM image (" +
                     std::string(stbi_failure_reason() ? stbi_failure_reason() : "unknown reason") + ")");
    // No reader may hand to_image an image without pixels: stb's PNM reader did for width 0 (found
    // by fuzzing); it is no longer compiled in, and this stays the guard for stb's other readers.
    if (out.width <= 0 || out.height <= 0)
        return error("decode_image: " + name + " declares an empty " + std::to_string(out.width) + "x" +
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
        } else {  // decode_gray_pixels converts colour itself; nothing else reaches here
            fail("decode_image: cannot convert " + std::to_string(px.channels) + " channels to " + std::to_string(want));
        }
    }
    return img;
}

// cv::imread(IMREAD_GRAYSCALE) of a colour file (OpenCV 4.6) does not call cvtColor: each codec
// converts in its own way, and these are the ways, reproduced value for value.

/// PPM and BMP: imgcodecs' icvCvt_BGR2Gray_8u_C3C1R (utils.cpp), 14-bit weights rounded:
/// (4899 R + 9617 G + 1868 B + 2^13) >> 14. NOT cvtColor's (9798 R + 19235 G + 3735 B + 2^14) >> 15
/// (vigil::to_gray), which differs from it by one grey level on about half the pixels.
inline constexpr int imgcodecs_gray_shift = 14;
inline constexpr int imgcodecs_gray_r = 4899, imgcodecs_gray_g = 9617, imgcodecs_gray_b = 1868;
constexpr unsigned char imgcodecs_gray(unsigned r, unsigned g, unsigned b) noexcept {
    return static_cast<unsigned char>((r * imgcodecs_gray_r + g * imgcodecs_gray_g + b * imgcodecs_gray_b +
                                       (1u << (imgcodecs_gray_shift - 1))) >> imgcodecs_gray_shift);
}

/// PNG: OpenCV asks libpng for png_set_rgb_to_gray(png, 1, 0.299, 0.587); libpng 1.6 (pngrtran.c)
/// turns the weights into 15-bit ones without rounding, 29900 * 32768 / 100000 = 9797 and
/// 58700 * 32768 / 100000 = 19234, blue the rest, 3737; pixels with R = G = B stay as they are.
/// Without gamma information (no gAMA or sRGB chunk, or a gamma within 5 % of 1) the sum is
/// truncated: (9797 R + 19234 G + 3737 B) >> 15; 16-bit samples: rounded, (... + 2^14) >> 15 on
/// the 16-bit values, then the high byte (png_set_strip_16). With a significant file gamma g
/// libpng converts in linear light through its 8-bit tables: grey = from_1[(9797 to_1[R] +
/// 19234 to_1[G] + 3737 to_1[B] + 2^14) >> 15], to_1[v] = round(255 (v/255)^(1/g)),
/// from_1[v] = round(255 (v/255)^g), the exponents in libpng's 1e-5 fixed point.
inline constexpr unsigned libpng_gray_r = 9797, libpng_gray_g = 19234, libpng_gray_b = 32768 - 9797 - 19234;

/// What decides the grey of a PNG: colour or not, 16-bit samples, and the file gamma (libpng's
/// fixed point, 100000 = 1; 0 when there is none: no gAMA chunk, an out-of-range one, or sRGB's 45455).
struct png_gray_info {
    bool colour = false;
    bool sixteen_bit = false;
    long gamma = 0;
};
inline png_gray_info png_gray_conversion(std::span<const unsigned char> b) {
    png_gray_info info;
    if (b.size() < 33 || std::memcmp(b.data(), "\x89PNG\r\n\x1A\n", 8) != 0 || std::memcmp(b.data() + 12, "IHDR", 4) != 0)
        return info;
    info.sixteen_bit = b[24] == 16;
    info.colour = (b[25] & 2) != 0;  // colour types 2 (RGB), 3 (palette), 6 (RGBA)
    bool srgb = false;
    for (std::size_t p = 8; b.size() - p >= 12;) {  // the chunks before the image data (checked_png walked them)
        const unsigned char* chunk = b.data() + p;
        const std::size_t length = std::size_t(chunk[0]) << 24 | std::size_t(chunk[1]) << 16 | std::size_t(chunk[2]) << 8 | chunk[3];
        if (std::memcmp(chunk + 4, "IDAT", 4) == 0 || b.size() - p - 12 < length) break;
        if (std::memcmp(chunk + 4, "sRGB", 4) == 0 && length == 1) srgb = true;
        if (std::memcmp(chunk + 4, "gAMA", 4) == 0 && length == 4 && info.gamma == 0) {
            const long g = long(chunk[8]) << 24 | long(chunk[9]) << 16 | long(chunk[10]) << 8 | long(chunk[11]);
            if (g >= 16 && g <= 625000000) info.gamma = g;  // libpng ignores others (png_colorspace_check_gamma)
        }
        p += 12 + length;
    }
    if (srgb) info.gamma = 45455;  // PNG_GAMMA_sRGB_INVERSE: an sRGB chunk sets the gamma
    return info;
}

/// libpng's png_reciprocal and png_gamma_significant (1e-5 fixed point).
inline long libpng_reciprocal(long a) { return static_cast<long>(std::floor(1e10 / static_cast<double>(a) + .5)); }
constexpr bool libpng_gamma_significant(long g) noexcept { return g < 95000 || g > 105000; }
/// libpng's png_build_8bit_table: round(255 (v/255)^(gamma 1e-5)), 0 and 255 kept.
inline void libpng_gamma_table(unsigned char (&table)[256], long gamma) {
    for (int v = 0; v < 256; ++v)
        table[v] = !libpng_gamma_significant(gamma) || v == 0 || v == 255
                       ? static_cast<unsigned char>(v)
                       : static_cast<unsigned char>(std::floor(255 * std::pow(v / 255., static_cast<double>(gamma) * .00001) + .5));
}

/// Decodes to 8-bit grey as cv::imread(IMREAD_GRAYSCALE) converts colour: libpng's weights for
/// PNG, imgcodecs' for PPM and BMP, the decoder's own luma (stb's Y) for JPEG, grey files as
/// they are.
inline result<decoded_pixels> decode_gray_pixels(std::span<const unsigned char> bytes, const std::string& name,
                                                 long long max_pixels) {
    const bool pnm = bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '6');
    const bool bmp = bytes.size() >= 2 && bytes[0] == 'B' && bytes[1] == 'M';
    const png_gray_info png = pnm || bmp ? png_gray_info{} : png_gray_conversion(bytes);
    if (!pnm && !bmp && !png.colour) return decode(bytes, 1, name, max_pixels);  // grey PNG, JPEG (Y)
    decoded_pixels out;
    if (png.colour && png.sixteen_bit && !libpng_gamma_significant(png.gamma ? png.gamma : 100000)) {
        // 16-bit colour without gamma: libpng converts the 16-bit samples, then keeps the high byte.
        auto px = decode(bytes, 3, name, max_pixels);  // validates the file and the size
        if (!px) return px.error();
        const auto checked = checked_png(bytes, name);  // the bytes stb read (empty IDATs left out)
        const std::span<const unsigned char> b = checked && !checked->empty() ? std::span<const unsigned char>(*checked) : bytes;
        int w = 0, h = 0, c = 0;
        const std::unique_ptr<stbi_us, void (*)(void*)> wide(
            stbi_load_16_from_memory(b.data(), static_cast<int>(b.size()), &w, &h, &c, 3), stbi_image_free);
        if (!wide || w != px->width || h != px->height) return error("decode_image: " + name + " is not a decodable PNG");
        for (std::size_t i = 0, n = std::size_t(w) * std::size_t(h); i < n; ++i) {
            const unsigned r = wide.get()[3 * i], g = wide.get()[3 * i + 1], bl = wide.get()[3 * i + 2];
            const unsigned grey = r == g && r == bl ? r : (libpng_gray_r * r + libpng_gray_g * g + libpng_gray_b * bl + 16384) >> 15;
            px->data.get()[i] = static_cast<unsigned char>(grey >> 8);
        }
        px->channels = 1;
        return px;
    }
    auto px = decode(bytes, 3, name, max_pixels);
    if (!px) return px.error();
    if (px->channels == 1) return px;  // a P5
    unsigned char* p = px->data.get();
    const std::size_t n = std::size_t(px->width) * std::size_t(px->height);
    if (!png.colour) {  // PPM, BMP
        for (std::size_t i = 0; i < n; ++i) p[i] = imgcodecs_gray(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
    } else if (!libpng_gamma_significant(png.gamma ? png.gamma : 100000)) {
        for (std::size_t i = 0; i < n; ++i) {
            const unsigned r = p[3 * i], g = p[3 * i + 1], b = p[3 * i + 2];
            p[i] = r == g && r == b ? static_cast<unsigned char>(r)
                                    : static_cast<unsigned char>((libpng_gray_r * r + libpng_gray_g * g + libpng_gray_b * b) >> 15);
        }
    } else {  // png_build_gamma_table: to_1 with 1 / file gamma, from_1 with 1 / screen gamma = file gamma
        unsigned char to_1[256], from_1[256];
        const long screen = libpng_reciprocal(png.gamma);
        libpng_gamma_table(to_1, libpng_reciprocal(png.gamma));
        libpng_gamma_table(from_1, libpng_reciprocal(screen));
        for (std::size_t i = 0; i < n; ++i) {
            const unsigned r = p[3 * i], g = p[3 * i + 1], b = p[3 * i + 2];
            p[i] = r == g && r == b ? static_cast<unsigned char>(r)
                                    : from_1[(libpng_gray_r * to_1[r] + libpng_gray_g * to_1[g] + libpng_gray_b * to_1[b] + 16384) >> 15];
        }
    }
    px->channels = 1;
    return px;
}

}  // namespace detail

/// Decodes an encoded image held in memory to 8-bit RGB. `name` appears in error messages; an
/// image that declares more than `max_pixels` pixels is rejected before it is decoded. The image,
/// or the error "decode_image: <name> ...".
[[nodiscard]] inline result<image<rgb8>> try_decode_rgb(std::span<const unsigned char> bytes, const std::string& name = "buffer",
                                                        long long max_pixels = image_file_max_pixels) {
    auto px = detail::decode(bytes, 3, name, max_pixels);
    if (!px) return px.error();
    return detail::to_image<rgb8>(*px);
}

/// try_decode_rgb's image; fails with its error.
[[nodiscard]] inline image<rgb8> decode_rgb(std::span<const unsigned char> bytes, const std::string& name = "buffer",
                                            long long max_pixels = image_file_max_pixels) {
    return try_decode_rgb(bytes, name, max_pixels).value();
}

/// Decodes an encoded image held in memory to 8-bit grey, colour converted as
/// cv::imread(IMREAD_GRAYSCALE) converts it (see read_gray). Errors and `max_pixels` as try_decode_rgb.
[[nodiscard]] inline result<image<gray8>> try_decode_gray(std::span<const unsigned char> bytes, const std::string& name = "buffer",
                                                          long long max_pixels = image_file_max_pixels) {
    auto px = detail::decode_gray_pixels(bytes, name, max_pixels);
    if (!px) return px.error();
    return detail::to_image<gray8>(*px);
}

/// try_decode_gray's image; fails with its error.
[[nodiscard]] inline image<gray8> decode_gray(std::span<const unsigned char> bytes, const std::string& name = "buffer",
                                              long long max_pixels = image_file_max_pixels) {
    return try_decode_gray(bytes, name, max_pixels).value();
}

/// Reads an image file as 8-bit RGB (grey files are replicated to three channels): the image, or
/// the error naming the file when it is missing, empty or not decodable.
[[nodiscard]] inline result<image<rgb8>> try_read_rgb(const std::filesystem::path& path) {
    auto bytes = detail::read_image_bytes(path, "read_rgb");
    if (!bytes) return bytes.error();
    return try_decode_rgb(bytes_of(*bytes), in_quotes(path.string()));
}

/// try_read_rgb's image; fails with its error.
[[nodiscard]] inline image<rgb8> read_rgb(const std::filesystem::path& path) { return try_read_rgb(path).value(); }

/// Reads an image file as 8-bit grey, colour files converted as cv::imread(path, IMREAD_GRAYSCALE)
/// of OpenCV 4.6 converts them, which is NOT cv::cvtColor(RGB2GRAY) (vigil::to_gray):
/// - PNG (libpng's conversion, see detail::libpng_gray_r): (9797 R + 19234 G + 3737 B) >> 15, or in
///   linear light when the file has a gAMA or sRGB chunk; identical to cv::imread, except a PNG
///   whose iCCP profile libpng recognises as sRGB (it then converts in linear light; vigil does not
///   check ICC profiles) and 16-bit colour PNGs with a gamma;
/// - PPM and BMP: (4899 R + 9617 G + 1868 B + 2^13) >> 14, identical;
/// - JPEG: the decoder's luma channel Y, as libjpeg gives it (JCS_GRAYSCALE); stb's IDCT differs
///   from libjpeg-turbo's by one grey level on a fraction of the pixels (docs/core-color.md);
/// - grey files: their pixels.
/// For cvtColor's grey of a file, read_rgb and convert with vigil::to_gray (vigil/core/color.hpp).
/// Errors as try_read_rgb.
[[nodiscard]] inline result<image<gray8>> try_read_gray(const std::filesystem::path& path) {
    auto bytes = detail::read_image_bytes(path, "read_gray");
    if (!bytes) return bytes.error();
    return try_decode_gray(bytes_of(*bytes), in_quotes(path.string()));
}

/// try_read_gray's image; fails with its error.
[[nodiscard]] inline image<gray8> read_gray(const std::filesystem::path& path) { return try_read_gray(path).value(); }

namespace detail {
template <class Pixel>
result<void> write_png_pixels(const std::filesystem::path& path, image_view<const Pixel> view, int channels) {
    require_non_empty(view, "write_png");
    if (view.stride_bytes() > std::numeric_limits<int>::max())
        return error("write_png: a row stride of " + std::to_string(view.stride_bytes()) + " bytes is more than stb's int holds");
    const int ok = stbi_write_png(path.string().c_str(), view.width(), view.height(), channels, view.data(),
                                  static_cast<int>(view.stride_bytes()));
    if (!ok) return error("write_png: cannot write '" + path.string() + "'");
    return {};
}
}  // namespace detail

/// Writes an RGB image as PNG, or gives the error "write_png: cannot write 'path'". An empty view
/// is a broken precondition (fail).
inline result<void> try_write_png(const std::filesystem::path& path, image_view<const rgb8> view) {
    return detail::write_png_pixels(path, view, 3);
}
/// Writes a grey image as PNG; as the RGB overload.
inline result<void> try_write_png(const std::filesystem::path& path, image_view<const gray8> view) {
    return detail::write_png_pixels(path, view, 1);
}
/// try_write_png; fails with its error.
inline void write_png(const std::filesystem::path& path, image_view<const rgb8> view) { try_write_png(path, view).value(); }
inline void write_png(const std::filesystem::path& path, image_view<const gray8> view) { try_write_png(path, view).value(); }

}  // namespace vigil::inline VIGIL_ABI
