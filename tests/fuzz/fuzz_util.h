// What every fuzz target shares: the input as a file (camx's readers take paths), in a
// per-process temporary directory that goes with the process.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace camx::fuzz {

// writes the input to <tmp>/camx-fuzz-<pid>/input<ext> => that path
inline std::string input_file(const uint8_t* data, size_t size, const char* ext) {
  static const std::string dir = [] {
    std::string d = "/tmp/camx-fuzz-" + std::to_string(::getpid());
    std::string cmd = "mkdir -p " + d;
    if (std::system(cmd.c_str()) != 0) std::abort();
    return d;
  }();
  const std::string path = dir + "/input" + ext;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

}  // namespace camx::fuzz
