// The vigil cascade format (.vgc): a compact, checksummed binary form of a vigil::cascade for
// programs that must not carry an XML parser (embedded targets, cascades shipped in firmware or
// read from flash). Floats are stored as their IEEE-754 bits, so a decoded cascade is == to the
// encoded one and detects exactly what it detects. haarcascade_frontalface_default takes 164 KB instead of 930 KB
// of XML and decodes ~30x faster than the XML parses (docs/haar.md).
//
// Layout, version 1 (every number little-endian, whatever the host; u = unsigned, i = signed):
//   magic     8 bytes  89 56 47 43 0D 0A 1A 0A  ("\x89VGC\r\n\x1a\n", PNG-style: a file
//                      mangled by a text-mode transfer or read as text is caught at once)
//   version   u32      1
//   kind      u8       0 = Haar, 1 = LBP;  then 3 zero bytes
//   window    u16 u16  width, height
//   categories u16     0 (Haar) or 256 (LBP); then u16 zero
//   counts    u32 x 4  stages S, trees T, nodes N, features F
//   stages    S x { u32 trees in the stage, f32 threshold (as stored: file value - 1e-5f) }
//   trees     T x { u32 nodes in the tree }   (consecutive: tree ranges follow from the counts)
//   nodes     N x { u32 feature, f32 threshold, i32 left, i32 right }
//   leaves    (N + T) x f32                    (a tree of n nodes has n + 1 leaves)
//   subsets   LBP only: N x 8 x u32            (bit c of a node's 256-bit set = code c)
//   features  Haar: F x { u8 rectangles r (2 or 3), u8 tilted (0/1), r x { i16 x y w h, f32 weight } }
//             LBP:  F x { i16 x y w h }       (the top-left block of the 3x3 grid)
//   crc32     u32      CRC-32 (IEEE 802.3, as zlib's crc32) of every byte before it
// The size must come out exactly: trailing bytes are an error. Decoding checks every count
// against the bytes left before it allocates, the checksum, and then validate() of cascade.hpp,
// so a damaged or hostile file gives a vigil::error naming the byte offset and the element.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/file.hpp"
#include "vigil/haar/cascade.hpp"

