// vigil/fusion.hpp — the fusion layer: Dempster-Shafer evidence combination (Chapter 7) and the
// fuzzy inference engines of Chapter 8 (compile-time and run-time Mamdani engines, FLL files,
// the book's collision-risk system). Needs nothing beyond the standard library.
#pragma once

#include "vigil/fusion/dempster_shafer.hpp"
#include "vigil/fusion/frame_of_discernment.hpp"
#include "vigil/fusion/fuzzy/collision_risk.hpp"
#include "vigil/fusion/fuzzy/defuzzifier.hpp"
#include "vigil/fusion/fuzzy/engine.hpp"
#include "vigil/fusion/fuzzy/fll.hpp"
#include "vigil/fusion/fuzzy/mamdani_operators.hpp"
#include "vigil/fusion/fuzzy/membership.hpp"
#include "vigil/fusion/fuzzy/norms.hpp"
#include "vigil/fusion/fuzzy/output_settings.hpp"
#include "vigil/fusion/fuzzy/rule.hpp"
#include "vigil/fusion/fuzzy/static_engine.hpp"
#include "vigil/fusion/fuzzy/to_engine.hpp"
#include "vigil/fusion/fuzzy/variable.hpp"
#include "vigil/fusion/mass_function.hpp"
