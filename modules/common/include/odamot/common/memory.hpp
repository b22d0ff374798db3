#pragma once

namespace odamot {

// Makes the C library keep freed memory for reuse instead of returning it to
// the kernel. A frame allocates the same few large buffers every time (the
// network's input blob, the flow field, the descriptor matrices: megabytes
// each); above glibc's default thresholds each is mapped and unmapped per
// frame, so every frame faults its pages in again and the kernel clears them:
// about 6 % of odamot-run's CPU with the ConvNet profile (docs/benchmarks.md).
// With this, a process's resident memory stays at its high-water mark. Called
// once at the start of odamot-run and of each node; changes no result.
void keepFreedMemoryForReuse();

}  // namespace odamot
