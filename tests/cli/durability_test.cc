// One run per output directory, and resumes after a simulated power loss.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/io/dir_lock.h"
#include "test_util.h"

namespace camx {

namespace {

const std::string kCamx = CAMX_BINARY;

std::string train_config(const std::string& dir, int episodes) {
  const std::string path = dir + "/train.yaml";
  std::ofstream(path) << "env: car\nseed: 3\nepisodes: " << episodes
                      << "\nhidden: 16\nlayers: 3\nmax_steps: 50\ncandidates: 100\n"
                         "update_every: 4\nupdates: 2\nbatch: 16\nvalidate_every: 8\n"
                         "validation_scenes: 2\n";
  return path;
}

// camx ARGS started in the background
pid_t start(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv = {const_cast<char*>(kCamx.c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(kCamx.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

// waits (at most 60 s) until the file exists and is not empty
bool wait_for(const std::string& path) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    std::error_code ec;
    if (std::filesystem::file_size(path, ec) > 0 && !ec) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

void kill_and_reap(pid_t pid) {
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
}

}  // namespace

TEST(DirLock, ASecondHolderIsRefusedNamingTheDirectoryAndTheProcess) {
  const std::string dir = test::temp_dir("lock") + "/out";
  auto first = DirLock::acquire(dir, "camx test");
  ASSERT_TRUE(first.ok()) << first.error().message;
  // (flock locks belong to the open file: a second open in this process conflicts too)
  auto second = DirLock::acquire(dir, "camx test");
  ASSERT_FALSE(second.ok());
  EXPECT_NE(second.error().message.find(dir + " is in use by another camx run (process " +
                                        std::to_string(getpid()) + " camx test)"),
            std::string::npos)
      << second.error().message;
  { DirLock released = std::move(*first); }
  EXPECT_TRUE(DirLock::acquire(dir, "camx test").ok());
}

TEST(OneRunPerDirectory, ASecondTrainingOrSweepIntoTheSameDirectoryIsRefusedWithExit2) {
  const std::string dir = test::temp_dir("one-run");
  const std::string cfg = train_config(dir, 400);
  const std::string out = dir + "/run";
  const pid_t first = start({"train", cfg, "--out", out, "--threads", "1", "--quiet"});
  ASSERT_TRUE(wait_for(dir_lock_file(out)));
  std::string said;
  EXPECT_EQ(test::run(kCamx + " train " + cfg + " --out " + out + " --force --quiet", &said), 2)
      << said;
  EXPECT_NE(said.find(out + " is in use by another camx run (process " + std::to_string(first)),
            std::string::npos)
      << said;
  // nor may an evaluation or a sweep write there meanwhile
  EXPECT_EQ(test::run(kCamx + " eval --agents 2 --cases 1 --max-steps 5 --out " + out, &said), 2)
      << said;
  EXPECT_NE(said.find("is in use by another camx run"), std::string::npos) << said;
  EXPECT_EQ(test::run(kCamx + " sweep " + CAMX_SOURCE_DIR +
                          "/scenarios/sweeps/car_static_sweep.yaml --quiet --out " + out,
                      &said),
            2)
      << said;
  EXPECT_NE(said.find("is in use by another camx run"), std::string::npos) << said;
  // the kernel drops the lock with the process: after kill -9 the run resumes at once
  kill_and_reap(first);
  EXPECT_EQ(test::run(kCamx + " train " + cfg + " --out " + out +
                          " --episodes 8 --force --quiet",
                      &said),
            0)
      << said;
}

TEST(PowerLoss, ATrainingResumesExactlyPastATornOrZeroFilledLogTail) {
  const std::string dir = test::temp_dir("power-loss");
  const std::string cfg = train_config(dir, 24);
  std::string said;
  ASSERT_EQ(test::run(kCamx + " train " + cfg + " --out " + dir + "/whole --quiet", &said), 0)
      << said;
  const std::string tails[] = {"3", std::string(37, '\0'), "\n"};
  for (size_t k = 0; k < std::size(tails); ++k) {
    const std::string& tail = tails[k];
    const std::string run = dir + "/lost" + std::to_string(k);
    // the run to its first checkpoint (episode 8), as a power loss right after it leaves it:
    // the log synced up to the checkpoint's row, then whatever the disk kept of later writes
    // (a torn row, zero bytes where the size grew but the data did not land, an empty line)
    ASSERT_EQ(test::run(kCamx + " train " + cfg + " --episodes 8 --out " + run + " --quiet", &said),
              0)
        << said;
    std::ofstream(run + "/train_log.csv", std::ios::app) << tail;
    ASSERT_EQ(test::run(kCamx + " train " + cfg + " --out " + run + " --resume --quiet", &said), 0)
        << said;
    for (const char* f : {"train_log.csv", "model.safetensors", "checkpoint.safetensors"})
      EXPECT_EQ(test::read_text(run + "/" + f), test::read_text(dir + "/whole/" + f))
          << f << " after a tail of " << tail.size() << " bytes";
  }
}

}  // namespace camx
