#include "sailtraj/solver/internal/suitesparse_memory.h"

#include <SuiteSparse_config.h>
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <unordered_map>

namespace sailtraj::internal {
namespace {

constexpr size_t kAlignment = 64;
// Blocks of at least this size are mapped pages of our own (page aligned, so 64-byte
// aligned), kept for reuse when freed: their placement then never depends on glibc's
// adaptive mmap threshold, and a design's repeated factorizations reuse warm pages instead of
// faulting fresh ones in (D54).
constexpr size_t kLargeBlock = size_t{1} << 20;
// Freed large blocks kept for reuse, at most this many bytes in all; beyond it they are
// unmapped, largest first.
constexpr size_t kSpareBytes = size_t{256} << 20;

size_t PageRounded(size_t size) {
  static const size_t page = static_cast<size_t>(sysconf(_SC_PAGESIZE));
  return (size + page - 1) / page * page;
}

// The large blocks: live ones (pointer -> mapped bytes) and freed ones kept for reuse.
// Never destroyed: SuiteSparse objects with static lifetime may be freed after main.
struct LargeBlocks {
  std::mutex mutex;
  std::unordered_map<void*, size_t> live;
  std::multimap<size_t, void*> spare;
  size_t spare_bytes = 0;
};
LargeBlocks& Large() {
  static LargeBlocks* blocks = new LargeBlocks;
  return *blocks;
}

// A large block of at least `size` bytes, zeroed when `zero` is set (fresh pages already are).
void* TakeLarge(size_t size, bool zero) {
  const size_t bytes = PageRounded(size);
  LargeBlocks& b = Large();
  {
    std::lock_guard<std::mutex> lock(b.mutex);
    // The smallest spare block that fits and wastes at most half of itself.
    const auto it = b.spare.lower_bound(bytes);
    if (it != b.spare.end() && it->first / 2 <= bytes) {
      void* p = it->second;
      const size_t mapped = it->first;
      b.spare.erase(it);
      b.spare_bytes -= mapped;
      b.live.emplace(p, mapped);
      if (zero) std::memset(p, 0, size);
      return p;
    }
  }
  void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) return nullptr;
  std::lock_guard<std::mutex> lock(b.mutex);
  b.live.emplace(p, bytes);
  return p;
}

void* AlignedMalloc(size_t size) {
  if (size >= kLargeBlock) return TakeLarge(size, false);
  void* p = nullptr;
  return posix_memalign(&p, kAlignment, size == 0 ? 1 : size) == 0 ? p : nullptr;
}

void* AlignedCalloc(size_t count, size_t size) {
  if (size != 0 && count > static_cast<size_t>(-1) / size) return nullptr;
  const size_t n = count * size;
  if (n >= kLargeBlock) return TakeLarge(n, true);
  void* p = AlignedMalloc(n);
  if (p) std::memset(p, 0, n);
  return p;
}

// Frees a block of either kind; blocks from before the switch (plain malloc) too.
void AlignedFree(void* p) {
  if (!p) return;
  LargeBlocks& b = Large();
  std::unique_lock<std::mutex> lock(b.mutex);
  const auto it = b.live.find(p);
  if (it == b.live.end()) {
    lock.unlock();
    std::free(p);
    return;
  }
  b.spare.emplace(it->second, p);
  b.spare_bytes += it->second;
  b.live.erase(it);
  while (b.spare_bytes > kSpareBytes) {
    const auto largest = std::prev(b.spare.end());
    munmap(largest->second, largest->first);
    b.spare_bytes -= largest->first;
    b.spare.erase(largest);
  }
}

// realloc keeps no alignment promise, so a block changes kind or place by copying; a large
// block grows in place or by mremap (no copy).
void* AlignedRealloc(void* old, size_t size) {
  if (!old) return AlignedMalloc(size);
  if (size == 0) size = 1;
  LargeBlocks& b = Large();
  std::unique_lock<std::mutex> lock(b.mutex);
  const auto it = b.live.find(old);
  if (it != b.live.end()) {
    const size_t mapped = it->second;
    if (size <= mapped) return old;
    const size_t bytes = PageRounded(size);
    b.live.erase(it);
    lock.unlock();
    void* p = mremap(old, mapped, bytes, MREMAP_MAYMOVE);
    lock.lock();
    if (p == MAP_FAILED) {  // the old block stays valid, as realloc's contract says
      b.live.emplace(old, mapped);
      return nullptr;
    }
    b.live.emplace(p, bytes);
    return p;
  }
  lock.unlock();
  void* p = AlignedMalloc(size);
  if (!p) return nullptr;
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
    SuiteSparse_config.free_func = AlignedFree;
  });
}

}  // namespace sailtraj::internal
