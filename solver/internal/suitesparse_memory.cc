#include "sailtraj/solver/internal/suitesparse_memory.h"

#include <SuiteSparse_config.h>
#include <malloc.h>

#include <cstdlib>
#include <cstring>
#include <mutex>

namespace sailtraj::internal {
namespace {

constexpr size_t kAlignment = 64;

void* AlignedMalloc(size_t size) {
  void* p = nullptr;
  return posix_memalign(&p, kAlignment, size == 0 ? 1 : size) == 0 ? p : nullptr;
}

void* AlignedCalloc(size_t count, size_t size) {
  if (size != 0 && count > static_cast<size_t>(-1) / size) return nullptr;
  void* p = AlignedMalloc(count * size);
  if (p) std::memset(p, 0, count * size);
  return p;
}

// realloc keeps no alignment promise, so a new aligned block takes the old contents.
void* AlignedRealloc(void* old, size_t size) {
  if (!old) return AlignedMalloc(size);
  void* p = AlignedMalloc(size);
  if (!p) return nullptr;  // the old block stays valid, as realloc's contract says
  const size_t old_size = malloc_usable_size(old);
  std::memcpy(p, old, old_size < size ? old_size : size);
  std::free(old);
  return p;
}

}  // namespace

void UseAlignedSuiteSparseMemory() {
  static std::once_flag once;
  std::call_once(once, [] {
    SuiteSparse_config.malloc_func = AlignedMalloc;
    SuiteSparse_config.calloc_func = AlignedCalloc;
    SuiteSparse_config.realloc_func = AlignedRealloc;
    SuiteSparse_config.free_func = std::free;
  });
}

}  // namespace sailtraj::internal
