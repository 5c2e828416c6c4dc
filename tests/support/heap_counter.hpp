// Counts every heap allocation of a test program: the replaceable global operator new in all its
// forms (and the matching deletes, so that no runtime pairs one of ours with one of its own).
// Include it in exactly ONE translation unit of a test program; the others declare
// heap_allocations() themselves or include "heap_counter_api.hpp".
//
// ThreadSanitizer links its own operator new/delete into the program (a second definition: a link
// error), so under TSan nothing is replaced, counting() is false and the tests that count skip
// their checks; vigil's TSan stage runs only the [parallel] test cases anyway.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

#include "heap_counter_api.hpp"

#if VIGIL_TEST_COUNTS_HEAP
namespace {
std::atomic<long> counted_allocations{0};
void* counted_malloc(std::size_t size) noexcept {
    ++counted_allocations;
    return std::malloc(size == 0 ? 1 : size);
}
void* counted_or_throw(std::size_t size) {
    if (void* p = counted_malloc(size)) return p;
    throw std::bad_alloc();
}
}  // namespace
long vigil_test::heap_allocations() noexcept { return counted_allocations.load(); }
// Not inlined: g++ would otherwise see free() applied to what it takes for the built-in operator
// new (-Wmismatched-new-delete).
[[gnu::noinline]] void* operator new(std::size_t size) { return counted_or_throw(size); }
[[gnu::noinline]] void* operator new[](std::size_t size) { return counted_or_throw(size); }
[[gnu::noinline]] void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_malloc(size); }
[[gnu::noinline]] void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted_malloc(size); }
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#else
long vigil_test::heap_allocations() noexcept { return 0; }
#endif
