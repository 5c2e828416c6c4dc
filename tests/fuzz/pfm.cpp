// Fuzz target: the PFM (portable float map) reader used for ground-truth disparities, its try_ and
// throwing forms (which must agree).
#include <vigil/io/pfm.hpp>

#include "fuzz_target.hpp"

VIGIL_FUZZ_TARGET({
    (void)vigil_fuzz::agree(vigil::try_parse_pfm(input, "fuzz input"), [&] { return vigil::parse_pfm(input, "fuzz input"); });
})
