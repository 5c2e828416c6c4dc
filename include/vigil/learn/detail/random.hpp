// A small deterministic random source for the learn layer: the same numbers on every machine and
// standard library (std::uniform_*_distribution are not specified bit for bit, so they are not used).
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>

#include "vigil/core/config.hpp"

namespace vigil::inline VIGIL_ABI::detail {

/// std::mt19937_64 (its output is fixed by the standard) with explicit conversions.
class learn_random {
public:
    explicit learn_random(std::uint64_t seed) : engine_(seed) {}

    /// Uniform in [0, 1) with 53 random bits.
    double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

    /// Uniform integer in [0, n), n > 0, by rejection (no modulo bias).
    std::size_t index(std::size_t n) {
        const std::uint64_t range = static_cast<std::uint64_t>(n);
        const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % range);
        std::uint64_t v = engine_();
        while (v >= limit) v = engine_();
        return static_cast<std::size_t>(v % range);
    }

private:
    std::mt19937_64 engine_;
};

}  // namespace vigil::inline VIGIL_ABI::detail
