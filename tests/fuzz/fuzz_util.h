// What every fuzz target shares: the input as a file (camx's readers take paths), in a
// per-process temporary directory that goes with the process.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace camx::fuzz {

// /tmp/camx-fuzz-<pid>, removed when the process exits
struct InputDir {
  std::string path = "/tmp/camx-fuzz-" + std::to_string(::getpid());
  InputDir() {
    std::error_code ec;
    std::filesystem::create_directories(path, ec);
    if (ec) std::abort();
  }
  ~InputDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

// writes the input to <tmp>/camx-fuzz-<pid>/input<ext> => that path
inline std::string input_file(const uint8_t* data, size_t size, const char* ext) {
  static const InputDir dir;
  const std::string path = dir.path + "/input" + ext;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

}  // namespace camx::fuzz
