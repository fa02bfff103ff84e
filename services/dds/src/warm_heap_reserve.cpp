#include "warm_heap_reserve.hpp"

#include <algorithm>
#include <cstdlib>
#include <mutex>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace tactex::dds::detail {
namespace {

constexpr std::size_t kPage = 4096;

// once per process: large blocks from the arenas (not mmap, which unmaps on
// free) and no trimming of the freed top, so a refilled block stays resident
void ConfigureMallocOnce() {
#if defined(__GLIBC__)
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest; fixes the threshold
    mallopt(M_TRIM_THRESHOLD, 128 << 20);
  });
#endif
}

}  // namespace

WarmHeapReserve::WarmHeapReserve(std::size_t min_bytes) : min_bytes_(min_bytes) {
  if (min_bytes_ > 0) ConfigureMallocOnce();
}

void WarmHeapReserve::Refill(std::size_t next_payload_bytes) {
  if (min_bytes_ == 0) return;
  const std::size_t bytes = std::max(min_bytes_, next_payload_bytes + next_payload_bytes / 4);
  auto* p = static_cast<char*>(std::malloc(bytes));
  if (!p) return;
  // one volatile store per page faults it in; the compiler may not drop them
  volatile char* v = p;
  for (std::size_t i = 0; i < bytes; i += kPage) v[i] = 0;
  std::free(p);
}

}  // namespace tactex::dds::detail
