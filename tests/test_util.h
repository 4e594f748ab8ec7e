// Helpers shared by the test suites.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace camx::test {

// ../shared/reference/<rel>, or "" when the shared reference data is not there
std::string reference_file(const std::string& rel);

// a fresh empty directory under the system temp dir, removed when the test process exits
// (kept when CAMX_KEEP_TEST_DIRS is set)
std::string temp_dir(const std::string& tag);

// runs a shell command, returns its exit code; output captured into *out when given
int run(const std::string& cmd, std::string* out = nullptr);

std::string read_text(const std::string& path);
// a CSV file's rows, split at commas (no quoting), the header first
std::vector<std::vector<std::string>> read_csv(const std::string& path);
// episodes.csv without its last column (the wall time), as text
std::string without_wall_time(const std::string& path);

// starts a program (argv[0] is its path) with stdout and stderr to /dev/null; returns its pid
int spawn(const std::vector<std::string>& argv);

}  // namespace camx::test

// skips the current test when the shared reference data is missing
#define CAMX_REQUIRE_REFERENCE(var, rel)                     \
  const std::string var = ::camx::test::reference_file(rel); \
  if (var.empty())                                           \
  GTEST_SKIP() << "../shared/reference/" << rel              \
               << " is not present; this test needs the reference data"
