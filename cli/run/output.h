// Output pieces shared by the runs: atomic file writes, file fingerprints, number formats.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/base/result.h"

namespace camx::run {

// writes text to path through a temporary file and a rename (core/output_file.h), so a reader
// never sees half a file; false (and err, naming the file and the reason) on failure, with no
// temporary file left
bool write_atomic(const std::filesystem::path& path, const std::string& text, std::string& err);

// the whole file ("" when it cannot be read)
std::string read_all(const std::filesystem::path& path);

// a CSV file with a header: its column names in order and by index, and its rows, every row
// as wide as the header (an error naming the file and line otherwise)
struct Table {
  std::vector<std::string> header;
  std::map<std::string, size_t> col;
  std::vector<std::vector<std::string>> rows;
};
Result<Table> read_csv_table(const std::string& path);
// the same of CSV text (path names it in errors)
Result<Table> csv_table(std::istream& in, const std::string& path);

// FNV-1a 64 of a file's bytes, as 16 hex digits ("" when it cannot be read)
std::string file_fingerprint(const std::string& path);

// 1h02m, 3m05s, 42s
std::string human_time(double seconds);

// "%.6f"
std::string fmt6(double v);

// An output that is one of the run's inputs (the same file by identity, however spelled: a
// link, a relative path) would destroy it: the message naming both, else "".
// inputs: (what, path) pairs, e.g. {"--model", "m.safetensors"}; empty paths are skipped.
std::string output_is_input(const std::string& flag, const std::string& output,
                            const std::vector<std::pair<std::string, std::string>>& inputs);

// a directory for outputs exists and takes files, else the message naming it
bool writable_directory(const std::string& dir, std::string& err);

}  // namespace camx::run
