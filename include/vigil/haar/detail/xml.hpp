// A small XML reader for the subset OpenCV's FileStorage writes (cascade files): elements,
// attributes, character data, comments, the <?xml ...?> declaration and <!DOCTYPE>; entity
// references &lt; &gt; &amp; &quot; &apos;. Every node remembers its line for error messages.
// Not a general XML parser: no namespaces, no CDATA sections, no DTD processing.
#pragma once

#include <charconv>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"

namespace vigil::inline VIGIL_ABI::detail::xml {

struct element {
    std::string name;
    std::vector<std::pair<std::string, std::string>> attributes;
    std::string text;  // all character data directly inside this element, concatenated
    std::vector<element> children;
    int line = 0;

    /// The first child called `child`, or nullptr.
    [[nodiscard]] const element* find(std::string_view child) const noexcept {
        for (const auto& c : children)
            if (c.name == child) return &c;
        return nullptr;
    }
    [[nodiscard]] const std::string* attribute(std::string_view key) const noexcept {
        for (const auto& [k, v] : attributes)
            if (k == key) return &v;
        return nullptr;
    }
};

/// Parses `text` (the whole file) into its root element. `source` names the file in messages:
/// malformed input gives the error "<source>:<line>: <what>".
class parser {
public:
    parser(std::string_view text, std::string source) : text_(text), source_(std::move(source)) {}

    result<element> parse_document() {
        if (auto r = skip_misc(); !r) return r.error();
        if (at_end()) return error_here("no root element (empty or truncated file)");
        auto root = parse_element(0);
        if (!root) return root;
        if (auto r = skip_misc(); !r) return r.error();
        if (!at_end()) return error_here("text after the root element </" + root->name + ">");
        return root;
    }

private:
    static constexpr int max_depth = 64;

