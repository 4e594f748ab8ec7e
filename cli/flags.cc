#include "cli/flags.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <thread>

#include "cli/run/output.h"
#include "core/io/memory.h"

namespace camx::cli {

namespace {

// The progress line on stderr: episodes done / total, agent-steps/s, elapsed, ETA; redrawn in
// place on a terminal, every 10 s otherwise.
class ProgressLine {
 public:
  ProgressLine(const EngineProgress& p, int64_t total, std::string unit)
      : p_(p), total_(total), tty_(isatty(STDERR_FILENO) != 0), unit_(std::move(unit)) {
    thread_ = std::thread([this] { loop(); });
  }
  ~ProgressLine() {
    done_ = true;
    thread_.join();
    print(true);
  }

 private:
  void loop() {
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
  void print(bool final) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const int64_t done = p_.cases_done.load();
    const double rate = el > 0 ? static_cast<double>(p_.agent_steps.load()) / el : 0.0;
    const double eta =
        done > 0 ? el * static_cast<double>(total_ - done) / static_cast<double>(done) : NAN;
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s %lld/%lld  %.0f agent-steps/s  elapsed %s  ETA %s",
                  unit_.c_str(), static_cast<long long>(done), static_cast<long long>(total_), rate,
                  run::human_time(el).c_str(), final ? "0s" : run::human_time(eta).c_str());
    if (tty_)
      std::cerr << "\r" << buf << "\033[K" << (final ? "\n" : "") << std::flush;
    else
      std::cerr << buf << "\n";
  }

  const EngineProgress& p_;
  int64_t total_;
  bool tty_;
  std::string unit_;
  std::atomic<bool> done_{false};
  std::thread thread_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

std::atomic<bool>* g_stop = nullptr;

extern "C" void on_interrupt(int) {
  if (g_stop) g_stop->store(true);
  // a second Ctrl-C ends the process at once
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

}  // namespace

std::string flag_name(const char* key) {
  std::string f = key;
  for (char& c : f) c = c == '_' ? '-' : c;
  return f;
}

int parse_or_exit(cxxopts::Options& opts, const char* name, int argc, char** argv,
                  cxxopts::ParseResult& r) {
  try {
    r = opts.parse(argc, argv);
  } catch (const cxxopts::exceptions::exception& e) {
    std::cerr << "camx " << name << ": " << e.what() << "\n(run 'camx " << name
              << " --help' for the flags)\n";
    return 2;
  }
  if (r.count("help")) {
    std::cout << opts.help() << "\n";
    return -1;
  }
  if (!r.unmatched().empty()) {
    std::cerr << "camx " << name << ": unexpected argument '" << r.unmatched().front() << "'\n";
    return 2;
  }
  if (r.count("max-memory")) {
    auto cap = parse_memory_size(r["max-memory"].as<std::string>());
    if (!cap) return fail(name, "--max-memory: " + cap.error().message);
    set_memory_cap(*cap);
  }
  return 0;
}

void add_memory_flag(cxxopts::OptionAdder& add) {
  add("max-memory",
      "refuse to start when the run's memory estimate exceeds SIZE (e.g. 8G; default: the "
      "available memory)",
      cxxopts::value<std::string>(), "SIZE");
}

int fail(const char* name, const std::string& message, int code) {
  std::cerr << "camx " << name << ": " << message << "\n";
  return code;
}

void add_frame_flags(cxxopts::OptionAdder& add) {
  add("width", "frame width in pixels, even (default 1280)", cxxopts::value<std::string>());
  add("height", "frame height in pixels, even (default 720)", cxxopts::value<std::string>());
  add("fps", "video frames per second (default 10)", cxxopts::value<std::string>());
  add("top-down", "draw 3-D worlds (drone) top-down");
}

void take_frame_flags(const cxxopts::ParseResult& r, render::FrameOptions& o) {
  o.width = take_or(r, "width", o.width);
  o.height = take_or(r, "height", o.height);
  o.fps = take_or(r, "fps", o.fps);
  o.top_down = r.count("top-down") > 0;
}

Terminal::Terminal(const char* name, bool quiet, bool interruptible)
    : name_(name), interruptible_(interruptible) {
  const std::string who = "camx " + name_ + ": ";
  if (!quiet) {
    hooks_.note = [who](const std::string& s) { std::cerr << who << s << "\n"; };
    hooks_.watch = [](const EngineProgress& p, int64_t total, const std::string& unit) {
      return std::shared_ptr<void>(std::make_shared<ProgressLine>(p, total, unit));
    };
    const bool tty = isatty(STDERR_FILENO) != 0;
    hooks_.frames = [who, tty](int done, int total) {
      if (tty) {
        std::fprintf(stderr, "\r%sframe %d/%d", who.c_str(), done, total);
        if (done == total) std::fprintf(stderr, "\n");
      } else if (done == total || (total >= 10 && done % (total / 10) == 0)) {
        std::fprintf(stderr, "%sframe %d/%d\n", who.c_str(), done, total);
      }
    };
    // training: redrawn in place on a terminal (at most twice a second, the line ended at
    // validations and at the end), a line every 10 s otherwise
    auto last = std::make_shared<double>(-1e9);
    const auto t0 = std::chrono::steady_clock::now();
    hooks_.status = [tty, last, t0](const std::string& text, bool end_line) {
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!end_line && el - *last < (tty ? 0.5 : 10.0)) return;
      *last = el;
      if (tty)
        std::cerr << "\r" << text << "\033[K" << (end_line ? "\n" : "") << std::flush;
      else
        std::cerr << text << "\n";
    };
  }
  hooks_.warning = [who](const std::string& s) { std::cerr << who << s << "\n"; };
  hooks_.progress = &progress_;
  if (!interruptible_) return;
  g_stop = &progress_.stop;
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
}

Terminal::~Terminal() {
  if (!interruptible_) return;
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  g_stop = nullptr;
}

int Terminal::finish(const run::RunStatus& status, const std::string& report) const {
  std::cout << report << std::flush;
  if (!status.ok()) std::cerr << "camx " << name_ << ": " << status.message << "\n";
  return status.code;
}

}  // namespace camx::cli
