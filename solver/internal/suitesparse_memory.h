// SuiteSparse's memory, 64-byte aligned: the dense kernels that CHOLMOD and SPQR call (the
// machine's BLAS) then see the same alignment in every run, so a solve gives the same bits
// whatever the heap looked like before it (docs/DECISIONS.md D53).
#pragma once

namespace sailtraj::internal {

// Points SuiteSparse_config's malloc/calloc/realloc/free at 64-byte aligned versions. Called
// by every backend before its first SuiteSparse call; idempotent and thread safe.
void UseAlignedSuiteSparseMemory();

}  // namespace sailtraj::internal
