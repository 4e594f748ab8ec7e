// Hostile paths given to every command: longer than the file system allows, directories and
// devices where files are expected. Each is refused with exit 2 and a message naming the path;
// none aborts.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "test_util.h"

namespace camx {

namespace {

const std::string kCamx = CAMX_BINARY;

int camx(const std::string& args, std::string* out) {
  return test::run(kCamx + " " + args + " 2>&1", out);
}

}  // namespace

TEST(HostilePaths, EveryCommandRefusesPathsItCannotUseWithExit2) {
  const std::string dir = test::temp_dir("hostile");
  const std::string big = dir + "/" + std::string(5000, 'p');
  const std::vector<std::string> cases = {
      "eval " + big + ".yaml",
      "eval --env car --model " + big,
      "eval --env car --cases 1 --video " + big + "/v.mp4 --out " + dir + "/o1",
      "eval --env car --cases 1 --out " + big,
      "eval --env ur5 --urdf " + big + ".urdf --cases 1",
      "sweep " + big + ".yaml",
      "check " + big + ".yaml",
      "merge " + big + " --out " + dir + "/m",
      "train " + big + ".yaml --out " + dir + "/t",
      "render " + big + ".json --video " + dir + "/r.mp4",
      "plot " + big,
      "landscape " + big + ".yaml --out " + dir + "/l.png",
      "eval " + dir,
      "eval --env car --model " + dir,
      "eval --env car --model /dev/zero",
      "sweep /dev/null",
      "train " + dir + " --out " + dir + "/t2",
      "render " + dir + "/ --video " + dir + "/r2.mp4",
  };
  for (const std::string& c : cases) {
    std::string out;
    EXPECT_EQ(camx(c, &out), 2) << c.substr(0, 120) << "\n" << out.substr(0, 400);
    EXPECT_EQ(out.find("terminate called"), std::string::npos) << out.substr(0, 400);
  }
}

}  // namespace camx
