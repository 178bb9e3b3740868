// Every large C++ allocation of the `curv` process (the mesh, its topology, the curvature field,
// the reader's and writers' buffers) is advised onto transparent huge pages before its first
// touch. A hint only: no value changes, a no-op where THP is off. Measured reason: on the
// project's virtual machines a first-touch 4 KiB page fault costs ~20 us, so on a 1M-vertex mesh
// the page faults of a fast estimator's run cost about as much as its arithmetic
// (docs/performance.md). The memory is malloc's, so the library's default operator delete frees
// it; the matching deletes are defined here too, and the nothrow forms (left to the C++ library,
// under AddressSanitizer they are the sanitizer's operator new, whose blocks it then sees freed by
// the free() below: alloc-dealloc-mismatch, in std::stable_sort's buffer and in libLLVM). The
// aligned forms are left to the C++ library with their own deletes.
#include "huge_pages.h"

#include "curv/core/huge_pages.h"

#include <malloc.h>

#include <climits>
#include <cstddef>
#include <cstdlib>
#include <new>

void* operator new(std::size_t bytes) {
  void* p = std::malloc(bytes == 0 ? 1 : bytes);
  if (p == nullptr) throw std::bad_alloc();
  curv::detail::advise_huge(p, bytes);
  return p;
}
void* operator new[](std::size_t bytes) { return ::operator new(bytes); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void* operator new(std::size_t bytes, const std::nothrow_t&) noexcept {
  return std::malloc(bytes == 0 ? 1 : bytes);
}
void* operator new[](std::size_t bytes, const std::nothrow_t& t) noexcept { return ::operator new(bytes, t); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

void curv::app::use_memory_policy() {
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, INT_MAX);
}
