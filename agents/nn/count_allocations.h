#pragma once
// Test support: counts every heap allocation of the executable that includes this header (in
// exactly one of its files) by interposing glibc's malloc family; operator new, Eigen's aligned
// allocator, Box2D's and Bullet's allocators all end here. For steady-state tests.

#include <atomic>
#include <cstddef>

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
}

namespace ocean::testing {
inline std::atomic<long> g_allocations{0};
/// Heap allocations so far.
inline long allocations() {
  return g_allocations.load();
}
}  // namespace ocean::testing

extern "C" {
void* malloc(size_t n) noexcept {
  ocean::testing::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t size) noexcept {
  ocean::testing::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t n) noexcept {
  ocean::testing::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void* memalign(size_t align, size_t n) noexcept {
  ocean::testing::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(align, n);
}
void* aligned_alloc(size_t align, size_t n) noexcept {
  return memalign(align, n);
}
int posix_memalign(void** out, size_t align, size_t n) noexcept {
  *out = memalign(align, n);
  return *out ? 0 : 12;  // ENOMEM
}
}