    [[nodiscard]] error error_at(int line, const std::string& what) const {
        return error(source_ + ":" + std::to_string(line) + ": " + what);
    }
    [[nodiscard]] error error_here(const std::string& what) const { return error_at(line_, what); }
    [[nodiscard]] bool at_end() const noexcept { return pos_ >= text_.size(); }
    [[nodiscard]] bool starts(std::string_view s) const noexcept { return text_.substr(pos_, s.size()) == s; }
    void advance(std::size_t n) {
        for (std::size_t i = 0; i < n && pos_ < text_.size(); ++i, ++pos_)
            if (text_[pos_] == '\n') ++line_;
    }
    static bool is_space(char c) noexcept { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
    static bool is_name_char(char c) noexcept {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
               c == '.' || c == ':';
    }
    void skip_space() {
        while (!at_end() && is_space(text_[pos_])) advance(1);
    }
    result<void> skip_until(std::string_view end, const char* what) {
        const std::size_t found = text_.find(end, pos_);
        if (found == std::string_view::npos) return error_here(std::string("unterminated ") + what);
        advance(found + end.size() - pos_);
        return {};
    }
    // Whitespace, comments, processing instructions and declarations between elements.
    result<void> skip_misc() {
        for (;;) {
            skip_space();
            result<void> r;
            if (starts("<!--")) r = skip_until("-->", "comment");
            else if (starts("<?")) r = skip_until("?>", "processing instruction");
            else if (starts("<!")) r = skip_until(">", "declaration");
            else return {};
            if (!r) return r;
        }
    }
    result<std::string> parse_name() {
        const std::size_t start = pos_;
        while (!at_end() && is_name_char(text_[pos_])) advance(1);
        if (pos_ == start) return error_here("expected an element or attribute name");
        return std::string(text_.substr(start, pos_ - start));
    }
    result<void> append_text(std::string& out, std::string_view raw) {
        for (std::size_t i = 0; i < raw.size(); ++i) {
            if (raw[i] != '&') {
                out += raw[i];
                continue;
            }
            const std::size_t semi = raw.find(';', i);
            if (semi == std::string_view::npos) return error_here("unterminated entity reference");
            const std::string_view entity = raw.substr(i + 1, semi - i - 1);
            if (entity == "lt") out += '<';
            else if (entity == "gt") out += '>';
            else if (entity == "amp") out += '&';
            else if (entity == "quot") out += '"';
            else if (entity == "apos") out += '\'';
            else return error_here("unknown entity &" + std::string(entity) + ";");
            i = semi;
        }
        return {};
    }
    // The attributes of a start tag up to its '>' or '/>'; sets `empty` for '/>'.
    result<void> parse_attributes(element& e, bool& empty) {
        for (;;) {
            skip_space();
            if (at_end()) return error_here("truncated start tag <" + e.name);
            if (starts("/>") || starts(">")) {
                empty = starts("/>");
                advance(empty ? 2 : 1);
                return {};
            }
            auto key = parse_name();
            if (!key) return key.error();
            skip_space();
            if (!starts("=")) return error_here("expected '=' after attribute " + *key + " of <" + e.name + ">");
            advance(1);
            skip_space();
            if (at_end() || (text_[pos_] != '"' && text_[pos_] != '\'')) return error_here("expected a quoted value for " + *key);
            const char quote = text_[pos_];
            advance(1);
            const std::size_t end = text_.find(quote, pos_);
            if (end == std::string_view::npos) return error_here("unterminated attribute value of " + *key);
            std::string value;
            if (auto r = append_text(value, text_.substr(pos_, end - pos_)); !r) return r.error();
            advance(end + 1 - pos_);
            e.attributes.emplace_back(std::move(*key), std::move(value));
        }
    }
    // The end tag </name> of `e`, after its "</".
    result<void> parse_end_tag(const element& e) {
        const int end_line = line_;
        auto closing = parse_name();
        if (!closing) return closing.error();
        if (*closing != e.name)
            return error_at(end_line, "</" + *closing + "> closes <" + e.name + "> opened at line " + std::to_string(e.line));
        skip_space();
        if (!starts(">")) return error_here("expected '>' after </" + *closing);
        advance(1);
        return {};
    }
    result<element> parse_element(int depth) {
        if (depth > max_depth) return error_here("elements nested deeper than 64 levels");
        if (!starts("<")) return error_here("expected '<'");
        element e;
        e.line = line_;
        advance(1);
        auto name = parse_name();
        if (!name) return name.error();
        e.name = std::move(*name);
        bool empty = false;
        if (auto r = parse_attributes(e, empty); !r) return r.error();
        if (empty) return e;
        // Content: character data, comments, child elements, then the end tag.
        for (;;) {
            if (at_end()) return error_here("truncated file: <" + e.name + "> opened at line " + std::to_string(e.line) + " is never closed");
            if (starts("<!--")) {
                if (auto r = skip_until("-->", "comment"); !r) return r.error();
            } else if (starts("</")) {
                advance(2);
                if (auto r = parse_end_tag(e); !r) return r.error();
                return e;
            } else if (starts("<![CDATA[")) {
                return error_here("CDATA sections are not supported");
            } else if (starts("<")) {
                auto child = parse_element(depth + 1);
                if (!child) return child;
                e.children.push_back(std::move(*child));
            } else {
                const std::size_t next = text_.find('<', pos_);
                const std::size_t end = next == std::string_view::npos ? text_.size() : next;
                if (auto r = append_text(e.text, text_.substr(pos_, end - pos_)); !r) return r.error();
                advance(end - pos_);
            }
        }
    }

    std::string_view text_;
    std::string source_;
    std::size_t pos_ = 0;
    int line_ = 1;
};

inline result<element> parse(std::string_view text, std::string source) {
    return parser(text, std::move(source)).parse_document();
}

/// Splits character data into whitespace-separated tokens.
inline std::vector<std::string_view> tokens(std::string_view text) {
    std::vector<std::string_view> out;
    std::size_t i = 0;
    const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
    while (i < text.size()) {
        while (i < text.size() && space(text[i])) ++i;
        const std::size_t start = i;
        while (i < text.size() && !space(text[i])) ++i;
        if (i > start) out.push_back(text.substr(start, i - start));
    }
    return out;
}

/// A number token as double (correctly rounded, like strtod in the C locale); nullopt-style false
/// when the token is not a number. Accepts a leading '+', which std::from_chars does not.
inline bool to_double(std::string_view token, double& out) {
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    if (token.empty()) return false;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
    return ec == std::errc() && end == token.data() + token.size();
}
/// An integer token; a real token (like "3." or "1e2") is rounded as cv::FileNode's int conversion does.
inline bool to_int(std::string_view token, long long& out) {
    std::string_view t = token;
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    if (t.empty()) return false;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
    if (ec == std::errc() && end == t.data() + t.size()) return true;
    double d = 0;
    if (!to_double(token, d) || !(d > -9.2e18 && d < 9.2e18)) return false;
    out = static_cast<long long>(d < 0 ? d - 0.5 : d + 0.5);
    return true;
}

}  // namespace vigil::inline VIGIL_ABI::detail::xml
