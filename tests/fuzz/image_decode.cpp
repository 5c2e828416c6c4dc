// Fuzz target: image decoding (stb_image behind vigil/io/image_file.hpp), with the size guard.
#include <span>
#include <vigil/io/image_file.hpp>

#include "fuzz_target.hpp"

// Four megapixels at most: larger declared sizes are valid images that only cost time (the
// size guard itself is what the limit exercises).
constexpr long long fuzz_max_pixels = 1LL << 22;

VIGIL_FUZZ_TARGET({
    const std::span<const unsigned char> bytes(data, size);
    const auto img = vigil::decode_rgb(bytes, "fuzz input", fuzz_max_pixels);
    if (img.width() <= 0 || img.height() <= 0 || static_cast<long long>(img.width()) * img.height() > fuzz_max_pixels)
        __builtin_trap();
    const auto grey = vigil::decode_gray(bytes, "fuzz input", fuzz_max_pixels);  // the other channel count
    if (grey.width() != img.width() || grey.height() != img.height()) __builtin_trap();
})
