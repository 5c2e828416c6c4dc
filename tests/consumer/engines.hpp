// The two translation units of the engines consumer: both call solve_epnp and detect, as a program
// that uses them in several places does. Built against vigil::compiled (the engines compiled once)
// and header-only; the two programs must print the same.
#pragma once

#include <string>

std::string pose_report();    // engines_a.cpp: EPnP of a known pose, and the raw detection count
std::string detect_report();  // engines_b.cpp: every raw detection of a tiny cascade, and an EPnP check
