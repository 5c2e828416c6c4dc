// cascade_to_vgc: converts a cascade (OpenCV XML in either format, or .vgc) into the compact vigil
// cascade format of vigil/haar/binary.hpp, for programs that load cascades without an XML parser
// (vigil::load_cascade_binary). The result decodes to a cascade == the input, so it detects
// exactly what the XML detects.
//
//   cascade_to_vgc <cascade.xml> <output.vgc>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vigil/haar/binary.hpp>
#include <vigil/haar/load.hpp>

int main(int argc, char** argv) {
    if (argc != 3) {
        std::cerr << "usage: cascade_to_vgc <cascade.xml> <output.vgc>\n";
        return 2;
    }
    try {
        const vigil::cascade c = vigil::load_cascade(argv[1]);
        vigil::save_cascade(c, argv[2]);
        if (!(vigil::load_cascade_binary(argv[2]) == c)) {
            std::cerr << "cascade_to_vgc: " << argv[2] << " does not read back as the cascade written\n";
            return 1;
        }
        std::printf("%s: %zu stages, %zu trees, %d features, %ju bytes -> %s: %ju bytes\n", argv[1], c.stages.size(),
                    c.trees.size(), c.feature_count(), static_cast<std::uintmax_t>(std::filesystem::file_size(argv[1])),
                    argv[2], static_cast<std::uintmax_t>(std::filesystem::file_size(argv[2])));
    } catch (const vigil::error& e) {
        std::cerr << "cascade_to_vgc: " << e.what() << "\n";
        return 1;
    } catch (const std::filesystem::filesystem_error& e) {
        std::cerr << "cascade_to_vgc: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
