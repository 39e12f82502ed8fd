// Large allocations on transparent huge pages.
//
// Opening a mesh of a million cells allocates a few hundred megabytes in arrays that are written
// once, front to back (the reader's arrays, VTK's, the evaluation's). With 4 KiB pages every first
// touch of a page is a fault; on the virtual machines this runs on, those faults were a fifth of
// the time from launch to the first picture. Debian's kernel hands out 2 MiB pages only where a
// program asks (transparent_hugepage=madvise), and glibc asks only under the environment variable
// GLIBC_TUNABLES=glibc.malloc.hugetlb=1, which has to be set before the process starts.
//
// This file, linked into the executables, interposes malloc, calloc and realloc: each forwards to
// glibc's own allocator (the chunks are glibc's, so glibc's free, memalign and the rest work with
// them unchanged) and asks for huge pages on the 2 MiB-aligned inside of every block of 8 MiB or
// more before it is touched. A refused madvise (no THP in the kernel) changes nothing.
// Not built with the sanitizers, which interpose malloc themselves.
#include <sys/mman.h>

#include <cerrno>
#include <cstddef>
#include <cstdint>

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* block, std::size_t size);
}

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kThreshold = std::size_t{8} << 20;

void* advise(void* block, std::size_t size) {
  if (block && size >= kThreshold) {
    const auto begin = (reinterpret_cast<std::uintptr_t>(block) + kHugePage - 1) & ~(kHugePage - 1);
    const auto end = (reinterpret_cast<std::uintptr_t>(block) + size) & ~(kHugePage - 1);
    if (end > begin) {
      const int saved = errno;  // a refused request (no THP) must not show through malloc's errno
      madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
      errno = saved;
    }
  }
  return block;
}

}  // namespace

extern "C" {

void* malloc(std::size_t size) { return advise(__libc_malloc(size), size); }

void* calloc(std::size_t count, std::size_t size) {
  // glibc's calloc of a fresh mapping does not touch its pages; the overflow check is glibc's.
  void* block = __libc_calloc(count, size);
  if (block && size && count <= SIZE_MAX / size) advise(block, count * size);
  return block;
}

void* realloc(void* block, std::size_t size) { return advise(__libc_realloc(block, size), size); }

}  // extern "C"
