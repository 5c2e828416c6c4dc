// Must not compile: an rgb8 view whose rows are 4 bytes apart (a pixel and a third) in a constant
// expression; constant expressions cannot address bytes (core/image_view.hpp). At run time it works.
// expect-error: whole number of pixels
#include <array>
#include <vigil/core/image_view.hpp>
#include <vigil/core/pixel.hpp>

constexpr std::array<vigil::rgb8, 4> pixels{};

int main() {
    constexpr vigil::image_view<const vigil::rgb8> view(pixels.data(), 1, 2, vigil::byte_stride(4));
    return view.width();
}
