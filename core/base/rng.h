// Counter-based random streams.
//
// Every stream is keyed by (seed, case, agent, step, purpose) and produces the same numbers
// whichever thread draws them and in whatever order streams are created, so results do not
// depend on thread count or on how work is split.
#pragma once

#include <cmath>
#include <cstdint>

namespace camx {

// what a stream is used for; part of its key so that streams never overlap
enum class StreamPurpose : uint64_t {
  kScene = 1,
  kCandidates = 2,
  kDecompose = 3,
  kExplore = 4,
  kTrain = 5,
  kValidation = 6,
};

inline uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

class Stream {
 public:
  Stream(uint64_t seed, uint64_t case_id, uint64_t agent, uint64_t step, StreamPurpose purpose) {
    uint64_t k = splitmix64(seed);
    k = splitmix64(k ^ case_id);
    k = splitmix64(k ^ agent);
    k = splitmix64(k ^ step);
    key_ = splitmix64(k ^ static_cast<uint64_t>(purpose));
  }

  // the i-th 64-bit value of the stream is a pure function of (key, i)
  uint64_t next() { return splitmix64(key_ + 0xD1B54A32D192ED03ull * (counter_++)); }

  // uniform in [0, 1) with 24 random bits (exact in float)
  float uniform() { return static_cast<float>(next() >> 40) * 0x1.0p-24f; }
  // uniform in [0, 1) with 53 random bits
  double uniform_double() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // uniform in [lo, hi)
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
  // standard normal (Box-Muller on two uniforms of 53 bits)
  double normal() {
    const double u1 = 1.0 - uniform_double(), u2 = uniform_double();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  // uniform integer in [0, n), n > 0 (multiply-shift; the bias is below 2^-32 for n < 2^32)
  uint32_t below(uint32_t n) {
    return static_cast<uint32_t>(((next() >> 32) * static_cast<uint64_t>(n)) >> 32);
  }

 private:
  uint64_t key_ = 0;
  uint64_t counter_ = 0;
};

}  // namespace camx
