// The key reference of camx's files (scenario, sweep and training files) as Markdown, made from
// the tables the readers use: EvalOptions::visit, sweep_keys(), visit_train_keys.
#pragma once

#include <string>

namespace camx::run {

// "scenario", "sweep" or "train": that file's table; "" all three; another name: ""
std::string key_reference(const std::string& file_kind);

}  // namespace camx::run
