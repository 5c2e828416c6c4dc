// core/file.hpp: try_read_file returns the errors read_file throws, with the same messages, and
// the bytes exactly as written (binary, longer than any read buffer, empty).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vigil/core/file.hpp>

#include "error_forms.hpp"

using vigil_test::check_same_error;

namespace {
std::filesystem::path write_temp(const std::string& name, const std::string& bytes) {
    const auto path = std::filesystem::temp_directory_path() / name;
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    return path;
}
}  // namespace

TEST_CASE("core file: try_read_file and read_file report a missing file and a folder alike") {
    check_same_error([] { return vigil::try_read_file("/nonexistent/x.bin", "reader"); },
                     [] { return vigil::read_file("/nonexistent/x.bin", "reader"); },
                     "reader: cannot open '/nonexistent/x.bin': no such file");
    const auto folder = std::filesystem::temp_directory_path();
    check_same_error([&] { return vigil::try_read_file(folder, "reader"); }, [&] { return vigil::read_file(folder, "reader"); },
                     "reader: cannot open " + vigil::in_quotes(folder.string()) + ": not a regular file");
}

TEST_CASE("core file: try_read_file gives the bytes written, as read_file does") {
    const std::string bytes("line\r\n\0\xff end", 12);  // a NUL, a CR and a high byte survive
    const auto path = write_temp("vigil_test_core_file.bin", bytes);
    const auto tried = vigil::try_read_file(path, "reader");
    REQUIRE(tried.has_value());
    CHECK(*tried == bytes);
    CHECK(vigil::read_file(path, "reader") == bytes);
    std::filesystem::remove(path);
}

TEST_CASE("core file: every byte value over 200 kB, and an empty file") {
    std::string bytes;
    for (int i = 0; i < 200000; ++i) bytes += static_cast<char>((i * 7 + i / 256) & 0xff);
    const auto path = write_temp("vigil_test_core_file_long.bin", bytes);
    CHECK(vigil::read_file(path, "test") == bytes);
    const auto empty = write_temp("vigil_test_core_file_empty.bin", "");
    CHECK(vigil::read_file(empty, "test").empty());
    std::filesystem::remove(path);
    std::filesystem::remove(empty);
}
