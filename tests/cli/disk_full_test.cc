// Disk full: a sweep, a training run and a video written into a small tmpfs report the system's
// reason, leave no torn row and no temporary file, and a rerun with space gives the results of a
// run that never failed. Needs to mount a tmpfs (root with CAP_SYS_ADMIN); skips otherwise.
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "test_util.h"

namespace camx {

namespace {

namespace fs = std::filesystem;
const std::string kCamx = CAMX_BINARY;
const std::string kModel = std::string(CAMX_SOURCE_DIR) + "/scenarios/models/car.safetensors";

// a tmpfs of `bytes` at dir/full, unmounted at the end of the test
class Tmpfs {
 public:
  Tmpfs(const std::string& dir, uint64_t bytes) : at_(dir + "/full") {
    fs::create_directories(at_);
    mounted_ =
        ::mount("tmpfs", at_.c_str(), "tmpfs", 0, ("size=" + std::to_string(bytes)).c_str()) == 0;
  }
  ~Tmpfs() {
    if (mounted_) ::umount2(at_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& path() const { return at_; }
  // more room for the rerun
  bool grow(uint64_t bytes) {
    return ::mount("tmpfs", at_.c_str(), "tmpfs", MS_REMOUNT,
                   ("size=" + std::to_string(bytes)).c_str()) == 0;
  }

 private:
  std::string at_;
  bool mounted_ = false;
};

// every *.tmp under dir
std::vector<std::string> temporaries(const std::string& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().extension() == ".tmp") found.push_back(e.path().string());
  return found;
}

// whether the text is whole lines with the header's number of fields
bool whole_rows(const std::string& text) {
  if (text.empty() || text.back() != '\n') return text.empty();
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  const auto fields = std::count(line.begin(), line.end(), ',');
  while (std::getline(in, line))
    if (std::count(line.begin(), line.end(), ',') != fields) return false;
  return true;
}

uint64_t size_of(const std::string& path) { return fs::file_size(path); }

}  // namespace

TEST(DiskFull, ASweepStopsAtTheFirstFailedWriteAndItsRerunCompletesTheSameFiles) {
  const std::string dir = test::temp_dir("disk-full-sweep");
  const std::string sweep = dir + "/sweep.yaml";
  std::ofstream(sweep) << "env: car\nsetting: mixed\nmethods: [cam, greedy]\nmodel: " << kModel
                       << "\ngrid:\n  agents: [4, 8]\ncases: 6\nseed: 5\nmax_steps: 60\n"
                          "candidates: 64\ntraces:\n  cases: [0, 1, 2, 3, 4, 5]\n  agents: [8]\n";
  std::string out;
  ASSERT_EQ(test::run(kCamx + " sweep " + sweep + " --out " + dir + "/whole --quiet", &out), 0)
      << out;
  // room for the start and a few traces, not for all of them
  uint64_t traces = 0;
  for (const auto& e : fs::directory_iterator(dir + "/whole/traces")) traces += e.file_size();
  Tmpfs t(dir, 64 * 1024 + traces / 3);
  if (!t.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root with CAP_SYS_ADMIN)";
  const std::string run = t.path() + "/sweep";
  EXPECT_EQ(test::run(kCamx + " sweep " + sweep + " --out " + run + " --quiet 2>&1", &out), 1)
      << out;
  EXPECT_NE(out.find("No space left on device"), std::string::npos) << out;
  EXPECT_NE(out.find("run the same command again to continue"), std::string::npos) << out;
  EXPECT_EQ(temporaries(run), std::vector<std::string>{});
  EXPECT_TRUE(whole_rows(test::read_text(run + "/episodes.csv")));
  // every row on disk has its trace
  ASSERT_TRUE(t.grow(64 << 20));
  ASSERT_EQ(test::run(kCamx + " sweep " + sweep + " --out " + run + " --quiet 2>&1", &out), 0)
      << out;
  for (const char* f : {"episodes.csv", "summary.csv"})
    EXPECT_EQ(test::read_text(run + "/" + f), test::read_text(dir + "/whole/" + f)) << f;
  for (const auto& e : fs::directory_iterator(dir + "/whole/traces"))
    EXPECT_EQ(test::read_text(run + "/traces/" + e.path().filename().string()),
              test::read_text(e.path().string()));
}

TEST(DiskFull, ATrainingRunStopsKeepingItsLastCheckpointAndResumesToTheSameModel) {
  const std::string dir = test::temp_dir("disk-full-train");
  const std::string cfg = dir + "/train.yaml";
  std::ofstream(cfg) << "env: car\nseed: 3\nepisodes: 24\nhidden: 16\nlayers: 3\nmax_steps: 50\n"
                        "candidates: 100\nupdate_every: 4\nupdates: 2\nbatch: 16\n"
                        "validate_every: 8\nvalidation_scenes: 2\n";
  std::string out;
  ASSERT_EQ(
      test::run(kCamx + " train " + cfg + " --threads 2 --out " + dir + "/whole --quiet", &out), 0)
      << out;
  const std::string w = dir + "/whole/";
  const uint64_t files = size_of(w + "model.safetensors") + size_of(w + "checkpoint.safetensors") +
                         size_of(w + "state.safetensors") + size_of(w + "train_log.csv");
  // the first checkpoint fits, the second (a new file beside each old one) does not
  Tmpfs t(dir, files + 16 * 1024 + size_of(w + "checkpoint.safetensors") / 2);
  if (!t.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root with CAP_SYS_ADMIN)";
  const std::string run = t.path() + "/train";
  EXPECT_EQ(
      test::run(kCamx + " train " + cfg + " --threads 2 --out " + run + " --quiet 2>&1", &out), 1)
      << out;
  EXPECT_NE(out.find("No space left on device"), std::string::npos) << out;
  EXPECT_EQ(temporaries(run), std::vector<std::string>{});
  EXPECT_TRUE(whole_rows(test::read_text(run + "/train_log.csv")));
  ASSERT_TRUE(fs::exists(run + "/state.safetensors"));
  ASSERT_TRUE(t.grow(64 << 20));
  ASSERT_EQ(
      test::run(kCamx + " train " + cfg + " --threads 1 --out " + run + " --resume --quiet 2>&1",
                &out),
      0)
      << out;
  for (const char* f : {"model.safetensors", "checkpoint.safetensors", "train_log.csv"})
    EXPECT_EQ(test::read_text(run + "/" + f), test::read_text(w + f)) << f;
}

TEST(DiskFull, AVideoThatDoesNotFitLeavesNothingAndFitsOnceThereIsRoom) {
  const std::string dir = test::temp_dir("disk-full-video");
  const std::string args =
      " --env car --model " + kModel + " --agents 8 --cases 1 --max-steps 40 --quiet";
  std::string out;
  ASSERT_EQ(
      test::run(kCamx + " eval" + args + " --out " + dir + "/whole --video " + dir + "/whole/v.mp4",
                &out),
      0)
      << out;
  Tmpfs t(dir, size_of(dir + "/whole/v.mp4") / 2);
  if (!t.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root with CAP_SYS_ADMIN)";
  EXPECT_EQ(
      test::run(kCamx + " eval" + args + " --out " + dir + "/o --video " + t.path() + "/v.mp4 2>&1",
                &out),
      1)
      << out;
  EXPECT_NE(out.find("No space left on device"), std::string::npos) << out;
  EXPECT_EQ(temporaries(t.path()), std::vector<std::string>{});
  EXPECT_FALSE(fs::exists(t.path() + "/v.mp4"));
  ASSERT_TRUE(t.grow(64 << 20));
  ASSERT_EQ(
      test::run(kCamx + " eval" + args + " --out " + dir + "/o --video " + t.path() + "/v.mp4 2>&1",
                &out),
      0)
      << out;
  EXPECT_EQ(test::read_text(t.path() + "/v.mp4"), test::read_text(dir + "/whole/v.mp4"));
}

}  // namespace camx
