// Reading a whole file, for the loaders of every layer (cascades, FLL, .pts, PFM, images): one
// place that tells a missing file from a directory from a read error, in one message style.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <span>
#include <string>
#include <string_view>
#include <system_error>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"

namespace vigil::inline VIGIL_ABI {

/// The whole content of `path` (bytes, in a std::string: text parsers take it as it is, binary
/// readers through bytes_of), or the error "who: cannot open 'path': no such file" (or "not a
/// regular file"), "who: cannot open 'path'" or "who: cannot read 'path'". A missing or unreadable
/// file is bad data (the path comes from outside): returned, never failed.
[[nodiscard]] inline result<std::string> try_read_file(const std::filesystem::path& path, std::string_view who) {
    const auto failure = [&](std::string_view what, std::string_view why = {}) {
        std::string m(who);
        m += ": ";
        m += what;
        m += ' ';
        m += in_quotes(path.string());
        if (!why.empty()) {
            m += ": ";
            m += why;
        }
        return error(m);
    };
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(status)) return failure("cannot open", "no such file");
    if (!std::filesystem::is_regular_file(status)) return failure("cannot open", "not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) return failure("cannot open");
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) return failure("cannot read");
    return bytes;
}

/// try_read_file(path, who).value(): the content, or fails (throws vigil::error) with its message.
[[nodiscard]] inline std::string read_file(const std::filesystem::path& path, std::string_view who) {
    return try_read_file(path, who).value();
}

/// The bytes of a string (e.g. read_file's result) as unsigned bytes, for the binary readers.
[[nodiscard]] inline std::span<const std::uint8_t> bytes_of(std::string_view s) noexcept {
    return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

}  // namespace vigil::inline VIGIL_ABI
