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
    // GCC 12 reports a copy of a literal of 32 to 35 characters into a std::string as out of
    // bounds (a known false -Warray-bounds of its inlined char_traits); the source path may be
    // that long
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
    r.emplace_back(CAMX_SOURCE_DIR);
#pragma GCC diagnostic pop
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
