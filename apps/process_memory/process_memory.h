#pragma once
//! \file
//! The memory policy of a `curv` process: the `curv` command and curv_bench's children (which
//! link this library so that they measure what `curv estimate` costs). It is the process's, not
//! the library's: libcurv works with any allocator and its results do not depend on this one.
//!
//! What it does, and why (all measured on the project's virtual machines, where a first-touch
//! 4 KiB page fault costs ~20 us and a page the guest has not touched recently a host fault,
//! ~1.5 ms per MB):
//! - Every large C++ allocation (the mesh, its topology, the curvature field, the reader's and
//!   writers' buffers) is advised onto transparent huge pages before its first touch, by the
//!   replaced global operator new of process_memory.cpp (curv::detail::advise_huge). A hint only:
//!   no value changes, a no-op where THP is off. On a 1M-vertex mesh the page faults of a fast
//!   estimator's run otherwise cost about as much as its arithmetic.
//! - Large blocks come from the heap, and freed memory is kept there for reuse instead of being
//!   returned to the system (use_policy): a 1M-vertex run allocates and frees several hundred MB
//!   (file buffer, topology, work arrays), and every fresh page costs a page fault and a clear.
//!   The peak resident memory stays that of the live data plus the heap's fragmentation
//!   (measured +2-4% at 1M vertices).
//! - Before the outputs are written, the heap's free pages (the topology and the estimator's work
//!   arrays, ~300 MB at 1M vertices) are handed back to the kernel (release_free_memory), so that
//!   the page cache of the new files reuses them instead of fresh ones.
//!
//! What it means for the code that runs under it: a freed block is reused only by allocations
//! that fit in it, and never leaves the process until release_free_memory. So an array replaced
//! by a larger one is cheaper reused in place than freed: rusinkiewicz's face tensors share one
//! face-sized array with the face derivative tensors that overwrite them, where a second array
//! would not even reuse the first one's place.
//!
//! Linking: the replacement operator new and use_policy are one object file of the static library
//! curv_process_memory, so calling use_policy (first thing in main) is what brings the
//! replacement into the executable.

namespace curv::process_memory {

//! Large blocks from the heap (no mmap) and freed memory kept for reuse (no trimming). Call first
//! thing in main, before any large allocation.
void use_policy();

//! Hands the heap's free pages back to the kernel (malloc_trim): after the estimate, before the
//! outputs are written; from there on only the output buffers are allocated.
void release_free_memory();

}  // namespace curv::process_memory