namespace vigil::inline VIGIL_ABI {

/// The first eight bytes of every .vgc file.
inline constexpr std::array<std::uint8_t, 8> cascade_binary_magic{0x89, 'V', 'G', 'C', '\r', '\n', 0x1A, '\n'};
/// The layout version this header writes and reads.
inline constexpr std::uint32_t cascade_binary_version = 1;

/// CRC-32 (IEEE 802.3 polynomial, reflected, initial and final XOR 0xFFFFFFFF: zlib's crc32).
/// Check value: crc32("123456789") == 0xCBF43926.
[[nodiscard]] constexpr std::uint32_t crc32(std::span<const std::uint8_t> bytes) noexcept {
    constexpr auto table = [] {
        std::array<std::uint32_t, 256> t{};
        for (std::uint32_t i = 0; i < 256; ++i) {
            std::uint32_t c = i;
            for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[i] = c;
        }
        return t;
    }();
    std::uint32_t c = 0xFFFFFFFFu;
    for (const std::uint8_t b : bytes) c = table[(c ^ b) & 0xFFu] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}

/// True when `bytes` start with the .vgc magic (so load_cascade can tell the formats apart).
[[nodiscard]] constexpr bool is_cascade_binary(std::span<const std::uint8_t> bytes) noexcept {
    if (bytes.size() < cascade_binary_magic.size()) return false;
    for (std::size_t i = 0; i < cascade_binary_magic.size(); ++i)
        if (bytes[i] != cascade_binary_magic[i]) return false;
    return true;
}

namespace detail::vgc {

// Sizes in bytes of the fixed parts, for the bounds checks before each table is allocated.
inline constexpr std::size_t header_bytes = 8 + 4 + 4 + 4 + 4 + 4 * 4;
inline constexpr std::size_t stage_bytes = 8, tree_bytes = 4, node_bytes = 16, leaf_bytes = 4;
inline constexpr std::size_t subset_words = 8;
inline constexpr std::size_t min_haar_feature_bytes = 2 + 2 * 12, lbp_feature_bytes = 8;

/// Writes the little-endian fields of a .vgc image. A value the format cannot hold is recorded
/// as the failure (the first one only) and written as 0; the encoder checks failed() at the end.
class writer {
public:
    explicit writer(std::string source) : source_(std::move(source)) {}
    void u8(std::uint8_t v) { out_.push_back(v); }
    void u16(std::uint32_t v) {
        u8(static_cast<std::uint8_t>(v));
        u8(static_cast<std::uint8_t>(v >> 8));
    }
    void u32(std::uint32_t v) {
        u16(v & 0xFFFFu);
        u16(v >> 16);
    }
    void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
    void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
    void count(std::size_t n, const char* what) {
        if (n > std::numeric_limits<std::uint32_t>::max()) return bad(std::string("too many ") + what + " for the format");
        u32(static_cast<std::uint32_t>(n));
    }
    void index(int v, const char* what) {
        if (v < 0) return bad(std::string("negative ") + what + " " + std::to_string(v));
        u32(static_cast<std::uint32_t>(v));
    }
    /// Coordinates are stored as i16: cascades are trained on windows of tens of pixels.
    void coordinate(int v, const char* what) {
        if (v < std::numeric_limits<std::int16_t>::min() || v > std::numeric_limits<std::int16_t>::max())
            return bad(std::string(what) + " " + std::to_string(v) + " does not fit the format's 16 bits");
        u16(static_cast<std::uint16_t>(static_cast<std::int16_t>(v)));
    }
    void bad(const std::string& what) {
        if (!failure_) failure_ = error(source_ + ": " + what);
    }
    [[nodiscard]] bool failed() const noexcept { return failure_.has_value(); }
    [[nodiscard]] const error& failure() const { return *failure_; }
    std::vector<std::uint8_t>& bytes() { return out_; }

private:
    std::string source_;
    std::vector<std::uint8_t> out_;
    std::optional<error> failure_;
};

/// Reads the little-endian fields of a .vgc image. The first failure (a field past the end, a
/// count that cannot fit, a check of the caller's) is kept and every later read gives 0 and reads
/// nothing, like a stream's failbit: the decoder checks failed() where it must stop, and its
/// message is the one of the first problem.
class reader {
public:
    reader(std::span<const std::uint8_t> bytes, std::string source) : in_(bytes), source_(std::move(source)) {}

