// Tests of vigil/haar/load.hpp (and the XML reader under it): small hand-written cascades whose
// every value is known, every cascade of Debian's opencv-data and of the shared data folders
// (window size and feature type checked against cv::CascadeClassifier), and malformed input.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vigil/haar/load.hpp>

#include "error_forms.hpp"
#include "reference.hpp"
#include "test_data.hpp"
#if VIGIL_HAVE_OPENCV
#include <opencv2/core/persistence.hpp>
#include <opencv2/objdetect.hpp>
#endif

using namespace vigil;
using Catch::Matchers::Contains;

namespace {

// A two-stage HAAR cascade, 6x4 window: stage 0 one stump, stage 1 a two-node tree.
const std::string tiny_new = R"(<?xml version="1.0"?>
<opencv_storage>
<cascade type_id="opencv-cascade-classifier"><stageType>BOOST</stageType>
  <featureType>HAAR</featureType>
  <height>4</height>
  <width>6</width>
  <stageParams><maxWeakCount>1</maxWeakCount></stageParams>
  <featureParams><maxCatCount>0</maxCatCount></featureParams>
  <stageNum>2</stageNum>
  <stages>
    <_>
      <maxWeakCount>1</maxWeakCount>
      <stageThreshold>-0.5</stageThreshold>
      <weakClassifiers>
        <_><internalNodes>0 -1 1 2.5e-01</internalNodes>
          <leafValues>-1.25 0.75</leafValues></_></weakClassifiers></_>
    <!-- stage 1 -->
    <_>
      <maxWeakCount>1</maxWeakCount>
      <stageThreshold>0.125</stageThreshold>
      <weakClassifiers>
        <_><internalNodes>1 0 0 -0.5 0 -1 1 0.5</internalNodes>
          <leafValues>1. 2. 3.</leafValues></_></weakClassifiers></_></stages>
  <features>
    <_><rects><_>0 0 6 4 -1.</_><_>0 0 3 4 2.</_></rects></_>
    <_><rects><_>2 0 2 2 -1.</_><_>3 1 1 1 2.</_></rects><tilted>1</tilted></_></features></cascade>
</opencv_storage>
)";

// The same first stage in the old haartraining format.
const std::string tiny_old = R"(<?xml version="1.0"?>
<opencv_storage>
<tiny type_id="opencv-haar-classifier">
  <size>20 20</size>
  <stages>
    <_>
      <trees>
        <_>
          <_>
            <feature><rects><_>0 0 20 10 -1.</_><_>0 5 20 5 2.</_></rects><tilted>0</tilted></feature>
            <threshold>0.0452074706554413</threshold>
            <left_val>-0.7191650867462158</left_val>
            <right_node>1</right_node></_>
          <_>
            <feature><rects><_>1 1 4 4 -1.</_><_>2 2 2 2 4.</_></rects><tilted>0</tilted></feature>
            <threshold>-0.25</threshold>
            <left_val>0.5</left_val>
            <right_val>0.75</right_val></_></_></trees>
      <stage_threshold>-1.2</stage_threshold>
      <parent>-1</parent>
      <next>-1</next></_></stages></tiny>
</opencv_storage>
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    return text.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("load: a hand-written new-format cascade, value by value") {
    const cascade c = parse_cascade(tiny_new, "tiny.xml");
    CHECK(c.kind == feature_kind::haar);
    CHECK(c.window == extent<int>{6, 4});
    REQUIRE(c.stages.size() == 2);
    // Stored thresholds are float(file value) - 1e-5f, as cv::CascadeClassifier stores them.
    CHECK(c.stages[0].threshold == -0.5f - 1e-5f);
    CHECK(c.stages[1].threshold == 0.125f - 1e-5f);
    CHECK(c.stages[1].first_tree == 1);
    REQUIRE(c.trees.size() == 2);
    CHECK(c.trees[1].node_count == 2);
    CHECK(c.trees[1].first_leaf == 2);
    REQUIRE(c.nodes.size() == 3);
    CHECK(c.nodes[0] == tree_node{1, 0.25f, 0, -1});
    CHECK(c.nodes[1] == tree_node{0, -0.5f, 1, 0});
    CHECK(c.nodes[2] == tree_node{1, 0.5f, 0, -1});
    CHECK(c.leaves == std::vector<float>{-1.25f, 0.75f, 1.f, 2.f, 3.f});
    REQUIRE(c.haar_features.size() == 2);
    CHECK(c.haar_features[0].count == 2);
    CHECK(c.haar_features[0].rects[1] == weighted_rect{{0, 0, 3, 4}, 2.f});
    CHECK_FALSE(c.haar_features[0].tilted);
    CHECK(c.haar_features[1].tilted);
    CHECK_FALSE(c.stump_based());
}

