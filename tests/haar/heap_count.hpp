// The heap allocations of the whole test program vigil_test_haar, counted by its replaceable global
// operator new (tests/haar/heap_count.cpp): for the tests that prove a code path allocates nothing
// (a compiled-in cascade view, a detector's second frame).
#pragma once

namespace vigil_test {

/// The number of operator new calls (every form) so far, in all threads.
long heap_allocations() noexcept;

}  // namespace vigil_test
