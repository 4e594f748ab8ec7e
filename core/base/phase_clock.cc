#include "core/base/phase_clock.h"

namespace camx {

void PhaseClock::add(const std::string& phase, double seconds) {
  for (auto& [name, s] : phases_)
    if (name == phase) {
      s += seconds;
      return;
    }
  phases_.emplace_back(phase, seconds);
}

void PhaseClock::add(const Phases& other) {
  for (const auto& [name, s] : other) add(name, s);
}

double PhaseClock::seconds(const std::string& phase) const {
  for (const auto& [name, s] : phases_)
    if (name == phase) return s;
  return 0;
}

double PhaseClock::total() const {
  double t = 0;
  for (const auto& p : phases_) t += p.second;
  return t;
}

}  // namespace camx