TEST_CASE("load: the old haartraining format is converted as OpenCV converts it") {
    const cascade c = parse_cascade(tiny_old, "old.xml");
    CHECK(c.window == extent<int>{20, 20});
    REQUIRE(c.stages.size() == 1);
    CHECK(c.stages[0].threshold == static_cast<float>(-1.2) - 1e-5f);
    REQUIRE(c.trees.size() == 1);
    CHECK(c.trees[0].node_count == 2);
    // Leaves in file order; a value branch is -(leaf index), a node branch the node index.
    CHECK(c.leaves == std::vector<float>{-0.7191650867462158f, 0.5f, 0.75f});
    CHECK(c.nodes[0] == tree_node{0, 0.0452074706554413f, 0, 1});
    CHECK(c.nodes[1] == tree_node{1, -0.25f, -1, -2});
    // Every node carries its own feature.
    REQUIRE(c.haar_features.size() == 2);
    CHECK(c.haar_features[1].rects[1] == weighted_rect{{2, 2, 2, 2}, 4.f});
}

TEST_CASE("load: malformed input names the element and the line") {
    SECTION("truncated file") {
        const std::string cut = tiny_new.substr(0, tiny_new.size() / 2);
        CHECK_THROWS_WITH(parse_cascade(cut, "cut.xml"), Contains("cut.xml:") && Contains("truncated"));
    }
    SECTION("empty file") { CHECK_THROWS_WITH(parse_cascade("", "empty.xml"), Contains("empty.xml:1") && Contains("no root")); }
    SECTION("mismatched end tag") {
        CHECK_THROWS_WITH(parse_cascade(replaced(tiny_new, "</stageNum>", "</stageNumber>"), "t.xml"),
                          Contains("t.xml:9") && Contains("</stageNumber> closes <stageNum>"));
    }
    SECTION("wrong element name") {
        CHECK_THROWS_WITH(parse_cascade(replaced(tiny_new, "<stages>", "<stagez>"), "t.xml"),
                          Contains("</stages> closes <stagez>"));
        CHECK_THROWS_WITH(parse_cascade(replaced(replaced(tiny_new, "<stages>", "<stagez>"), "</stages>", "</stagez>"), "t.xml"),
                          Contains("t.xml:3") && Contains("<cascade>") && Contains("missing <stages>"));
        CHECK_THROWS_WITH(parse_cascade(replaced(replaced(tiny_new, "<weakClassifiers>", "<weak>"), "</weakClassifiers>", "</weak>"), "t.xml"),
                          Contains("missing <weakClassifiers>"));
    }
    SECTION("stage threshold missing") {
        CHECK_THROWS_WITH(parse_cascade(replaced(tiny_new, "<stageThreshold>0.125</stageThreshold>", ""), "t.xml"),
                          Contains("t.xml:18") && Contains("<_>") && Contains("stage 1") && Contains("missing <stageThreshold>"));
        CHECK_THROWS_WITH(parse_cascade(replaced(tiny_old, "<stage_threshold>-1.2</stage_threshold>", ""), "o.xml"),
                          Contains("o.xml:6") && Contains("missing <stage_threshold>"));
    }
    SECTION("feature index out of range") {
        CHECK_THROWS_WITH(parse_cascade(replaced(tiny_new, "0 -1 1 2.5e-01", "0 -1 7 2.5e-01"), "t.xml"),
                          Contains("feature index 7 is out of range") && Contains("2 features"));
    }
    SECTION("not a number, wrong counts, bad values") {
        CHECK_THROWS_WITH(parse_cascade(replaced(tiny_new, "2.5e-01", "abc"), "t.xml"),
                          Contains("t.xml:15") && Contains("<internalNodes>") && Contains("'abc' is not a number"));
        CHECK_THROWS_WITH(parse_cascade(replaced(tiny_new, "-1.25 0.75", "-1.25"), "t.xml"),
                          Contains("<leafValues>") && Contains("expected 2 leaf values"));
        CHECK_THROWS_WITH(parse_cascade(replaced(tiny_new, "<stageType>BOOST", "<stageType>GAB"), "t.xml"),
                          Contains("<stageType>") && Contains("only BOOST"));
        CHECK_THROWS_WITH(parse_cascade(replaced(tiny_new, "<featureType>HAAR", "<featureType>HOG"), "t.xml"),
                          Contains("HOG is not supported"));
        CHECK_THROWS_WITH(parse_cascade(replaced(tiny_new, "0 0 3 4 2.", "0 0 9 4 2."), "t.xml"),
                          Contains("feature 0 rectangle 1") && Contains("leaves the 6x4 window"));
        CHECK_THROWS_WITH(parse_cascade(replaced(tiny_new, "<width>6</width>", "<width>0</width>"), "t.xml"),
                          Contains("window size must be positive"));
        CHECK_THROWS_WITH(parse_cascade(replaced(tiny_old, "<right_val>0.75</right_val>", ""), "o.xml"),
                          Contains("missing <right_val> or <right_node>"));
    }
    SECTION("not a cascade at all") {
        CHECK_THROWS_WITH(parse_cascade("<opencv_storage><x><y>1</y></x></opencv_storage>", "n.xml"),
                          Contains("neither an opencv-cascade-classifier"));
        CHECK_THROWS_WITH(parse_cascade("<html></html>", "n.xml"), Contains("expected <opencv_storage>"));
        CHECK_THROWS_WITH(load_cascade("/nonexistent/cascade.xml"), Contains("load_cascade: cannot open '/nonexistent/cascade.xml': no such file"));
    }
}

