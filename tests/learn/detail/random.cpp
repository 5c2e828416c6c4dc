// Tests of vigil/learn/detail/random.hpp: the Mersenne twister written out (to keep <random> out of
// the learn headers) against the standard's own check value and against std::mt19937_64.
#include <catch2/catch.hpp>

#include <cstdint>
#include <random>
#include <vigil/learn/detail/random.hpp>

TEST_CASE("mersenne_twister_64 is std::mt19937_64") {
    // [rand.predef]: the 10000th consecutive invocation of a default-constructed mt19937_64 (seed
    // 5489) produces 9981545732273789042.
    vigil::detail::mersenne_twister_64 ours(5489);
    for (int i = 1; i < 10000; ++i) (void)ours();
    CHECK(ours() == 9981545732273789042ULL);
    // the same sequence as the standard library's, over several twists, for other seeds
    for (const std::uint64_t seed : {0ULL, 1ULL, 2024ULL, 0xffffffffffffffffULL}) {
        vigil::detail::mersenne_twister_64 a(seed);
        std::mt19937_64 b(seed);
        bool same = true;
        for (int i = 0; i < 2000 && same; ++i) same = a() == b();
        CHECK(same);
    }
}
