// The test programs' heap counter (defined by heap_counter.hpp in one translation unit).
#pragma once

#if defined(__SANITIZE_THREAD__)
#define VIGIL_TEST_COUNTS_HEAP 0
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define VIGIL_TEST_COUNTS_HEAP 0
#endif
#endif
#ifndef VIGIL_TEST_COUNTS_HEAP
#define VIGIL_TEST_COUNTS_HEAP 1
#endif

namespace vigil_test {
/// Heap allocations (operator new, every form) since the program started; 0 under TSan.
long heap_allocations() noexcept;
/// Whether heap_allocations() counts (false under ThreadSanitizer).
inline constexpr bool counting_heap = VIGIL_TEST_COUNTS_HEAP != 0;
}  // namespace vigil_test
