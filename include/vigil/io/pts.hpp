// vigil/io/pts.hpp — landmark files in the iBUG / menpo ".pts" format (68-point face landmarks):
//
//   version: 1
//   n_points: 68
//   {
//   x y          (one point a line, image coordinates, origin at the top-left pixel)
//   ...
//   }
//
// The reader is strict: every deviation is a vigil::error naming the file, the line and what was
// expected. Coordinates are kept exactly as written (the iBUG files use a 1-based pixel origin;
// vigil does not shift them: subtract 1 yourself when the data set says so).
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "vigil/core/error.hpp"
#include "vigil/core/file.hpp"
#include "vigil/core/geometry.hpp"

namespace vigil::inline VIGIL_ABI {

namespace detail {

class pts_lines {
public:
    pts_lines(std::string_view text, std::string name) : text_(text), name_(std::move(name)) {}
    /// The next line with surrounding blanks removed; false at the end of the text.
    bool next(std::string_view& line) {
        if (pos_ >= text_.size()) return false;
        const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
        line = trim(text_.substr(pos_, end - pos_));
        pos_ = end + 1;
        ++number_;
        return true;
    }
    [[noreturn]] void error(const std::string& what) const {
        fail("read_pts: " + name_ + " line " + std::to_string(number_) + ": " + what);
    }
    static std::string_view trim(std::string_view s) {
        while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
        while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
        return s;
    }

private:
    std::string_view text_;
    std::string name_;
    std::size_t pos_ = 0;
    int number_ = 0;
};

inline bool parse_number(std::string_view& s, double& out) {
    s = pts_lines::trim(s);
    const char* first = s.data();
    const char* last = s.data() + s.size();
    if (first != last && *first == '+') ++first;  // from_chars does not take a leading '+'
    const auto [ptr, ec] = std::from_chars(first, last, out);
    if (ec != std::errc() || ptr == first || !std::isfinite(out)) return false;
    s.remove_prefix(static_cast<std::size_t>(ptr - s.data()));
    return true;
}

}  // namespace detail

/// The largest n_points a file may declare (the biggest common schemes have a few hundred).
inline constexpr int pts_max_points = 100000;

/// Parses .pts text; `name` names the source in error messages.
[[nodiscard]] inline std::vector<point<double>> parse_pts(std::string_view text, const std::string& name = "pts text") {
    detail::pts_lines lines(text, name);
    std::string_view line;
    const auto next_content = [&]() {
        do {
            if (!lines.next(line)) lines.error("unexpected end of file");
        } while (line.empty());
    };
    next_content();
    if (line.substr(0, 8) != "version:") lines.error("expected 'version: 1', got '" + std::string(line) + "'");
    std::string_view rest = line.substr(8);
    double version = 0;
    if (!detail::parse_number(rest, version) || !detail::pts_lines::trim(rest).empty() || version != 1.0)
        lines.error("expected 'version: 1', got '" + std::string(line) + "'");
    next_content();
    if (line.substr(0, 9) != "n_points:") lines.error("expected 'n_points: N', got '" + std::string(line) + "'");
    rest = line.substr(9);
    double declared = 0;
    if (!detail::parse_number(rest, declared) || !detail::pts_lines::trim(rest).empty() || declared < 0 ||
        declared != std::floor(declared) || declared > pts_max_points)
        lines.error("expected a point count from 0 to " + std::to_string(pts_max_points) + " after 'n_points:', got '" +
                    std::string(line) + "'");
    next_content();
    if (line != "{") lines.error("expected '{', got '" + std::string(line) + "'");
    std::vector<point<double>> points;
    points.reserve(static_cast<std::size_t>(declared));
    for (;;) {
        next_content();
        if (line == "}") break;
        std::string_view s = line;
        point<double> p;
        if (!detail::parse_number(s, p.x) || !detail::parse_number(s, p.y) || !detail::pts_lines::trim(s).empty())
            lines.error("expected two finite numbers 'x y' or '}', got '" + std::string(line) + "'");
        if (points.size() == static_cast<std::size_t>(declared))
            lines.error("more points than the " + std::to_string(static_cast<int>(declared)) + " declared");
        points.push_back(p);
    }
    if (points.size() != static_cast<std::size_t>(declared))
        lines.error("'}' after " + std::to_string(points.size()) + " points, " + std::to_string(static_cast<int>(declared)) +
                    " declared");
    while (lines.next(line))
        if (!line.empty()) lines.error("unexpected text after '}': '" + std::string(line) + "'");
    return points;
}

/// Reads a .pts file; throws vigil::error naming the file and line on any problem.
[[nodiscard]] inline std::vector<point<double>> read_pts(const std::filesystem::path& path) {
    return parse_pts(read_file(path.string(), "read_pts"), in_quotes(path.string()));
}

}  // namespace vigil::inline VIGIL_ABI
