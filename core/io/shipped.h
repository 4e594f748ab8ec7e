// The files camx ships beside its binary (models, robot descriptions, scenarios, the PyTorch
// baseline of camx bench), named by their path in the source tree
// ("scenarios/models/car.safetensors"), found from any working directory.
#pragma once

#include <string>
#include <vector>

namespace camx {

// Where shipped files are looked for, in order: the working directory ("."; a copy there wins),
// the share directory of the installed camx that is running (PREFIX/share/camx, found from
// PREFIX/bin/camx or from the Python module in PREFIX/lib/python3*/site-packages), then the
// source tree camx was built from.
const std::vector<std::string>& shipped_roots();

// the file under the first root that has it, else its path under the first root (for messages)
std::string shipped_file(const std::string& path, const std::vector<std::string>& roots);
std::string shipped_file(const std::string& path);

// the share directory of the installed camx that is running, or "" (a build tree's camx)
std::string installed_share_dir();

}  // namespace camx
