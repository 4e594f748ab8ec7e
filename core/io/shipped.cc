#include "core/io/shipped.h"

#include <dlfcn.h>

#include <filesystem>

namespace camx {

namespace fs = std::filesystem;

namespace {

bool path_exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

}  // namespace

std::string installed_share_dir() {
  static const std::string dir = [] {
    // the binary or the Python module this function was linked into
    Dl_info info{};
    if (!dladdr(reinterpret_cast<const void*>(&installed_share_dir), &info) || !info.dli_fname)
      return std::string();
    std::error_code ec;
    const fs::path object = fs::canonical(info.dli_fname, ec);
    if (ec) return std::string();
    // PREFIX/bin/camx, PREFIX/lib/python3*/{site,dist}-packages/camx*.so
    for (const fs::path& up : {fs::path(".."), fs::path("../../..")}) {
      const fs::path share = (object.parent_path() / up / "share" / "camx").lexically_normal();
      if (path_exists(share / "scenarios" / "models")) return share.string();
    }
    return std::string();
  }();
  return dir;
}

const std::vector<std::string>& shipped_roots() {
  static const std::vector<std::string> roots = [] {
    std::vector<std::string> r = {"."};
    if (const std::string share = installed_share_dir(); !share.empty()) r.push_back(share);
    // (appended, not constructed from the literal: GCC 12 misreads the copy of some lengths)
    std::string source;
    source += CAMX_SOURCE_DIR;
    r.push_back(std::move(source));
    return r;
  }();
  return roots;
}

std::string shipped_file(const std::string& path, const std::vector<std::string>& roots) {
  auto under = [&](const std::string& root) { return (root == "." ? "" : root + "/") + path; };
  for (const std::string& root : roots)
    if (path_exists(under(root))) return under(root);
  return under(roots.empty() ? "." : roots[0]);
}

std::string shipped_file(const std::string& path) { return shipped_file(path, shipped_roots()); }

}  // namespace camx
