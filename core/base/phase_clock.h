// Wall-clock seconds per named phase of a computation (a trainer's rollouts, updates,
// validations), for the bench's breakdown. Timing only: nothing a result depends on reads it.
#pragma once

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace camx {

class PhaseClock {
 public:
  using Phases = std::vector<std::pair<std::string, double>>;
  // runs f, adding its wall time to the phase (phases keep the order of their first use)
  template <class F>
  decltype(auto) time(const char* phase, F&& f) {
    const auto start = std::chrono::steady_clock::now();
    struct Stop {
      PhaseClock& clock;
      const char* phase;
      std::chrono::steady_clock::time_point start;
      ~Stop() {
        clock.add(phase, std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                             .count());
      }
    } stop{*this, phase, start};
    return f();
  }
  void add(const std::string& phase, double seconds);
  // every phase added to this clock's
  void add(const Phases& other);
  const Phases& phases() const { return phases_; }
  double total() const;
  // the seconds of one phase (0 when it never ran)
  double seconds(const std::string& phase) const;
  // floating-point operations of the matrix products the timed phases ran (where counted)
  void add_flops(double flops) { flops_ += flops; }
  double flops() const { return flops_; }

 private:
  Phases phases_;
  double flops_ = 0;
};

}  // namespace camx
