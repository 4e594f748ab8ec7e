// `camx keys [scenario|sweep|train]`: every key of camx's files, as Markdown tables
// (cli/run/key_reference.h).
#include <iostream>

#include "cli/commands.h"
#include "cli/flags.h"
#include "cli/run/key_reference.h"

namespace camx::cli {

int keys_main(int argc, char** argv) {
  cxxopts::Options opts("camx keys",
                        "Every key of scenario, sweep and training files: its value, default "
                        "and meaning, as Markdown tables.");
  opts.positional_help("[scenario|sweep|train]");
  opts.add_options()("kind", "one kind of file: scenario, sweep or train (default all three)",
                     cxxopts::value<std::string>())("h,help", "show this help");
  opts.parse_positional({"kind"});
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "keys", argc, argv, r)) return code < 0 ? 0 : code;
  const std::string kind = r.count("kind") ? r["kind"].as<std::string>() : "";
  const std::string text = run::key_reference(kind);
  if (text.empty())
    return fail("keys", "unknown kind of file '" + kind + "' (expected scenario, sweep or train)");
  std::cout << text;
  return 0;
}

}  // namespace camx::cli
