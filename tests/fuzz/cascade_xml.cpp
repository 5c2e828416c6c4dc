// Fuzz target: the OpenCV cascade XML loader (new and old format), its try_ and throwing forms
// (which must agree). A cascade that loads must also be safe to run: it is evaluated over a small
// fixed image.
#include <vigil/haar/load.hpp>

#include "fuzz_target.hpp"
#include "run_cascade.hpp"

VIGIL_FUZZ_TARGET({
    const auto c = vigil_fuzz::agree(vigil::try_parse_cascade(input, "fuzz input"),
                                     [&] { return vigil::parse_cascade(input, "fuzz input"); });
    if (c) vigil_fuzz::run_cascade(*c);
})
