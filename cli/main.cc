// camx: the command-line entry point, a table of the subcommands (cli/commands.h).
#include <malloc.h>

#include <iostream>
#include <string>

#include "cli/commands.h"

namespace {

struct Command {
  const char* name;
  int (*main)(int, char**);
  const char* usage;  // the lines of `camx --help`
};

const Command kCommands[] = {
    {"eval", camx::cli::eval_main,
     "  eval [SCENARIO.yaml] [flags]   evaluate a CAM or a baseline, write episodes.csv and "
     "summary.csv\n"
     "                                 (--video FILE: and an MP4 of one case)\n"},
    {"train", camx::cli::train_main,
     "  train CONFIG.yaml --out DIR [--resume]\n"
     "                                 train a CAM (Algorithm 1): model.safetensors (best\n"
     "                                 validation), checkpoints, train_log.csv\n"},
    {"sweep", camx::cli::sweep_main,
     "  sweep FILE.yaml [--out DIR] [--shard i/n] [--force]\n"
     "                                 run a scenario sweep (resumable, shardable)\n"},
    {"check", camx::cli::check_main,
     "  check FILE.yaml                validate a sweep file without running it\n"},
    {"merge", camx::cli::merge_main,
     "  merge DIR... --out DIR         combine shard directories of one sweep\n"},
    {"plot", camx::cli::plot_main,
     "  plot DIR [--out FIGURE.png]    a sweep's safety rate and reward versus agents\n"},
    {"landscape", camx::cli::landscape_main,
     "  landscape SCENARIO.yaml --out FILE.png [--case K --step T --agent I]\n"
     "                                 phi of one agent over a 2-D slice, as a 3-D surface\n"},
    {"render", camx::cli::render_main,
     "  render EPISODE.json|SCENARIO.yaml --video FILE | --frames DIR\n"
     "                                 draw one episode as an MP4 video or PNG frames\n"},
    {"calibrate", camx::cli::calibrate_main,
     "  calibrate MODEL [--suite FILE] [--out DIR]\n"
     "                                 choose a CAM's threshold over a suite of settings\n"},
    {"bench", camx::cli::bench_main,
     "  bench [--json] [--quick] [--only SECTIONS]\n"
     "                                 performance figures measured in one run\n"},
    {"keys", camx::cli::keys_main,
     "  keys [scenario|sweep|train]    every key of camx's files, as Markdown tables\n"},
};

std::string usage() {
  std::string u = "usage: camx <command> [options]\n\ncommands:\n";
  for (const Command& c : kCommands) u += c.usage;
  u += "  version                        print the version\n"
       "\n"
       "run 'camx <command> --help' for the flags of a command\n";
  return u;
}

}  // namespace

int main(int argc, char** argv) {
  // glibc serves large blocks with mmap and returns them at once; the trainer's per-update
  // matrices then page-fault on every allocation. Keep freed memory in the process instead.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  if (argc < 2) {
    std::cerr << usage();
    return 2;
  }
  const std::string cmd = argv[1];
  for (const Command& c : kCommands)
    if (cmd == c.name) return c.main(argc - 1, argv + 1);
  if (cmd == "version" || cmd == "--version") {
    std::cout << "camx " << CAMX_VERSION << "\n";
    return 0;
  }
  if (cmd == "-h" || cmd == "--help" || cmd == "help") {
    std::cout << usage();
    return 0;
  }
  std::cerr << "camx: unknown command '" << cmd << "'\n" << usage();
  return 2;
}
