// Fuzz target: image decoding behind vigil/io/image_file.hpp - vigil's own PGM/PPM reader, stb_image
// for PNG, JPEG and BMP behind our PNG and JPEG guards - with the size guard, to RGB and to grey;
// the try_ and throwing forms must agree.
#include <span>
#include <vigil/io/image_file.hpp>

#include "fuzz_target.hpp"

// 2^18 pixels (512x512) at most. Every decoder path is reachable in small images, while larger
// declared sizes only cost time: at four megapixels the fuzzer drifted to 3 KB JPEGs declaring
// 1920x1080, 7 s each under the sanitizers, and managed 11-19 executions a second. The size guard
// itself is what the limit exercises.
constexpr long long fuzz_max_pixels = 1LL << 18;

VIGIL_FUZZ_TARGET({
    const std::span<const unsigned char> bytes(data, size);
    const auto img = vigil_fuzz::agree(vigil::try_decode_rgb(bytes, "fuzz input", fuzz_max_pixels),
                                       [&] { return vigil::decode_rgb(bytes, "fuzz input", fuzz_max_pixels); });
    const auto grey = vigil::try_decode_gray(bytes, "fuzz input", fuzz_max_pixels);  // the other channel count
    if (img.has_value() != grey.has_value()) __builtin_trap();
    if (!img) return 0;
    if (img->width() <= 0 || img->height() <= 0 || static_cast<long long>(img->width()) * img->height() > fuzz_max_pixels)
        __builtin_trap();
    if (grey->width() != img->width() || grey->height() != img->height()) __builtin_trap();
})
