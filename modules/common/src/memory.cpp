#include "odamot/common/memory.hpp"

#include <malloc.h>

namespace odamot {

void keepFreedMemoryForReuse() {
  // Blocks up to 256 MiB come from the heap, which is trimmed only when 1 GiB
  // at its top is free.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

}  // namespace odamot
