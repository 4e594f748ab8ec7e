#include "core/io/memory.h"

#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace camx {

namespace {

std::atomic<uint64_t> g_cap{0};

// a cgroup v2 file holding a number of bytes ("max": none)
uint64_t cgroup_value(const char* path) {
  std::ifstream in(path);
  std::string v;
  if (!(in >> v) || v == "max") return 0;
  return std::strtoull(v.c_str(), nullptr, 10);
}

}  // namespace

uint64_t available_memory() {
  uint64_t avail = 0;
  std::ifstream in("/proc/meminfo");
  std::string key;
  uint64_t kb = 0;
  std::string unit;
  while (in >> key >> kb) {
    std::getline(in, unit);
    if (key == "MemAvailable:") {
      avail = kb * 1024;
      break;
    }
  }
  const uint64_t limit = cgroup_value("/sys/fs/cgroup/memory.max");
  if (limit > 0) {
    const uint64_t used = cgroup_value("/sys/fs/cgroup/memory.current");
    const uint64_t left = limit > used ? limit - used : 0;
    if (avail == 0 || left < avail) avail = left;
  }
  return avail;
}

void set_memory_cap(uint64_t bytes) { g_cap.store(bytes); }
uint64_t memory_cap() { return g_cap.load(); }

Result<uint64_t> parse_memory_size(const std::string& text) {
  const char* s = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || !std::isfinite(v) || v <= 0)
    return Error{"'" + text + "' is not a memory size (e.g. 512M, 8G, 1.5GiB)"};
  std::string unit(end);
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  double scale = 1;
  if (unit.empty() || unit == "B")
    scale = 1;
  else if (unit == "K" || unit == "KB" || unit == "KIB")
    scale = 1024.0;
  else if (unit == "M" || unit == "MB" || unit == "MIB")
    scale = 1024.0 * 1024;
  else if (unit == "G" || unit == "GB" || unit == "GIB")
    scale = 1024.0 * 1024 * 1024;
  else if (unit == "T" || unit == "TB" || unit == "TIB")
    scale = 1024.0 * 1024 * 1024 * 1024;
  else
    return Error{"'" + text + "': unknown unit '" + std::string(end) + "' (K, M, G or T)"};
  const double bytes = v * scale;
  if (bytes < 1 || bytes > 1e18) return Error{"'" + text + "' is out of range"};
  return static_cast<uint64_t>(bytes);
}

std::string memory_text(uint64_t n) {
  char buf[32];
  const double d = static_cast<double>(n);
  if (n >= (1ull << 40))
    std::snprintf(buf, sizeof buf, "%.1f TiB", d / (1ull << 40));
  else if (n >= (1ull << 30))
    std::snprintf(buf, sizeof buf, "%.1f GiB", d / (1ull << 30));
  else if (n >= (1ull << 20))
    std::snprintf(buf, sizeof buf, "%.1f MiB", d / (1ull << 20));
  else if (n >= (1ull << 10))
    std::snprintf(buf, sizeof buf, "%.1f KiB", d / (1ull << 10));
  else
    std::snprintf(buf, sizeof buf, "%llu bytes", static_cast<unsigned long long>(n));
  return buf;
}

Status check_memory(uint64_t estimate, const std::string& what, const std::string& advice) {
  const uint64_t cap = memory_cap(), avail = available_memory();
  const bool capped = cap > 0 && (avail == 0 || cap < avail);
  const uint64_t limit = capped ? cap : avail;
  if (limit == 0 || estimate <= limit) return Ok{};
  std::string text =
      (estimate == UINT64_MAX ? std::string("more than 16 EiB") : "about " + memory_text(estimate));
  return Error{"needs " + text + " (" + what + "), more than the " + memory_text(limit) +
               (capped ? " --max-memory allows" : " of memory available") + "; " + advice};
}

}  // namespace camx
