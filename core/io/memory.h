// What a run may use of the machine's memory, and the check every run makes of its estimate
// before it starts: the machine's available memory (MemAvailable of /proc/meminfo, or the
// memory cgroup's limit less its use when that is lower), or a lower cap (--max-memory).
#pragma once

#include <cstdint>
#include <string>

#include "core/base/result.h"

namespace camx {

// what the process takes before any run: its code, the libraries, the worker pool
inline constexpr uint64_t kProcessBytes = 96ull << 20;

// the available memory in bytes (0: unknown)
uint64_t available_memory();

// the process-wide cap a run's estimate is held to besides the available memory (0: none)
void set_memory_cap(uint64_t bytes);
uint64_t memory_cap();

// "512M", "8G", "1.5GiB", "100000" (bytes) => bytes; K, M, G, T are powers of 1024
Result<uint64_t> parse_memory_size(const std::string& text);

// 1536 => "1.5 KiB"
std::string memory_text(uint64_t bytes);

// An estimate of a run's memory against the cap and the available memory: Ok, or "needs about
// 23.4 GiB (what), more than the 20.1 GiB available; advice"
Status check_memory(uint64_t estimate, const std::string& what, const std::string& advice);

// saturating a * b for estimates that must not wrap
inline uint64_t mul_sat(uint64_t a, uint64_t b) {
  return a != 0 && b > UINT64_MAX / a ? UINT64_MAX : a * b;
}
inline uint64_t add_sat(uint64_t a, uint64_t b) { return a > UINT64_MAX - b ? UINT64_MAX : a + b; }

}  // namespace camx
