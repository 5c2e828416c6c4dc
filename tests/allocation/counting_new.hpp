// tests/allocation: a program of its own (vigil_test_allocation) whose global operator new counts
// the allocations of the calling thread, so that a test can show that a per-frame call allocates
// nothing once its workspace is sized (DESIGN.md, "No allocation per frame").
#pragma once

#include <cstddef>

namespace vigil_test {

/// Allocations (operator new of any form) made so far by the calling thread.
std::size_t allocations() noexcept;

}  // namespace vigil_test
