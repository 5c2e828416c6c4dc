// Tests of vigil/core/geometry.hpp: intersections by hand and the overlap ratio of Eq. 4.2.
#include <catch2/catch.hpp>

#include <sstream>
#include <vigil/core/geometry.hpp>

using namespace vigil;

TEST_CASE("rect: intersection, bounding rect, containment") {
    const rect<int> a{0, 0, 10, 10}, b{5, 5, 10, 10}, far{20, 20, 2, 2};
    CHECK(intersection(a, b) == rect<int>{5, 5, 5, 5});
    CHECK(intersection(a, far).empty());
    CHECK(bounding_rect(a, b) == rect<int>{0, 0, 15, 15});
    CHECK(a.contains(point<int>{9, 9}));
    CHECK_FALSE(a.contains(point<int>{10, 9}));
    CHECK(a.contains(rect<int>{2, 2, 8, 8}));
    CHECK_FALSE(a.contains(rect<int>{2, 2, 9, 8}));
}

TEST_CASE("overlap_ratio (Eq. 4.2): intersection over set union") {
    // 5x5 common part, union 100 + 100 - 25 = 175.
    CHECK(overlap_ratio(rect<int>{0, 0, 10, 10}, rect<int>{5, 5, 10, 10}) == Approx(25.0 / 175.0));
    CHECK(overlap_ratio(rect<int>{0, 0, 10, 10}, rect<int>{0, 0, 10, 10}) == 1.0);
    CHECK(overlap_ratio(rect<int>{0, 0, 10, 10}, rect<int>{0, 0, 10, 8}) == Approx(0.8));  // the book's t
    CHECK(overlap_ratio(rect<int>{0, 0, 4, 4}, rect<int>{10, 10, 4, 4}) == 0.0);
    CHECK(overlap_ratio(rect<int>{}, rect<int>{}) == 0.0);
    static_assert(overlap_ratio(rect<int>{0, 0, 2, 2}, rect<int>{1, 0, 2, 2}) == 2.0 / 6.0);
}

TEST_CASE("geometry: printing") {
    std::ostringstream os;
    os << rect<int>{1, 2, 3, 4} << ' ' << point<int>{5, 6} << ' ' << extent<int>{7, 8};
    CHECK(os.str() == "[1, 2, 3x4] (5, 6) 7x8");
    // the operators are templates on the stream (geometry.hpp needs only <iosfwd>): wide streams too
    std::wostringstream wide;
    wide << rect<double>{0.5, 1, 2, 3};
    CHECK(wide.str() == L"[0.5, 1, 2x3]");
}
