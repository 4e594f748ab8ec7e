#include "cli/run/key_reference.h"

#include <type_traits>

#include "cli/run/sweep_file.h"
#include "core/io/scenario.h"
#include "core/train/train_config.h"

namespace camx::run {

namespace {

// a table cell: '|' escaped, newlines folded
std::string cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else
      out += c == '\n' ? ' ' : c;
  }
  return out;
}

// "| a | b | c |\n" (appended piece by piece: GCC 12 misreads a chain of + on literals)
std::string row(std::initializer_list<std::string> cells) {
  std::string r = "|";
  for (const std::string& c : cells) {
    r += ' ';
    r += c;
    r += " |";
  }
  r += '\n';
  return r;
}

// `text` in code quotes, or "" for ""
std::string code(const std::string& text) { return text.empty() ? text : "`" + text + "`"; }

std::string scenario_table() {
  std::string t =
      "## Scenario files (`camx eval SCENARIO.yaml`)\n\n"
      "Each key is also a flag of `camx eval` (`--` and the key with `-` for `_`); a flag "
      "overrides the file's key. A relative `model` or `urdf` path is relative to the file.\n\n"
      "| key | value | what it sets |\n|---|---|---|\n";
  EvalOptions o;
  EvalOptions::visit(
      [&](const char* key, const char* help, auto& field) {
        using T = typename std::decay_t<decltype(field)>::value_type;
        t += row({code(key), expected_kind<T>(), cell(help)});
      },
      o);
  return t;
}

std::string sweep_table() {
  std::string t =
      "## Sweep files (`camx sweep FILE.yaml`)\n\n"
      "Nested keys are written dotted here (`grid.agents` is `agents:` under `grid:`; "
      "`models.NAME.path` is `path:` under an entry of `models:`).\n\n"
      "| key | value | what it sets |\n|---|---|---|\n";
  for (const SweepKey& k : sweep_keys())
    t += row({code(k.name), k.kind, cell(k.help)});
  return t;
}

std::string train_table() {
  std::string t =
      "## Training configs (`camx train CONFIG.yaml`)\n\n"
      "A key of one trainer (the column *trainer*) given to another method's is refused; the "
      "default is the value when the key is absent (empty: the env's or the setting's).\n\n"
      "| key | value | trainer | default | what it sets |\n|---|---|---|---|---|\n";
  const TrainFile defaults;
  for (const TrainKey& k : train_keys()) {
    // a key whose help tells its default (the env's, the setting's, ...) has no value here
    const std::string help = k.help;
    const std::string def =
        help.find("default") != std::string::npos ? "" : train_key_text(defaults, k.name);
    t += row({code(k.name), k.kind, *k.method ? k.method : "all", code(def), cell(help)});
  }
  return t;
}

}  // namespace

std::string key_reference(const std::string& kind) {
  if (kind == "scenario") return scenario_table();
  if (kind == "sweep") return sweep_table();
  if (kind == "train") return train_table();
  if (kind.empty()) return scenario_table() + "\n" + sweep_table() + "\n" + train_table();
  return "";
}

}  // namespace camx::run
