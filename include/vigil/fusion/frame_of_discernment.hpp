// vigil/fusion/frame_of_discernment.hpp — the frame of discernment W of Dempster-Shafer theory
// (Sect. 7.6) as a compile-time type, and subset<Frame>, an element of its power set 2^W.
//
// A frame names an enum whose enumerators 0 .. N-1 are the hypotheses, and their printable names:
//
//   enum class status { target, non_target };
//   struct vehicle_frame {
//       using hypothesis = status;
//       static constexpr std::array<std::string_view, 2> names{"T", "NT"};
//   };
//   constexpr vigil::subset<vehicle_frame> t = status::target, u = vigil::subset<vehicle_frame>::whole_frame();
//
// Each frame has its own subset type, so a set of one frame cannot be given to a mass function
// of another: that does not compile (tests/compile_fail/dempster_shafer_foreign_frame.cpp).
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <iosfwd>
#include <string>
#include <string_view>
#include <type_traits>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"

namespace vigil::inline VIGIL_ABI {

/// A type describing a frame of discernment: `hypothesis`, an enum whose enumerators 0 .. N-1
/// are the N hypotheses (1 <= N <= 64), and `names`, a constexpr std::array of their N printable
/// names in that order.
template <class Frame>
concept frame_of_discernment =
    std::is_enum_v<typename Frame::hypothesis> &&
    requires { { Frame::names[0] } -> std::convertible_to<std::string_view>; } &&
    (Frame::names.size() >= 1 && Frame::names.size() <= 64);

namespace detail {
/// The smallest unsigned integer with a bit for each of N hypotheses.
template <std::size_t N>
using subset_bits = std::conditional_t<
    N <= 8, std::uint8_t,
    std::conditional_t<N <= 16, std::uint16_t, std::conditional_t<N <= 32, std::uint32_t, std::uint64_t>>>;
}  // namespace detail

/// A subset of the frame `Frame` (an element of 2^W), as a bit set: bit i for hypothesis i.
/// Converts implicitly from a hypothesis (the singleton {h}); combined by | (union), & (intersection)
/// and ~ (complement within the frame).
template <frame_of_discernment Frame>
class subset {
public:
    using frame_type = Frame;
    using hypothesis = typename Frame::hypothesis;
    using bits_type = detail::subset_bits<Frame::names.size()>;
    static constexpr std::size_t hypothesis_count = Frame::names.size();

    /// The empty set.
    constexpr subset() = default;
    /// The singleton {h}; fails when h is not one of the frame's enumerators 0 .. N-1.
    constexpr subset(hypothesis h) : bits_(bit(h)) {}  // NOLINT: implicit, so m[status::target] reads as the book
    /// The set of the listed hypotheses.
    constexpr subset(std::initializer_list<hypothesis> members) {
        for (const hypothesis h : members) bits_ |= bit(h);
    }

    [[nodiscard]] static constexpr subset empty() { return {}; }
    [[nodiscard]] static constexpr subset singleton(hypothesis h) { return subset(h); }
    /// W itself: "unknown" (U in Table 7.1), the set a source gives the mass it cannot assign.
    [[nodiscard]] static constexpr subset whole_frame() { return from_bits(whole_bits); }
    /// The set whose bit i is bit i of `bits`; fails when a bit beyond the frame is set.
    [[nodiscard]] static constexpr subset from_bits(std::uint64_t bits) {
        if ((bits & ~std::uint64_t{whole_bits}) != 0)
            fail("subset: bits " + std::to_string(bits) + " name hypotheses outside the frame of " +
                 std::to_string(hypothesis_count));
        subset s;
        s.bits_ = static_cast<bits_type>(bits);
        return s;
    }

    [[nodiscard]] constexpr bits_type bits() const { return bits_; }
    [[nodiscard]] constexpr bool is_empty() const { return bits_ == 0; }
    /// |A|, the number of hypotheses in the set.
    [[nodiscard]] constexpr std::size_t size() const {
        std::size_t n = 0;
        for (bits_type b = bits_; b != 0; b &= static_cast<bits_type>(b - 1)) ++n;
        return n;
    }
    [[nodiscard]] constexpr bool contains(hypothesis h) const { return (bits_ & bit(h)) != 0; }
    [[nodiscard]] constexpr bool is_subset_of(subset other) const { return (bits_ & ~other.bits_) == 0; }
    [[nodiscard]] constexpr bool intersects(subset other) const { return (bits_ & other.bits_) != 0; }

    [[nodiscard]] friend constexpr subset operator|(subset a, subset b) { return raw(a.bits_ | b.bits_); }
    [[nodiscard]] friend constexpr subset operator&(subset a, subset b) { return raw(a.bits_ & b.bits_); }
    [[nodiscard]] friend constexpr subset operator~(subset a) { return raw(~a.bits_ & whole_bits); }
    friend constexpr bool operator==(subset, subset) = default;

    /// The name of hypothesis h, from Frame::names.
    [[nodiscard]] static constexpr std::string_view name(hypothesis h) { return Frame::names[index(h)]; }

private:
    static constexpr bits_type whole_bits =
        static_cast<bits_type>(hypothesis_count == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << hypothesis_count) - 1);

    static constexpr std::size_t index(hypothesis h) {
        const auto i = static_cast<std::size_t>(h);
        if (i >= hypothesis_count)
            fail("subset: hypothesis " + std::to_string(i) + " is not one of the frame's " +
                 std::to_string(hypothesis_count) + " hypotheses");
        return i;
    }
    static constexpr bits_type bit(hypothesis h) { return static_cast<bits_type>(bits_type{1} << index(h)); }
    static constexpr subset raw(unsigned long long bits) {
        subset s;
        s.bits_ = static_cast<bits_type>(bits);
        return s;
    }

    bits_type bits_ = 0;
};

/// The set's hypotheses by name, in frame order: "{T, NT}"; the empty set is "{}".
template <frame_of_discernment Frame>
[[nodiscard]] std::string to_string(subset<Frame> s) {
    std::string out = "{";
    for (std::size_t i = 0; i < subset<Frame>::hypothesis_count; ++i) {
        const auto h = static_cast<typename Frame::hypothesis>(i);
        if (!s.contains(h)) continue;
        if (out.size() > 1) out += ", ";
        out += subset<Frame>::name(h);
    }
    return out += '}';
}

/// Prints to_string(s). (A template on the stream, so this header needs only <iosfwd>.)
template <class Traits, frame_of_discernment Frame>
std::basic_ostream<char, Traits>& operator<<(std::basic_ostream<char, Traits>& os, subset<Frame> s) {
    return os << to_string(s);
}

}  // namespace vigil::inline VIGIL_ABI
