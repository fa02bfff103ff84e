#pragma once
// Private: resident free heap memory for the next large Fast DDS payload.
#include <cstddef>

namespace tactex::dds::detail {

/// On this VM a first touch of fresh memory costs ~3.5 ms per MB (page
/// faults), so a 10^5-point result written into a fresh payload takes ~11 ms
/// in write() alone. Fast DDS 2.9 allocates each retained result's payload
/// itself (no payload-pool hook in the DDS API), with glibc malloc, in the
/// thread that calls write(). `Refill` touches and frees a block in the
/// calling thread's malloc arena, so that allocation finds resident pages;
/// call it from the writing thread after a write, off the delivery path.
/// glibc-specific; without glibc it only costs the touch.
class WarmHeapReserve {
 public:
  /// `min_bytes` 0 disables the reserve (and leaves malloc's settings alone).
  explicit WarmHeapReserve(std::size_t min_bytes);
  /// Keeps max(min_bytes, 1.25 * next_payload_bytes) resident and free.
  void Refill(std::size_t next_payload_bytes = 0);
  std::size_t min_bytes() const { return min_bytes_; }

 private:
  std::size_t min_bytes_;
};

}  // namespace tactex::dds::detail
