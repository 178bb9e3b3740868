// The policy of process_memory.h. The replaced operator new returns malloc's memory, so the C++
// library's default operator delete would free it; the matching deletes are defined here too, and
// the nothrow forms (left to the C++ library, under AddressSanitizer they are the sanitizer's
// operator new, whose blocks it then sees freed by the free() below: alloc-dealloc-mismatch, in
// std::stable_sort's buffer and in libLLVM). The aligned forms are left to the C++ library with
// their own deletes.
#include "process_memory.h"

#include "curv/core/huge_page_hint.h"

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
void* operator new[](std::size_t bytes, const std::nothrow_t& t) noexcept {
  return ::operator new(bytes, t);
}
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

void curv::process_memory::use_policy() {
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, INT_MAX);
}

void curv::process_memory::release_free_memory() { ::malloc_trim(0); }
