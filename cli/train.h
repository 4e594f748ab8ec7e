// `camx train CONFIG.yaml --out DIR [--resume]`: train a CAM with Algorithm 1.
#pragma once

#include <optional>
#include <string>

namespace camx::cli {

struct TrainArgs {
  std::string config;
  std::string out;
  std::optional<int> episodes, threads;  // override the config's
  bool resume = false;                   // continue the run in `out` from its last checkpoint
  bool force = false;                    // start over in an `out` that holds a run
  bool quiet = false;
};

int run_train(const TrainArgs& args);

// "episodes 400/14000  5.9 episodes/s  unsafe ...  ETA 2306s"
std::string train_progress_text(int episode, int episodes, double rate, double unsafe,
                                double success, double loss, double lr);
// the progress line on stderr: redrawn in place on a terminal (the line ended at validations
// and at the end), one line each otherwise
void print_train_progress(const std::string& text, bool tty, bool end_line);

}  // namespace camx::cli
