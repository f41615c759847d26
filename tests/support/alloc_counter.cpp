#include "support/alloc_counter.hpp"

#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
// Under AddressSanitizer (the asan preset, CMakePresets.json) the heap belongs to ASan's
// allocator: interposing malloc here would take every allocation away from its checks
// (and hand memory ASan allocated, e.g. by strdup, to glibc's free). Its allocation hook
// instead sees every allocation (malloc family, operator new) of the thread that makes it,
// so the counts, and the "no allocation in hot loops" checks, are the same.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*)(const volatile void*, std::size_t),
                                                         void (*)(const volatile void*));

namespace {
thread_local std::size_t gAllocations = 0;
void onMalloc(const volatile void*, std::size_t) { ++gAllocations; }
void onFree(const volatile void*) {}
// Installed before main; without them every count would read 0 and every check pass.
[[maybe_unused]] const bool gHooksInstalled = [] {
  if (__sanitizer_install_malloc_and_free_hooks(onMalloc, onFree) == 0) std::abort();
  return true;
}();
}  // namespace

std::size_t romrl::test::allocationCount() noexcept { return gAllocations; }
#else

// Every heap allocation is counted where it reaches the C allocator: the malloc family is
// interposed here (forwarding to glibc's own entry points), so Eigen's and Simbody's
// allocations, which call std::malloc directly, count as well as operator new's (below,
// which allocates through malloc / aligned_alloc and so is counted there).
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*) noexcept;
}

namespace {
thread_local std::size_t gAllocations = 0;
}  // namespace

extern "C" {
void* malloc(std::size_t n) noexcept {
  ++gAllocations;
  return __libc_malloc(n);
}
void* calloc(std::size_t count, std::size_t n) noexcept {
  ++gAllocations;
  return __libc_calloc(count, n);
}
void* realloc(void* p, std::size_t n) noexcept {
  ++gAllocations;
  return __libc_realloc(p, n);
}
void free(void* p) noexcept { __libc_free(p); }
void* aligned_alloc(std::size_t align, std::size_t n) noexcept {
  ++gAllocations;
  return __libc_memalign(align, n);
}
void* memalign(std::size_t align, std::size_t n) noexcept {
  ++gAllocations;
  return __libc_memalign(align, n);
}
int posix_memalign(void** p, std::size_t align, std::size_t n) noexcept {
  ++gAllocations;
  *p = __libc_memalign(align, n);
  return *p ? 0 : 12;  // ENOMEM
}
}

namespace {
void* countedAlloc(std::size_t size, std::size_t align) {
  if (size == 0) size = 1;
  void* p = align > alignof(std::max_align_t) ? std::aligned_alloc(align, (size + align - 1) / align * align)
                                              : std::malloc(size);
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

std::size_t romrl::test::allocationCount() noexcept { return gAllocations; }

void* operator new(std::size_t n) { return countedAlloc(n, alignof(std::max_align_t)); }
void* operator new[](std::size_t n) { return countedAlloc(n, alignof(std::max_align_t)); }
void* operator new(std::size_t n, std::align_val_t a) { return countedAlloc(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return countedAlloc(n, static_cast<std::size_t>(a)); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try { return countedAlloc(n, alignof(std::max_align_t)); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try { return countedAlloc(n, alignof(std::max_align_t)); } catch (...) { return nullptr; }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#endif  // __SANITIZE_ADDRESS__
