#pragma once
//! \file
//! Mesh-sized arrays on transparent huge pages (private to curv: the topology and the
//! estimators). A hint only: it changes no value, and it is a no-op where THP is off or
//! unsupported.
//!
//! Why: on the project's virtual machines a first-touch 4 KiB page fault costs ~20 us (5 s per
//! GB), so the page faults of the mesh-sized arrays of a 1M-vertex estimate cost more than the
//! arithmetic of the fast estimators; with 2 MiB pages they cost about half as much. The hint must
//! come before the first touch, hence resize_huge and assign_huge instead of vector::resize and
//! vector::assign for the arrays that grow with the mesh.
//!
//! The arrays stay std::vector<T> with the standard allocator: several are public members
//! (CurvatureField::vertices, the MeshTopology arrays) whose type is part of the library's
//! interface, so the hint is applied where they are sized rather than carried in their type.
//!
//! The allocator around these arrays is the process's, not the library's: a program may make
//! every large operator new advise itself (the `curv` command and curv_bench do, in
//! apps/process_memory/), in which case the hint here is repeated, harmlessly. Code in libcurv
//! assumes nothing of the process's heap (whether freed memory is kept or returned): that is the
//! program's policy, described where the program sets it.
#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace curv::detail {

//! Asks for huge pages on the 2 MiB-aligned part of [p, p + bytes) (memory not yet touched).
//! Regions under 4 MiB are left alone (one may hold no aligned 2 MiB page).
inline void advise_huge(const void* p, std::size_t bytes) {
#if defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  if (bytes < 2 * kHuge) return;
  const auto b = (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const auto e = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (e > b) ::madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

//! v = n value-initialised elements in a fresh buffer advised for huge pages before the first
//! touch.
template <class T>
void resize_huge(std::vector<T>& v, std::size_t n) {
  std::vector<T>().swap(v);
  v.reserve(n);
  advise_huge(v.data(), n * sizeof(T));
  v.resize(n);
}

//! v = n copies of x, as resize_huge.
template <class T>
void assign_huge(std::vector<T>& v, std::size_t n, const T& x) {
  std::vector<T>().swap(v);
  v.reserve(n);
  advise_huge(v.data(), n * sizeof(T));
  v.assign(n, x);
}

}  // namespace curv::detail
