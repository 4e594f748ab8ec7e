#include "cli/common.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

namespace camx::cli {

namespace fs = std::filesystem;

bool write_atomic(const fs::path& path, const std::string& text, std::string& err) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      err = tmp.string() + ": write failed";
      return false;
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    err = path.string() + ": " + ec.message();
    return false;
  }
  return true;
}

std::string human_time(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

std::string fmt6(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

ProgressLine::ProgressLine(const EngineProgress& p, int64_t total, bool enabled, std::string unit)
    : p_(p),
      total_(total),
      enabled_(enabled),
      tty_(isatty(STDERR_FILENO) != 0),
      unit_(std::move(unit)) {
  if (enabled_) thread_ = std::thread([this] { loop(); });
}

void ProgressLine::stop() {
  if (!thread_.joinable()) return;
  done_ = true;
  thread_.join();
  print(true);
}

void ProgressLine::loop() {
  const auto period = std::chrono::milliseconds(tty_ ? 500 : 10000);
  auto next = std::chrono::steady_clock::now() + period;
  while (!done_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (std::chrono::steady_clock::now() >= next) {
      print(false);
      next += period;
    }
  }
}

void ProgressLine::print(bool final) {
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  const int64_t done = p_.cases_done.load();
  const double rate = el > 0 ? static_cast<double>(p_.agent_steps.load()) / el : 0.0;
  const double eta =
      done > 0 ? el * static_cast<double>(total_ - done) / static_cast<double>(done) : NAN;
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s %lld/%lld  %.0f agent-steps/s  elapsed %s  ETA %s",
                unit_.c_str(), static_cast<long long>(done), static_cast<long long>(total_), rate,
                human_time(el).c_str(), final ? "0s" : human_time(eta).c_str());
  if (tty_)
    std::cerr << "\r" << buf << "\033[K" << (final ? "\n" : "") << std::flush;
  else
    std::cerr << buf << "\n";
}

std::function<void(int, int)> frame_progress(const std::string& who, bool quiet) {
  if (quiet) return {};
  const bool tty = isatty(2) != 0;
  return [who, tty](int done, int total) {
    if (tty) {
      std::fprintf(stderr, "\r%s: frame %d/%d", who.c_str(), done, total);
      if (done == total) std::fprintf(stderr, "\n");
    } else if (done == total || (total >= 10 && done % (total / 10) == 0)) {
      std::fprintf(stderr, "%s: frame %d/%d\n", who.c_str(), done, total);
    }
  };
}

}  // namespace camx::cli
