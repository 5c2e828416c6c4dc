// A small deterministic random source for the learn layer: the same numbers on every machine and
// standard library (std::uniform_*_distribution are not specified bit for bit, so they are not used).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "vigil/core/config.hpp"

namespace vigil::inline VIGIL_ABI::detail {

/// The 64-bit Mersenne twister with the parameters of std::mt19937_64, whose output the standard
/// fixes ([rand.predef]: the 10000th value from the default seed 5489 is 9981545732273789042),
/// written out because <random> costs every including translation unit ~0.4 s to parse.
class mersenne_twister_64 {
public:
    explicit mersenne_twister_64(std::uint64_t seed) noexcept {
        state_[0] = seed;
        for (std::size_t i = 1; i < n; ++i)
            state_[i] = 6364136223846793005ULL * (state_[i - 1] ^ (state_[i - 1] >> 62)) + i;
    }

    std::uint64_t operator()() noexcept {
        if (next_ == n) twist();
        std::uint64_t y = state_[next_++];
        y ^= (y >> 29) & 0x5555555555555555ULL;  // tempering
        y ^= (y << 17) & 0x71d67fffeda60000ULL;
        y ^= (y << 37) & 0xfff7eee000000000ULL;
        return y ^ (y >> 43);
    }

private:
    static constexpr std::size_t n = 312, m = 156;

    void twist() noexcept {
        constexpr std::uint64_t upper = ~std::uint64_t{0} << 31, lower = ~upper;
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint64_t y = (state_[i] & upper) | (state_[(i + 1) % n] & lower);
            state_[i] = state_[(i + m) % n] ^ (y >> 1) ^ ((y & 1) ? 0xb5026f5aa96619e9ULL : 0);
        }
        next_ = 0;
    }

    std::array<std::uint64_t, n> state_{};
    std::size_t next_ = n;
};

/// mersenne_twister_64 (std::mt19937_64) with explicit conversions.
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
    mersenne_twister_64 engine_;
};

}  // namespace vigil::inline VIGIL_ABI::detail