    /// Records the failure (the first one only), naming the offset where the element read last
    /// starts (or the current offset).
    void bad(const std::string& what) {
        if (!failure_) failure_ = error(source_ + ": offset " + std::to_string(element_) + ": " + what);
    }
    [[nodiscard]] bool failed() const noexcept { return failure_.has_value(); }
    [[nodiscard]] const error& failure() const { return *failure_; }
    std::size_t left() const noexcept { return in_.size() - at_; }
    bool need(std::size_t n, const char* what) {
        if (failed()) return false;
        element_ = at_;
        if (n > left()) {
            bad(std::string(what) + " needs " + std::to_string(n) + " bytes, " + std::to_string(left()) + " are left (file truncated?)");
            return false;
        }
        return true;
    }
    /// A count of elements of at least `each` bytes: checked against the bytes left before the
    /// caller allocates anything for it.
    std::size_t count(std::size_t each, const char* what) {
        const std::uint32_t n = u32(what);
        if (static_cast<std::uint64_t>(n) * each > left()) {
            bad(std::to_string(n) + " " + what + " cannot fit in the " + std::to_string(left()) + " bytes left");
            return 0;
        }
        return n;
    }
    std::uint8_t u8(const char* what) {
        if (!need(1, what)) return 0;
        return in_[at_++];
    }
    std::uint32_t u16(const char* what) {
        if (!need(2, what)) return 0;
        const std::uint32_t v = in_[at_] | static_cast<std::uint32_t>(in_[at_ + 1]) << 8;
        at_ += 2;
        return v;
    }
    std::uint32_t u32(const char* what) {
        if (!need(4, what)) return 0;
        std::uint32_t v = 0;
        for (int k = 3; k >= 0; --k) v = v << 8 | in_[at_ + static_cast<std::size_t>(k)];
        at_ += 4;
        return v;
    }
    std::int32_t i32(const char* what) { return static_cast<std::int32_t>(u32(what)); }
    void skip(std::size_t n, const char* what) {
        if (need(n, what)) at_ += n;
    }
    int index(const char* what) {
        const std::uint32_t v = u32(what);
        if (v > static_cast<std::uint32_t>(std::numeric_limits<int>::max())) {
            bad(std::string(what) + " " + std::to_string(v) + " is out of range");
            return 0;
        }
        return static_cast<int>(v);
    }
    int coordinate(const char* what) { return static_cast<std::int16_t>(static_cast<std::uint16_t>(u16(what))); }
    float f32(const char* what) { return std::bit_cast<float>(u32(what)); }
    void zero(std::size_t n, const char* what) {
        for (std::size_t i = 0; i < n && !failed(); ++i)
            if (u8(what) != 0) bad(std::string(what) + " must be zero");
    }

private:
    std::span<const std::uint8_t> in_;
    std::string source_;
    std::size_t at_ = 0;
    std::size_t element_ = 0;
    std::optional<error> failure_;
};

}  // namespace detail::vgc

/// The cascade in the vigil cascade format (layout at the top of this header), or the error when
/// the cascade is inconsistent (validate()) or a number does not fit the format.
[[nodiscard]] inline result<std::vector<std::uint8_t>> try_encode_cascade(const cascade& c,
                                                                         const std::string& source = "encode_cascade") {
    if (auto v = try_validate(c, source); !v) return v.error();
    detail::vgc::writer w(source);
    for (const std::uint8_t b : cascade_binary_magic) w.u8(b);
    w.u32(cascade_binary_version);
    w.u8(c.kind == feature_kind::haar ? 0 : 1);
    for (int i = 0; i < 3; ++i) w.u8(0);
    if (c.window.width > 0xFFFF || c.window.height > 0xFFFF) w.bad("window too large for the format");
    w.u16(static_cast<std::uint32_t>(c.window.width));
    w.u16(static_cast<std::uint32_t>(c.window.height));
    w.u16(static_cast<std::uint32_t>(c.categories));
    w.u16(0);
    w.count(c.stages.size(), "stages");
    w.count(c.trees.size(), "trees");
    w.count(c.nodes.size(), "nodes");
    w.count(static_cast<std::size_t>(c.feature_count()), "features");
    for (const auto& s : c.stages) {
        w.index(s.tree_count, "tree count");
        w.f32(s.threshold);
    }
    for (const auto& t : c.trees) w.index(t.node_count, "node count");
    for (const auto& n : c.nodes) {
        w.index(n.feature, "feature index");
        w.f32(n.threshold);
        w.i32(n.left);
        w.i32(n.right);
    }
    for (const float v : c.leaves) w.f32(v);
    for (const std::int32_t v : c.subsets) w.i32(v);
    for (const auto& f : c.haar_features) {
        w.u8(static_cast<std::uint8_t>(f.count));
        w.u8(f.tilted ? 1 : 0);
        for (int i = 0; i < f.count; ++i) {
            const auto& r = f.rects[static_cast<std::size_t>(i)];
            w.coordinate(r.box.x, "rectangle x");
            w.coordinate(r.box.y, "rectangle y");
            w.coordinate(r.box.width, "rectangle width");
            w.coordinate(r.box.height, "rectangle height");
            w.f32(r.weight);
        }
    }
    for (const auto& f : c.lbp_features) {
        w.coordinate(f.block.x, "block x");
        w.coordinate(f.block.y, "block y");
        w.coordinate(f.block.width, "block width");
        w.coordinate(f.block.height, "block height");
    }
    if (w.failed()) return w.failure();
    w.u32(crc32(w.bytes()));
    return std::move(w.bytes());
}

/// try_encode_cascade's bytes; fails with its error.
[[nodiscard]] inline std::vector<std::uint8_t> encode_cascade(const cascade& c, const std::string& source = "encode_cascade") {
    return try_encode_cascade(c, source).value();
}

/// Decodes a .vgc image; `source` names it in error messages. The cascade, or the error for any
/// damage: wrong magic or version, a count that cannot fit, a wrong checksum, trailing bytes, or a
/// cascade that fails validate().
[[nodiscard]] inline result<cascade> try_decode_cascade(std::span<const std::uint8_t> bytes, const std::string& source = "cascade") {
    using namespace detail::vgc;
    reader in(bytes, source);
    if (!is_cascade_binary(bytes)) in.bad("not a vigil cascade (the file does not start with the .vgc magic bytes)");
    else if (bytes.size() < header_bytes + 4) in.bad("file of " + std::to_string(bytes.size()) + " bytes is shorter than the header");
    if (in.failed()) return in.failure();
    const auto body = bytes.first(bytes.size() - 4);
    if (crc32(body) != reader(bytes.last(4), source).u32("checksum")) in.bad("checksum mismatch: the file is damaged");
    if (in.failed()) return in.failure();
    in = reader(body, source);  // from here on the checksum is not part of the tables
    in.skip(cascade_binary_magic.size(), "magic");
    if (const auto v = in.u32("version"); v != cascade_binary_version)
        in.bad("version " + std::to_string(v) + ", this build reads version " + std::to_string(cascade_binary_version));
    if (in.failed()) return in.failure();
    cascade c;
    const std::uint8_t kind = in.u8("kind");
    if (kind > 1) in.bad("feature kind " + std::to_string(kind) + ", expected 0 (Haar) or 1 (LBP)");
    c.kind = kind == 0 ? feature_kind::haar : feature_kind::lbp;
    in.zero(3, "reserved bytes");
    c.window.width = static_cast<int>(in.u16("window width"));
    c.window.height = static_cast<int>(in.u16("window height"));
    c.categories = static_cast<int>(in.u16("categories"));
    in.zero(2, "reserved bytes");
    const bool lbp = c.kind == feature_kind::lbp;
    const std::size_t stages = in.count(stage_bytes, "stages");
    const std::size_t trees = in.count(tree_bytes, "trees");
    const std::size_t nodes = in.count(node_bytes, "nodes");
    const std::size_t features = in.count(lbp ? lbp_feature_bytes : min_haar_feature_bytes, "features");
    // The tables that follow have a fixed size given the counts: check it all before allocating.
    const std::uint64_t tables = std::uint64_t{stages} * stage_bytes + std::uint64_t{trees} * tree_bytes +
                                 std::uint64_t{nodes} * node_bytes + (std::uint64_t{nodes} + trees) * leaf_bytes +
                                 (lbp ? std::uint64_t{nodes} * subset_words * 4 : 0) +
                                 std::uint64_t{features} * (lbp ? lbp_feature_bytes : min_haar_feature_bytes);
    if (tables > in.left())
        in.bad("the tables of " + std::to_string(stages) + " stages, " + std::to_string(trees) + " trees, " +
               std::to_string(nodes) + " nodes and " + std::to_string(features) + " features need at least " +
               std::to_string(tables) + " bytes, " + std::to_string(in.left()) + " are left");
    if (in.failed()) return in.failure();  // the counts are checked: now allocate
    c.stages.resize(stages);
    std::size_t tree_sum = 0;
    for (auto& s : c.stages) {
        s.first_tree = static_cast<int>(tree_sum);
        s.tree_count = in.index("stage tree count");
        s.threshold = in.f32("stage threshold");
        tree_sum += static_cast<std::size_t>(s.tree_count);
        if (tree_sum > trees) {
            in.bad("the stages hold more than the " + std::to_string(trees) + " trees declared");
            break;
        }
    }
    if (tree_sum != trees && !in.failed()) in.bad("the stages hold " + std::to_string(tree_sum) + " trees, the header declares " + std::to_string(trees));
    if (in.failed()) return in.failure();
    c.trees.resize(trees);
    std::size_t node_sum = 0;
    for (std::size_t k = 0; k < trees; ++k) {
        weak_tree& t = c.trees[k];
        t.first_node = static_cast<int>(node_sum);
        t.first_leaf = static_cast<int>(node_sum + k);  // n + 1 leaves per tree of n nodes
        t.node_count = in.index("tree node count");
        node_sum += static_cast<std::size_t>(t.node_count);
        if (node_sum > nodes) {
            in.bad("the trees hold more than the " + std::to_string(nodes) + " nodes declared");
            break;
        }
    }
    if (node_sum != nodes && !in.failed()) in.bad("the trees hold " + std::to_string(node_sum) + " nodes, the header declares " + std::to_string(nodes));
    if (in.failed()) return in.failure();
    c.nodes.resize(nodes);
    for (auto& n : c.nodes) {
        n.feature = in.index("node feature");
        n.threshold = in.f32("node threshold");
        n.left = in.i32("node left branch");
        n.right = in.i32("node right branch");
    }
    c.leaves.resize(nodes + trees);
    for (float& v : c.leaves) v = in.f32("leaf");
    if (lbp) {
        c.subsets.resize(nodes * subset_words);
        for (std::int32_t& v : c.subsets) v = in.i32("subset word");
    }
    if (lbp) {
        c.lbp_features.resize(features);
        for (auto& f : c.lbp_features) {
            f.block.x = in.coordinate("block x");
            f.block.y = in.coordinate("block y");
            f.block.width = in.coordinate("block width");
            f.block.height = in.coordinate("block height");
        }
    } else {
        c.haar_features.resize(features);
        for (auto& f : c.haar_features) {
            f.count = in.u8("rectangle count");
            if (f.count < 2 || f.count > 3) {
                in.bad("a Haar feature has " + std::to_string(f.count) + " rectangles, expected 2 or 3");
                break;  // the rectangles below need a valid count
            }
            const std::uint8_t tilted = in.u8("tilted flag");
            if (tilted > 1) in.bad("tilted flag " + std::to_string(tilted) + ", expected 0 or 1");
            f.tilted = tilted == 1;
            for (int i = 0; i < f.count; ++i) {
                auto& rc = f.rects[static_cast<std::size_t>(i)];
                rc.box.x = in.coordinate("rectangle x");
                rc.box.y = in.coordinate("rectangle y");
                rc.box.width = in.coordinate("rectangle width");
                rc.box.height = in.coordinate("rectangle height");
                rc.weight = in.f32("rectangle weight");
            }
        }
    }
    if (!in.failed() && in.left() != 0) {
        in.need(0, "the end");  // report the offset where the extra bytes start
        in.bad(std::to_string(in.left()) + " bytes after the last table");
    }
    if (in.failed()) return in.failure();
    if (auto v = try_validate(c, source); !v) return v.error();
    return c;
}

/// try_decode_cascade's cascade; fails with its error.
[[nodiscard]] inline cascade decode_cascade(std::span<const std::uint8_t> bytes, const std::string& source = "cascade") {
    return try_decode_cascade(bytes, source).value();
}

/// Writes `c` to `path` in the vigil cascade format, or gives the error when it cannot (the
/// cascade's, or "save_cascade: cannot open 'path' for writing" / "cannot write 'path'").
inline result<void> try_save_cascade(const cascade& c, const std::filesystem::path& path) {
    auto bytes = try_encode_cascade(c, path.string());
    if (!bytes) return bytes.error();
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) return error("save_cascade: cannot open " + in_quotes(path.string()) + " for writing");
    out.write(reinterpret_cast<const char*>(bytes->data()), static_cast<std::streamsize>(bytes->size()));
    if (!out.flush()) return error("save_cascade: cannot write " + in_quotes(path.string()));
    return {};
}

/// try_save_cascade; fails with its error.
inline void save_cascade(const cascade& c, const std::filesystem::path& path) { try_save_cascade(c, path).value(); }

/// Reads a .vgc file (no XML parser involved). vigil/haar/load.hpp's load_cascade reads both
/// formats. The cascade, or the error when the file cannot be read or is damaged.
[[nodiscard]] inline result<cascade> try_load_cascade_binary(const std::filesystem::path& path) {
    auto bytes = try_read_file(path, "load_cascade_binary");
    if (!bytes) return bytes.error();
    return try_decode_cascade(bytes_of(*bytes), path.string());
}

/// try_load_cascade_binary's cascade; fails with its error.
[[nodiscard]] inline cascade load_cascade_binary(const std::filesystem::path& path) {
    return try_load_cascade_binary(path).value();
}

}  // namespace vigil::inline VIGIL_ABI
