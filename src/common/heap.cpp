#include "common/heap.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace ps1x {

void KeepLargeBuffersInHeap() {
#if defined(__GLIBC__)
  // 256 MB: above any frame ps1x allocates (8192x8192 RGBA32F is 1 GB and still mapped).
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
}

}  // namespace ps1x
