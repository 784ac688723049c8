// Counting replacements of global operator new and of malloc's family, for the tests that check
// that a hot path does not allocate. Include it in exactly one translation unit of a test
// executable of its own (the replacements are program-wide), after every other header, never under
// a sanitizer build's tests of other kinds: AddressSanitizer owns malloc there, and only operator
// new is counted.
//
// belay_test::count(f) runs f() and returns the allocations it made; belay_test::counting and
// belay_test::allocations allow counting across a longer stretch (pause it around code that may
// allocate, such as a test's own bookkeeping).
#pragma once

#include <cstdlib>
#include <new>

namespace belay_test {
inline bool counting = false;
inline long allocations = 0;
inline void note() {
  if (counting) ++allocations;
}
}  // namespace belay_test

// GCC sees new's malloc and delete's free inlined into the same caller and warns of a mismatch
// that the replacement makes consistent.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

void* operator new(std::size_t n) {
  belay_test::note();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void* operator new(std::size_t n, std::align_val_t a) {
  belay_test::note();
  if (void* p =
          std::aligned_alloc(static_cast<std::size_t>(a), (n + static_cast<std::size_t>(a) - 1) &
                                                              ~(static_cast<std::size_t>(a) - 1)))
    return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return operator new(n, a);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

// malloc's family, forwarded to glibc's own. Not under a sanitizer, which owns malloc: there only
// operator new is counted.
#if defined(__SANITIZE_ADDRESS__)
#define BELAY_TEST_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BELAY_TEST_COUNT_MALLOC 0
#endif
#endif
#ifndef BELAY_TEST_COUNT_MALLOC
#define BELAY_TEST_COUNT_MALLOC 1
#endif
#if BELAY_TEST_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* malloc(std::size_t n) {
  belay_test::note();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t s) {
  belay_test::note();
  return __libc_calloc(n, s);
}
void* realloc(void* p, std::size_t n) {
  belay_test::note();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  belay_test::note();
  return __libc_memalign(a, n);
}
void* memalign(std::size_t a, std::size_t n) {
  belay_test::note();
  return __libc_memalign(a, n);
}
int posix_memalign(void** p, std::size_t a, std::size_t n) {
  belay_test::note();
  *p = __libc_memalign(a, n);
  return *p ? 0 : 12;  // ENOMEM
}
}
#endif

namespace belay_test {
// Allocations made by f().
template <class F>
long count(F&& f) {
  allocations = 0;
  counting = true;
  f();
  counting = false;
  return allocations;
}
}  // namespace belay_test
