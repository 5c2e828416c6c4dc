// Reading a whole file, for the loaders of every layer (cascades, FLL, .pts, PFM, images): one
// place that tells a missing file from a directory from a read error, in one message style.
#pragma once

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <string_view>

#include <sys/stat.h>  // stat (POSIX, and MSVC's CRT)

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"

namespace vigil::inline VIGIL_ABI {

/// The whole content of `path` (bytes, in a std::string: text parsers take it as it is, binary
/// readers through bytes_of). Throws vigil::error "who: cannot open 'path': no such file" (or
/// "not a regular file"), "who: cannot open 'path'" or "who: cannot read 'path'".
/// The path is a narrow string, as the loaders take it; C stdio and stat, not <filesystem> and
/// <fstream>, which would cost every translation unit that includes a loader ~0.5 s to parse.
[[nodiscard]] inline std::string read_file(const std::string& path, std::string_view who) {
    const auto failed = [&](std::string_view what, std::string_view why = {}) {
        std::string m(who);
        m += ": ";
        m += what;
        m += ' ';
        m += in_quotes(path);
        if (!why.empty()) {
            m += ": ";
            m += why;
        }
        fail(m);
    };
    struct stat status {};
    if (stat(path.c_str(), &status) != 0) failed("cannot open", "no such file");
    if ((status.st_mode & S_IFMT) != S_IFREG) failed("cannot open", "not a regular file");
    std::FILE* in = std::fopen(path.c_str(), "rb");
    if (!in) failed("cannot open");
    std::string bytes;
    bytes.reserve(static_cast<std::size_t>(status.st_size));
    char buffer[4096];
    std::size_t got = 0;
    while ((got = std::fread(buffer, 1, sizeof buffer, in)) > 0) bytes.append(buffer, got);
    const bool bad = std::ferror(in) != 0;
    std::fclose(in);
    if (bad) failed("cannot read");
    return bytes;
}

/// The bytes of a string (e.g. read_file's result) as unsigned bytes, for the binary readers.
[[nodiscard]] inline std::span<const std::uint8_t> bytes_of(std::string_view s) noexcept {
    return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

}  // namespace vigil::inline VIGIL_ABI
