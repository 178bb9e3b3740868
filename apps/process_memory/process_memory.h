#pragma once
// The `curv` command's memory policy (huge_pages.cpp), shared with curv_bench's children so that
// they measure what `curv estimate` costs: large allocations advised onto transparent huge pages
// (the replaced operator new, linked in with huge_pages.cpp), large blocks from the heap and
// freed memory kept there for reuse (use_memory_policy, called first thing in main).

namespace curv::app {

//! Large blocks from the heap, and freed memory kept for reuse instead of returned to the system:
//! a 1M-vertex run allocates and frees several hundred MB (file buffer, topology, work arrays),
//! and on the project's virtual machines every fresh page costs a page fault and a clear
//! (docs/performance.md). The peak resident memory stays that of the live data plus the heap's
//! fragmentation (measured +2-4% at 1M vertices).
void use_memory_policy();

}  // namespace curv::app
