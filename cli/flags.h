// What every camx subcommand shares at the command line: flag values parsed so that a bad one
// names its flag, help and unknown-argument handling, and the terminal's side of a run's hooks
// (notes and warnings on stderr, the progress line, frame counts, the exit code). This and
// the command files are the only code that includes cxxopts.
#pragma once

#include <cxxopts.hpp>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "cli/run/hooks.h"
#include "core/io/scenario.h"
#include "render/swarm_view.h"

namespace camx::cli {

struct FlagError {
  std::string message;
};

// the flag of a scenario key: max_steps => max-steps
std::string flag_name(const char* key);

// values are parsed here, not by cxxopts, so that a bad value names its flag
template <class T>
void take(const cxxopts::ParseResult& r, const std::string& name, std::optional<T>& out) {
  if (!r.count(name)) return;
  const std::string text = r[name].as<std::string>();
  if constexpr (std::is_same_v<T, std::string>) {
    out = text;
  } else if constexpr (std::is_same_v<T, bool>) {
    // YAML's words (a scenario file says the same)
    if (text == "true" || text == "yes" || text == "on")
      out = true;
    else if (text == "false" || text == "no" || text == "off")
      out = false;
    else
      throw FlagError{"--" + name + ": expected true or false, got '" + text + "'"};
  } else {
    try {
      size_t used = 0;
      if constexpr (std::is_floating_point_v<T>) {
        out = std::stod(text, &used);
      } else if constexpr (std::is_signed_v<T>) {
        const long long v = std::stoll(text, &used);
        if (v < std::numeric_limits<T>::min() || v > std::numeric_limits<T>::max()) {
          throw std::out_of_range(text);
        }
        out = static_cast<T>(v);
      } else {
        if (!text.empty() && text[0] == '-') throw std::invalid_argument(text);
        out = static_cast<T>(std::stoull(text, &used));
      }
      if (used != text.size()) throw std::invalid_argument(text);
    } catch (const std::logic_error&) {
      throw FlagError{"--" + name + ": expected " + camx::expected_kind<T>() + ", got '" + text +
                      "'"};
    }
  }
}

// a flag with a default
template <class T>
T take_or(const cxxopts::ParseResult& r, const std::string& name, T fallback) {
  std::optional<T> v;
  take(r, name, v);
  return v.value_or(fallback);
}

// parses argv for one subcommand => 0 to go on, -1 help shown (exit 0), else the exit code
int parse_or_exit(cxxopts::Options& opts, const char* name, int argc, char** argv,
                  cxxopts::ParseResult& r);

// `camx <name>: <message>` on stderr => code
int fail(const char* name, const std::string& message, int code = 2);

// --max-memory SIZE: the cap of the run's memory estimate (parse_or_exit applies it)
void add_memory_flag(cxxopts::OptionAdder& add);

// --width, --height, --fps, --top-down of rendered frames
void add_frame_flags(cxxopts::OptionAdder& add);
void take_frame_flags(const cxxopts::ParseResult& r, render::FrameOptions& o);

// A run's hooks on a terminal: notes (unless quiet) and warnings on stderr as "camx <name>: ...",
// the progress line and frame counts (unless quiet), training status lines. For a run that
// stops on its flag (interruptible), SIGINT and SIGTERM set it while the Terminal lives (a
// second one ends the process).
class Terminal {
 public:
  Terminal(const char* name, bool quiet, bool interruptible = false);
  ~Terminal();
  const run::RunHooks& hooks() const { return hooks_; }
  // prints the report on stdout, or the failure on stderr => the exit code
  int finish(const run::RunStatus& status, const std::string& report) const;

 private:
  std::string name_;
  bool interruptible_;
  EngineProgress progress_;
  run::RunHooks hooks_;
};

}  // namespace camx::cli
