#include "test_util.h"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace camx::test {

std::string reference_file(const std::string& rel) {
  const std::filesystem::path p = std::filesystem::path(CAMX_SHARED_DIR) / "reference" / rel;
  return std::filesystem::exists(p) ? p.string() : "";
}

namespace {
// the directories temp_dir made, removed when the test process exits (CAMX_KEEP_TEST_DIRS set:
// kept, for looking at a failure)
struct TempDirs {
  std::vector<std::filesystem::path> made;
  ~TempDirs() {
    if (std::getenv("CAMX_KEEP_TEST_DIRS")) return;
    for (const auto& p : made) {
      std::error_code ec;
      std::filesystem::remove_all(p, ec);
    }
  }
};
TempDirs& temp_dirs() {
  static TempDirs dirs;
  return dirs;
}
}  // namespace

std::string temp_dir(const std::string& tag) {
  static int counter = 0;
  const auto p =
      std::filesystem::temp_directory_path() /
      ("camx-test-" + tag + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  temp_dirs().made.push_back(p);
  return p.string();
}

int run(const std::string& cmd, std::string* out) {
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 4096> buf{};
  std::string text;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) text.append(buf.data(), n);
  const int status = pclose(pipe);
  if (out) *out = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(read_text(path));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

std::string without_wall_time(const std::string& path) {
  std::string text;
  for (auto row : read_csv(path)) {
    row.pop_back();
    for (const auto& c : row) text += c + ",";
    text += "\n";
  }
  return text;
}

int spawn(const std::vector<std::string>& argv) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  FILE* null = std::fopen("/dev/null", "w");
  if (null) {
    dup2(fileno(null), STDOUT_FILENO);
    dup2(fileno(null), STDERR_FILENO);
  }
  execv(args[0], args.data());
  _exit(127);
}

}  // namespace camx::test
