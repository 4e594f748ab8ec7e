#include "cli/run/output.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/io/input_file.h"
#include "core/io/output_file.h"

namespace camx::run {

namespace fs = std::filesystem;

bool write_atomic(const fs::path& path, const std::string& text, std::string& err) {
  const Status st = write_file_atomic(path.string(), text);
  if (!st) err = st.error().message;
  return st.ok();
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string file_fingerprint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  uint64_t h = 0xcbf29ce484222325ull;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 0x100000001b3ull;
    }
  }
  char out[24];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

std::string human_time(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

std::string fmt6(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

bool writable_directory(const std::string& dir, std::string& err) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  const fs::path probe = fs::path(dir) / ".camx-write-test";
  std::ofstream t(probe);
  if (ec || !t) {
    err = "cannot write to the output directory " + dir;
    return false;
  }
  t.close();
  fs::remove(probe, ec);
  return true;
}

std::string output_is_input(const std::string& flag, const std::string& output,
                            const std::vector<std::pair<std::string, std::string>>& inputs) {
  if (output.empty()) return "";
  for (const auto& [what, path] : inputs) {
    if (path.empty()) continue;
    std::error_code ec;
    if (fs::equivalent(output, path, ec) && !ec)
      return flag + " " + output + " is the same file as the input " + what + " " + path +
             "; writing it would destroy the input (choose another output)";
  }
  return "";
}

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

Result<Table> read_csv_table(const std::string& path) {
  if (auto st = check_input_file(path, "table", kMaxTableBytes); !st) return st.error();
  std::ifstream in(path);
  if (!in) return Error{"cannot read " + path};
  return csv_table(in, path);
}

Result<Table> csv_table(std::istream& in, const std::string& path) {
  std::string line;
  std::getline(in, line);
  Table t;
  t.header = split_csv(line);
  for (size_t i = 0; i < t.header.size(); ++i) t.col[t.header[i]] = i;
  for (int ln = 2; std::getline(in, line); ++ln) {
    if (line.empty()) continue;
    t.rows.push_back(split_csv(line));
    if (t.rows.back().size() != t.header.size())
      return Error{path + ":" + std::to_string(ln) + ": " + std::to_string(t.rows.back().size()) +
                   " fields, the header has " + std::to_string(t.header.size())};
  }
  return t;
}

}  // namespace camx::run
