// camx: the command-line entry point. This is the only file that includes cxxopts.
#include <cxxopts.hpp>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <iostream>
#include <string>

#include "cli/eval.h"

namespace {

const char* kUsage =
    "usage: camx <command> [options]\n"
    "\n"
    "commands:\n"
    "  eval [SCENARIO.yaml] [flags]   evaluate a CAM or a baseline, write episodes.csv and "
    "summary.csv\n"
    "  version                        print the version\n"
    "\n"
    "run 'camx <command> --help' for the flags of a command\n";

struct FlagError {
  std::string message;
};

void take(const cxxopts::ParseResult& r, const char* name, std::optional<std::string>& out) {
  if (r.count(name)) out = r[name].as<std::string>();
}

// numbers are parsed here, not by cxxopts, so that a bad value names its flag
template <class T>
void take(const cxxopts::ParseResult& r, const char* name, std::optional<T>& out) {
  if (!r.count(name)) return;
  const std::string text = r[name].as<std::string>();
  const char* what = std::is_floating_point_v<T> ? "a number"
                     : std::is_signed_v<T>       ? "an integer"
                                                 : "a non-negative integer";
  try {
    size_t used = 0;
    if constexpr (std::is_floating_point_v<T>) {
      out = std::stod(text, &used);
    } else if constexpr (std::is_signed_v<T>) {
      const long long v = std::stoll(text, &used);
      if (v < std::numeric_limits<T>::min() || v > std::numeric_limits<T>::max()) throw std::out_of_range(text);
      out = static_cast<T>(v);
    } else {
      if (!text.empty() && text[0] == '-') throw std::invalid_argument(text);
      out = static_cast<T>(std::stoull(text, &used));
    }
    if (used != text.size()) throw std::invalid_argument(text);
  } catch (const std::logic_error&) {
    throw FlagError{std::string("--") + name + ": expected " + what + ", got '" + text + "'"};
  }
}

int eval_main(int argc, char** argv) {
  cxxopts::Options opts("camx eval", "Evaluate a CAM on generated scenes.");
  opts.positional_help("[SCENARIO.yaml]");
  opts.add_options()
    ("scenario", "scenario YAML file (flags override its keys)", cxxopts::value<std::string>())
    ("env", "environment (car)", cxxopts::value<std::string>())
    ("setting", "train, static, dynamic or mixed", cxxopts::value<std::string>())
    ("agents", "number of agents", cxxopts::value<std::string>())
    ("obstacles", "static setting: at least this many obstacles", cxxopts::value<std::string>())
    ("size", "map side, overrides the setting's", cxxopts::value<std::string>())
    ("density", "obstacle candidates per unit area, overrides the setting's", cxxopts::value<std::string>())
    ("cases", "number of episodes (case seeds seed .. seed+cases-1)", cxxopts::value<std::string>())
    ("seed", "base case seed", cxxopts::value<std::string>())
    ("method", "cam, cam-nodecomp or greedy", cxxopts::value<std::string>())
    ("model", "CAM model file (.safetensors)", cxxopts::value<std::string>())
    ("candidates", "candidate actions per agent and step", cxxopts::value<std::string>())
    ("max-steps", "step limit per episode", cxxopts::value<std::string>())
    ("threads", "worker threads (0: all cores)", cxxopts::value<std::string>())
    ("out", "output directory", cxxopts::value<std::string>())
    ("quiet", "no progress line")
    ("h,help", "show this help");
  opts.parse_positional({"scenario"});
  cxxopts::ParseResult r;
  try {
    r = opts.parse(argc, argv);
  } catch (const cxxopts::exceptions::exception& e) {
    std::cerr << "camx eval: " << e.what() << "\n(run 'camx eval --help' for the flags)\n";
    return 2;
  }
  if (r.count("help")) {
    std::cout << opts.help() << "\n";
    return 0;
  }
  if (!r.unmatched().empty()) {
    std::cerr << "camx eval: unexpected argument '" << r.unmatched().front() << "'\n";
    return 2;
  }
  camx::cli::EvalArgs a;
  try {
    take(r, "scenario", a.scenario);
    take(r, "env", a.env);
    take(r, "setting", a.setting);
    take(r, "agents", a.agents);
    take(r, "obstacles", a.obstacles);
    take(r, "size", a.size);
    take(r, "density", a.density);
    take(r, "cases", a.cases);
    take(r, "seed", a.seed);
    take(r, "method", a.method);
    take(r, "model", a.model);
    take(r, "candidates", a.candidates);
    take(r, "max-steps", a.max_steps);
    take(r, "threads", a.threads);
    take(r, "out", a.out);
  } catch (const FlagError& e) {
    std::cerr << "camx eval: " << e.message << "\n";
    return 2;
  }
  a.quiet = r.count("quiet") > 0;
  return camx::cli::run_eval(a);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string cmd = argv[1];
  if (cmd == "eval") return eval_main(argc - 1, argv + 1);
  if (cmd == "version" || cmd == "--version") {
    std::cout << "camx " << CAMX_VERSION << "\n";
    return 0;
  }
  if (cmd == "-h" || cmd == "--help" || cmd == "help") {
    std::cout << kUsage;
    return 0;
  }
  std::cerr << "camx: unknown command '" << cmd << "'\n" << kUsage;
  return 2;
}
