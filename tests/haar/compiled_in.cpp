// The cascade compiled into the binary by tools/cascade_to_header (generated at build time by the
// block at the end of tests/CMakeLists.txt): a constexpr cascade_view over constexpr tables, a
// cascade in ROM. It equals the loaded XML value for value and detects
// exactly what the loaded cascade and OpenCV detect, on real images (built without a heap:
// tests/allocation/haar.cpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <vigil/haar.hpp>

#include "test_data.hpp"
#include "rom_cascade.hpp"
#if VIGIL_HAVE_OPENCV
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/objdetect.hpp>
#endif

#if VIGIL_HAVE_COMPILED_CASCADE && VIGIL_HAVE_OPENCV
namespace compiled = vigil_test::compiled;
using vigil_test::view_of_tables;

TEST_CASE("compiled-in cascade: a constexpr view equal to the loaded XML") {
    using namespace vigil;
    // A constant: the compiler built it, no code runs for it.
    static_assert(compiled::view.window == extent<int>{24, 24});
    static_assert(compiled::view.stages.size() == 25 && compiled::view.stump_based());
    static_assert(compiled::view.kind == feature_kind::haar && compiled::view.feature_count() == 2913);

    const cascade_view rom = view_of_tables();  // without a heap: tests/allocation/haar.cpp
    const cascade copy = cascade_from_tables(rom);

    const cascade loaded = load_cascade(VIGIL_COMPILED_CASCADE_XML);
    CHECK(rom == compiled::view);
    CHECK(rom == cascade_view(loaded));  // value for value, every table
    CHECK(copy == loaded);
    CHECK(compiled::make() == loaded);
    CHECK_NOTHROW(validate(rom, "rom"));
}

TEST_CASE("compiled-in cascade: the ROM view detects what the loaded XML and OpenCV detect") {
    using namespace vigil;
    const cascade loaded = load_cascade(VIGIL_COMPILED_CASCADE_XML);
    cv::CascadeClassifier theirs(VIGIL_COMPILED_CASCADE_XML);
    cv::setNumThreads(1);
    int images = 0;
    bool found = false;
    for (const char* file : {"yale_faces_original/pgm/03_normal.pgm", "dlib_faces_landmarks/2008_002470.jpg",
                             "dlib_faces_landmarks/2009_004587.jpg"}) {
        const auto photo = vigil_test::data_file(file);
        if (!photo) continue;
        const cv::Mat grey = cv::imread(photo->string(), cv::IMREAD_GRAYSCALE);
        REQUIRE_FALSE(grey.empty());
        ++images;
        const image_view<const gray8> view(grey.data, grey.cols, grey.rows, byte_stride(grey.step));
        for (const int neighbours : {0, 3}) {
            detect_params p;
            p.min_neighbors = neighbours;
            const auto from_rom = detect(compiled::view, view, p);
            INFO(file << " min_neighbors " << neighbours);
            CHECK(from_rom == detect(loaded, view, p));  // boxes, neighbour counts and scores, in order
            std::vector<cv::Rect> r;
            std::vector<int> n;
            theirs.detectMultiScale(grey, r, n, 1.1, neighbours, 0);
            std::vector<std::array<int, 5>> ours, opencv;
            for (const auto& d : from_rom) ours.push_back({d.box.x, d.box.y, d.box.width, d.box.height, d.neighbors});
            for (std::size_t i = 0; i < r.size(); ++i) opencv.push_back({r[i].x, r[i].y, r[i].width, r[i].height, n[i]});
            std::sort(ours.begin(), ours.end());
            std::sort(opencv.begin(), opencv.end());
            CHECK(ours == opencv);
            found = found || !ours.empty();
        }
    }
    if (images == 0) vigil_test::skipped("no face photos in the data folder");
    else CHECK(found);
}
#else
TEST_CASE("compiled-in cascade") { vigil_test::skipped("no compiled-in cascade (tools off, opencv-data or OpenCV missing)"); }
#endif
