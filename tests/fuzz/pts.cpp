// Fuzz target: the .pts landmark reader, its try_ and throwing forms (which must agree).
#include <vigil/io/pts.hpp>

#include "fuzz_target.hpp"

VIGIL_FUZZ_TARGET({
    const auto points = vigil_fuzz::agree(vigil::try_parse_pts(input, "fuzz input"),
                                          [&] { return vigil::parse_pts(input, "fuzz input"); });
    if (points && points->size() > vigil::pts_max_points) __builtin_trap();  // the reader promised a bound
})
