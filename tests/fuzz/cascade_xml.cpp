// Fuzz target: the OpenCV cascade XML loader (new and old format). A cascade that loads must
// also be safe to run: it is evaluated over a small fixed image.
#include <vigil/haar/load.hpp>

#include "fuzz_target.hpp"
#include "run_cascade.hpp"

VIGIL_FUZZ_TARGET({ vigil_fuzz::run_cascade(vigil::parse_cascade(input, "fuzz input")); })
