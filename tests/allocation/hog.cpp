// hog_workspace: a per-frame loop allocates nothing after its first call (DESIGN.md, "No
// allocation per frame"), and the descriptors equal the plain call's (counting_new.hpp counts).
#include <catch2/catch.hpp>

#include <random>
#include <vector>
#include <vigil/core/image.hpp>
#include <vigil/learn/hog.hpp>

#include "counting_new.hpp"

using vigil_test::allocations;

using namespace vigil;

TEST_CASE("hog_workspace: no allocation after the first call, descriptors equal the plain call's") {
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
        const std::size_t fresh = allocations();
        h.compute(window(0, 0), out, workspace);  // the first call sizes the workspace and `out`
        CHECK(allocations() - fresh >= 5);   // out, the votes, three rows: the counter counts
        h.compute(frame.cview(), point<int>{8, 8}, inside, workspace);
        for (int k = 1; k < 6; ++k) {
            const int x = 16 * k, y = 8 * k;
            const std::size_t before = allocations();
            h.compute(window(x, y), out, workspace);
            h.compute(frame.cview(), point<int>{x + 3, y + 5}, inside, workspace);
            const std::size_t during = allocations() - before;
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
