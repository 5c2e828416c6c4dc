// Tests of vigil/core/file.hpp: read_file gives back exactly the bytes written (binary, across
// its read buffer, empty), and names the problem for a missing file or a directory.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vigil/core/file.hpp>

using Catch::Matchers::Contains;

namespace {
std::filesystem::path write_temp(const std::string& name, const std::string& bytes) {
    const auto path = std::filesystem::temp_directory_path() / name;
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    return path;
}
}  // namespace

TEST_CASE("read_file: the bytes written, unchanged") {
    std::string bytes;
    for (int i = 0; i < 200000; ++i) bytes += static_cast<char>((i * 7 + i / 256) & 0xff);  // every byte value, "\r\n" and NULs
    const auto path = write_temp("vigil_test_read_file.bin", bytes);
    CHECK(vigil::read_file(path.string(), "test") == bytes);
    const auto empty = write_temp("vigil_test_read_file_empty.bin", "");
    CHECK(vigil::read_file(empty.string(), "test").empty());
    std::filesystem::remove(path);
    std::filesystem::remove(empty);
}

TEST_CASE("read_file: a missing file and a directory are named") {
    CHECK_THROWS_WITH(vigil::read_file("/nonexistent/vigil.bin", "loader"),
                      Contains("loader: cannot open '/nonexistent/vigil.bin': no such file"));
    CHECK_THROWS_WITH(vigil::read_file(std::filesystem::temp_directory_path().string(), "loader"),
                      Contains("not a regular file"));
}
