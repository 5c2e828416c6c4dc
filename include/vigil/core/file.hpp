// Reading a whole file, for the loaders of every layer (cascades, FLL, .pts, PFM, images): one
// place that tells a missing file from a directory from a read error, in one message style.
#pragma once

#include <cstdint>
#include <cstdio>  // not <fstream>: its streams and locales cost every loader's includer ~0.3 s
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <system_error>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"

namespace vigil::inline VIGIL_ABI {

/// The whole content of `path` (bytes, in a std::string: text parsers take it as it is, binary
/// readers through bytes_of). Throws vigil::error "who: cannot open 'path': no such file" (or
/// "not a regular file"), "who: cannot open 'path'" or "who: cannot read 'path'".
[[nodiscard]] inline std::string read_file(const std::filesystem::path& path, std::string_view who) {
    const auto failed = [&](std::string_view what, std::string_view why = {}) {
        std::string m(who);
        m += ": ";
        m += what;
        m += ' ';
        m += in_quotes(path.string());
        if (!why.empty()) {
            m += ": ";
            m += why;
        }
        fail(m);
    };
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(status)) failed("cannot open", "no such file");
    if (!std::filesystem::is_regular_file(status)) failed("cannot open", "not a regular file");
#ifdef _WIN32
    std::FILE* in = _wfopen(path.c_str(), L"rb");
#else
    std::FILE* in = std::fopen(path.c_str(), "rb");
#endif
    if (!in) failed("cannot open");
    std::string bytes;
    char buffer[65536];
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
