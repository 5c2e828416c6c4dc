// hog_workspace: a per-frame loop allocates nothing after its first call (DESIGN.md, "No
// allocation per frame"), and the descriptors equal the plain call's. A program of its own
// (tests/CMakeLists.txt, tests/alloc/): it replaces the global operator new to count.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <iostream>
#include <new>
#include <random>
#include <vector>
#include <vigil/core/image.hpp>
#include <vigil/learn/hog.hpp>

// Under AddressSanitizer the sanitizer's allocator owns operator new (replacing it mixes the two
// allocators: alloc-dealloc-mismatch at exit), so there the counts are not taken; the descriptors
// are still compared.
#if defined(__SANITIZE_ADDRESS__)
#define VIGIL_COUNT_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VIGIL_COUNT_ALLOCATIONS 0
#endif
#endif
#ifndef VIGIL_COUNT_ALLOCATIONS
#define VIGIL_COUNT_ALLOCATIONS 1
#endif

namespace {
std::atomic<long> allocations{0};
}  // namespace

#if VIGIL_COUNT_ALLOCATIONS
void* operator new(std::size_t n) {
    ++allocations;
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif

using namespace vigil;

TEST_CASE("hog_workspace: no allocation after the first call, descriptors equal the plain call's") {
    if (!VIGIL_COUNT_ALLOCATIONS) std::cout << "SKIPPED: allocation counts under AddressSanitizer (descriptors still compared)\n";
    image<gray8> frame(320, 240);
    std::mt19937 rng(12);
    for (int y = 0; y < frame.height(); ++y)
        for (int x = 0; x < frame.width(); ++x) frame(x, y) = static_cast<gray8>(rng() % 256);
    for (const hog_parameters& p : {hog_parameters::opencv({64, 128}), hog_parameters::opencv({64, 128}, true),
                                    hog_parameters::book({64, 64})}) {
        const hog h(p);
        hog_workspace workspace;
        std::vector<float> out, inside(h.descriptor_size());
        const auto window = [&](int x, int y) { return sub(frame.cview(), rect<int>{x, y, p.window.width, p.window.height}); };
        const long fresh = allocations.load();
        h.compute(window(0, 0), out, workspace);  // the first call sizes the workspace and `out`
        CHECK((!VIGIL_COUNT_ALLOCATIONS || allocations.load() - fresh >= 5));   // out, the votes, three rows: the counter counts
        h.compute(frame.cview(), point<int>{8, 8}, inside, workspace);
        for (int k = 1; k < 6; ++k) {
            const int x = 16 * k, y = 8 * k;
            const long before = allocations.load();
            h.compute(window(x, y), out, workspace);
            h.compute(frame.cview(), point<int>{x + 3, y + 5}, inside, workspace);
            const long during = allocations.load() - before;
            CHECK(during == 0);
            // Truth: the plain forms, each with a fresh workspace (the same arithmetic, no history).
            CHECK(out == h.compute(window(x, y)));
            std::vector<float> plain(h.descriptor_size());
            h.compute(frame.cview(), point<int>{x + 3, y + 5}, plain);
            CHECK(inside == plain);
        }
        CHECK(workspace.capacity_bytes() >= std::size_t(p.window.width) * std::size_t(p.window.height) * 12);
    }
}
