// Frame-sized buffers (4 MB at 512x512) are allocated and freed on every run. glibc serves
// blocks above its mmap threshold with fresh mappings, and the page faults of a fresh 4 MB
// mapping cost more than the GL copy into it (about 10 ms on the virtual machines this project
// is measured on, against 0.2 ms for the copy). Raising the mmap and trim thresholds keeps such
// blocks in the heap for reuse. Process-wide, so only a program's main() calls it (the ps1x
// CLI, the benchmark harness); a no-op where the C library is not glibc.
#pragma once

namespace ps1x {

void KeepLargeBuffersInHeap();

}  // namespace ps1x
