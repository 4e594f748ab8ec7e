// What every reader checks before it opens a file: the path names a regular file (not a
// directory, device, FIFO or socket, which would make a read fail mid-way, never end or grow
// without bound) no larger than the reader's limit.
#pragma once

#include <cstdint>
#include <string>

#include "core/base/result.h"

namespace camx {

// the readers' size limits
inline constexpr uint64_t kMaxConfigBytes = 16ull
                                            << 20;       // YAML scenarios, sweeps, training configs
inline constexpr uint64_t kMaxModelBytes = 4ull << 30;   // safetensors (models, training states)
inline constexpr uint64_t kMaxTraceBytes = 4ull << 30;   // episode traces
inline constexpr uint64_t kMaxRobotBytes = 64ull << 20;  // URDF robot descriptions
inline constexpr uint64_t kMaxMeshBytes = 1ull << 30;    // meshes
inline constexpr uint64_t kMaxTableBytes = 1ull << 30;   // CSV results read back

// "PATH: cannot read the WHAT: no such file" / "...: it is a directory, not a file" / "...: it
// is 5.2 GB, more than the 4 GB a WHAT may hold"
Status check_input_file(const std::string& path, const std::string& what, uint64_t max_bytes);

// whether anything is at `path`; false (never an exception) for a path the system cannot look
// up, e.g. one longer than the file system allows
bool path_exists(const std::string& path) noexcept;

}  // namespace camx