TEST_CASE("load: the shared malformed cascades give their full messages, thrown and returned") {
    for (const auto& c : vigil_test::cascade_error_cases()) {
        INFO(c.text);
        vigil_test::check_same_error([&] { return try_parse_cascade(c.text, "t.xml"); }, [&] { return parse_cascade(c.text, "t.xml"); },
                                     c.message);
    }
}

TEST_CASE("load: try_parse_cascade and try_load_cascade return what parse_cascade and load_cascade throw") {
    const std::pair<std::string, std::string> bad[] = {
        {tiny_new.substr(0, tiny_new.size() / 2), "truncated"},
        {"", "no root"},
        {replaced(tiny_new, "</stageNum>", "</stageNumber>"), "t.xml:9: </stageNumber> closes <stageNum>"},
        {replaced(tiny_new, "<stageThreshold>0.125</stageThreshold>", ""), "missing <stageThreshold>"},
        {replaced(tiny_new, "0 -1 1 2.5e-01", "0 -1 7 2.5e-01"), "feature index 7 is out of range"},
        {replaced(tiny_new, "2.5e-01", "abc"), "t.xml:15: <internalNodes>: 'abc' is not a number"},
        {replaced(tiny_new, "-1.25 0.75", "-1.25"), "expected 2 leaf values"},
        {replaced(tiny_old, "<right_val>0.75</right_val>", ""), "missing <right_val> or <right_node>"},
        {"<html></html>", "expected <opencv_storage>"},
    };
    for (const auto& [text, expected] : bad) {
        INFO(expected);
        vigil_test::same_failure(try_parse_cascade(text, "t.xml"), [&text = text] { return parse_cascade(text, "t.xml"); }, expected);
    }
    vigil_test::same_failure(try_load_cascade("/nonexistent/cascade.xml"), [] { return load_cascade("/nonexistent/cascade.xml"); },
                             "load_cascade: cannot open '/nonexistent/cascade.xml': no such file");
    for (const std::string& good : {tiny_new, tiny_old}) {
        const auto tried = try_parse_cascade(good, "t.xml");
        REQUIRE(tried);
        CHECK(*tried == parse_cascade(good, "t.xml"));
    }
}

#if VIGIL_HAVE_OPENCV
TEST_CASE("load: every cascade of opencv-data and of the shared data loads, like OpenCV reads it") {
    namespace fs = std::filesystem;
    std::vector<fs::path> files;
    for (const char* dir : {"/usr/share/opencv4/haarcascades", "/usr/share/opencv4/lbpcascades"})
        if (fs::is_directory(dir))
            for (const auto& e : fs::directory_iterator(dir))
                if (e.path().extension() == ".xml") files.push_back(e.path());
    if (const auto root = vigil_test::data_root())
        for (const auto& e : fs::recursive_directory_iterator(*root))
            if (e.path().extension() == ".xml" && e.path().string().find("cascade") != std::string::npos) files.push_back(e.path());
    if (files.empty()) {
        vigil_test::skipped("no cascade files (opencv-data not installed, no data folder)");
        return;
    }
    int loaded = 0;
    for (const auto& f : files) {
        INFO(f.string());
        cv::CascadeClassifier theirs;
        if (!theirs.load(f.string())) continue;  // not a cascade (e.g. a data-set annotation file)
        cascade ours;
        REQUIRE_NOTHROW(ours = load_cascade(f.string()));
        CHECK(ours.window.width == theirs.getOriginalWindowSize().width);
        CHECK(ours.window.height == theirs.getOriginalWindowSize().height);
        CHECK((ours.kind == feature_kind::haar ? 0 : 1) == theirs.getFeatureType());
        // The stage count from OpenCV's own XML reader, for the new format.
        cv::FileStorage fsr(f.string(), cv::FileStorage::READ);
        const cv::FileNode root = fsr.getFirstTopLevelNode();
        const cv::FileNode stages = root["stages"];
        CHECK(ours.stages.size() == stages.size());
        ++loaded;
    }
    std::cout << "loaded " << loaded << " cascades\n";
    CHECK(loaded >= 20);
}
#endif
