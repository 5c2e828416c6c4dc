// A second frame of discernment beside the vehicle frame of Table 7.1, for the compile-fail tests
// that mix frames: the lane a vehicle is in.
#pragma once

#include <array>
#include <string_view>
#include <vigil/fusion/dempster_shafer.hpp>

enum class lane { left, ego, right };
struct lane_frame {
    using hypothesis = lane;
    static constexpr std::array<std::string_view, 3> names{"left", "ego", "right"};
};
