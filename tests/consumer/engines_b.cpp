// Second translation unit: a one-stage cascade that every textured window passes (min_neighbors 0
// keeps the raw windows), and the EPnP error of the same known pose as engines_a.cpp.
#include <cstdio>
#include <string>
#include <vector>
#include <vigil/core/image.hpp>
#include <vigil/geometry/epnp.hpp>
#include <vigil/haar/detect.hpp>
#include <vigil/haar/load.hpp>

#include "engines.hpp"

std::string detect_report() {
    const vigil::cascade c = vigil::parse_cascade(R"(<?xml version="1.0"?>
<opencv_storage>
<cascade type_id="opencv-cascade-classifier"><stageType>BOOST</stageType>
  <featureType>HAAR</featureType>
  <height>8</height>
  <width>8</width>
  <stageParams><maxWeakCount>1</maxWeakCount></stageParams>
  <featureParams><maxCatCount>0</maxCatCount></featureParams>
  <stageNum>1</stageNum>
  <stages>
    <_>
      <maxWeakCount>1</maxWeakCount>
      <stageThreshold>-0.5</stageThreshold>
      <weakClassifiers>
        <_><internalNodes>0 -1 0 0.</internalNodes>
          <leafValues>-1. 1.</leafValues></_></weakClassifiers></_></stages>
  <features>
    <_><rects><_>0 0 8 4 -1.</_><_>0 4 8 4 2.</_></rects></_></features></cascade>
</opencv_storage>
)");
    vigil::image<vigil::gray8> img(40, 30);
    for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 40; ++x) img(x, y) = static_cast<vigil::gray8>((x * 37 + y * y * 11) % 256);
    vigil::detect_params p;
    p.min_neighbors = 0;
    const std::vector<vigil::detection> found = vigil::detect(c, img.view(), p);
    std::string out = "detections " + std::to_string(found.size()) + ":";
    for (const vigil::detection& d : found)
        out += " " + std::to_string(d.box.x) + "," + std::to_string(d.box.y) + "," + std::to_string(d.box.width);
    // the other engine from this translation unit too
    const std::vector<vigil::vec3> object{{{0, 0, 0}}, {{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}, {{1, 1, 0.5}}};
    std::vector<vigil::vec2> pixels;
    const vigil::intrinsics camera{800, 780, 320, 240, 0};
    const vigil::extrinsics pose{vigil::mat3::identity(), vigil::vec3{{0, 0, 4}}};
    for (const vigil::vec3& q : object) pixels.push_back(vigil::project(camera, pose, q));
    const auto r = vigil::try_solve_epnp(object, pixels, camera);
    char text[80];
    std::snprintf(text, sizeof text, "\nsecond pose: %s, z = %.9f\n", r ? "solved" : "failed", r ? r->translation[2] : 0.0);
    return out + text;
}
