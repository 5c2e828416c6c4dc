// vigil/fusion/detail/focal_list.hpp — the storage of a mass function: at most Capacity focal
// elements (a subset and its mass) in a fixed array, kept sorted by the subsets' bits so that a
// set is found by one scan and two lists with the same masses compare equal. No heap.
#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "vigil/core/config.hpp"
#include "vigil/fusion/frame_of_discernment.hpp"

namespace vigil::inline VIGIL_ABI {

/// A focal element of a mass function: a set A with its mass m(A) > 0.
template <frame_of_discernment Frame>
struct focal_element {
    subset<Frame> set;
    double mass = 0;
    friend constexpr bool operator==(const focal_element&, const focal_element&) = default;
};

namespace detail {

template <frame_of_discernment Frame, std::size_t Capacity>
class focal_list {
public:
    using element = focal_element<Frame>;

    /// Adds `mass` to the mass of `set`, making it a new element when it is not one yet. Returns
    /// false, and changes nothing, when that needs more than Capacity elements. A zero mass adds
    /// no element (a set of mass 0 is not focal).
    constexpr bool accumulate(subset<Frame> set, double mass) {
        if (mass == 0.0) return true;
        std::size_t i = position(set);
        if (i < size_ && elements_[i].set == set) {
            elements_[i].mass += mass;
            return true;
        }
        if (size_ == Capacity) return false;
        for (std::size_t j = size_; j > i; --j) elements_[j] = elements_[j - 1];
        elements_[i] = {set, mass};
        ++size_;
        return true;
    }

    /// m(set), 0 when `set` is not an element.
    [[nodiscard]] constexpr double mass_of(subset<Frame> set) const {
        const std::size_t i = position(set);
        return i < size_ && elements_[i].set == set ? elements_[i].mass : 0.0;
    }

    [[nodiscard]] constexpr std::span<const element> elements() const { return {elements_.data(), size_}; }

    friend constexpr bool operator==(const focal_list& a, const focal_list& b) {
        if (a.size_ != b.size_) return false;
        for (std::size_t i = 0; i < a.size_; ++i)
            if (!(a.elements_[i] == b.elements_[i])) return false;
        return true;
    }

private:
    /// The index of the first element whose set's bits are not below those of `set`.
    [[nodiscard]] constexpr std::size_t position(subset<Frame> set) const {
        std::size_t i = 0;
        while (i < size_ && elements_[i].set.bits() < set.bits()) ++i;
        return i;
    }

    std::array<element, Capacity> elements_{};
    std::size_t size_ = 0;
};

}  // namespace detail
}  // namespace vigil::inline VIGIL_ABI
