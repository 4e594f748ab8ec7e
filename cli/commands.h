// The camx subcommands: each file cli/<command>.cc owns its flags and its main, parses the flags,
// makes one call into the run library (cli/run/) and prints what it returns.
#pragma once

namespace camx::cli {

int eval_main(int argc, char** argv);
int train_main(int argc, char** argv);
int sweep_main(int argc, char** argv);
int check_main(int argc, char** argv);
int merge_main(int argc, char** argv);
int plot_main(int argc, char** argv);
int landscape_main(int argc, char** argv);
int render_main(int argc, char** argv);
int bench_main(int argc, char** argv);
int keys_main(int argc, char** argv);
int calibrate_main(int argc, char** argv);

}  // namespace camx::cli
