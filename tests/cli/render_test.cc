// `camx eval --video`, `camx render`, `camx plot`, `camx landscape` end to end.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/io/safetensors.h"
#include "core/nn/cam_model.h"
#include "render/image.h"
#include "render/video.h"
#include "test_util.h"

namespace camx {

namespace {

namespace fs = std::filesystem;
const std::string kCamx = CAMX_BINARY;

int camx(const std::string& args, std::string* out = nullptr) {
  return test::run(kCamx + " " + args, out);
}

std::string small_model(const std::string& dir) {
  const std::string path = dir + "/small.safetensors";
  EXPECT_TRUE(write_safetensors(
                  path, cam_model_to_tensors(make_random_cam_model(16, 2, 9, 1, 4, "car", 0.0f)))
                  .ok());
  return path;
}

std::string write_file(const std::string& path, const std::string& body) {
  std::ofstream(path) << body;
  return path;
}

}  // namespace

TEST(RenderCli, EvalVideoHasOneFramePerStateOfTheCase) {
  const std::string dir = test::temp_dir("eval_video");
  const std::string model = small_model(dir);
  std::string out;
  ASSERT_EQ(camx("eval --setting mixed --agents 6 --size 6 --cases 2 --max-steps 25 --candidates "
                 "64 --model " +
                     model + " --out " + dir + "/o --video " + dir +
                     "/v.mp4 --video-case 1 --width 320 --height 240 --quiet",
                 &out),
            0)
      << out;
  EXPECT_NE(out.find("wrote " + dir + "/v.mp4"), std::string::npos) << out;
  // the case's steps, from its row (the second)
  std::istringstream csv(test::read_text(dir + "/o/episodes.csv"));
  std::string line;
  std::getline(csv, line);
  std::getline(csv, line);
  std::getline(csv, line);
  std::vector<std::string> cells;
  for (std::stringstream ss(line); std::getline(ss, out, ',');) cells.push_back(out);
  ASSERT_GT(cells.size(), 6u);
  const int steps = std::stoi(cells[6]);
  auto info = render::probe_video(dir + "/v.mp4");
  ASSERT_TRUE(info.ok()) << info.error().message;
  EXPECT_EQ(info->frames, steps + 1);
  EXPECT_EQ(info->width, 320);
  EXPECT_EQ(info->height, 240);
  EXPECT_EQ(info->codec, "h264");

  EXPECT_EQ(
      camx("eval --cases 2 --video-case 2 --model " + model + " --out " + dir + "/o2 --video x.mp4",
           &out),
      2);
  EXPECT_NE(out.find("--video-case must be in [0, 1]"), std::string::npos) << out;
  EXPECT_EQ(
      camx("eval --cases 2 --width 321 --model " + model + " --out " + dir + "/o2 --video x.mp4",
           &out),
      2);
  EXPECT_NE(out.find("must be even"), std::string::npos) << out;
}

TEST(RenderCli, RendersASweepTraceAsFramesAndRefusesBadTraces) {
  const std::string dir = test::temp_dir("render_trace");
  const std::string model = small_model(dir);
  const std::string sweep =
      write_file(dir + "/s.yaml", "env: car\nsetting: mixed\nmethods: [cam]\nmodel: " + model +
                                      "\ngrid:\n  agents: [5]\ncases: 1\nmax_steps: 12\n"
                                      "candidates: 32\ntraces:\n  cases: [0]\n  agents: [5]\n");
  std::string out;
  ASSERT_EQ(camx("sweep " + sweep + " --out " + dir + "/o --quiet", &out), 0) << out;
  const std::string trace = dir + "/o/traces/p0-cam-small-case0.json";
  ASSERT_TRUE(fs::exists(trace)) << out;
  const int states =
      static_cast<int>(nlohmann::json::parse(test::read_text(trace))["states"].size());
  ASSERT_EQ(
      camx("render " + trace + " --frames " + dir + "/f --width 160 --height 120 --quiet", &out), 0)
      << out;
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(dir + "/f")) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, states);
  auto img = render::read_png(dir + "/f/frame_00000.png");
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img->width, 160);
  EXPECT_EQ(img->height, 120);

  // one state only
  ASSERT_EQ(camx("render " + trace + " --frames " + dir +
                     "/one --state 3 --width 160 --height 120 --quiet",
                 &out),
            0)
      << out;
  EXPECT_TRUE(fs::exists(dir + "/one/frame_00003.png"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir + "/one"), fs::directory_iterator()), 1);
  EXPECT_EQ(camx("render " + trace + " --frames " + dir + "/none --state " + std::to_string(states),
                 &out),
            2);
  EXPECT_NE(out.find("--state must be in [0, " + std::to_string(states - 1) + "]"),
            std::string::npos)
      << out;

  // a scenario's case straight to video
  const std::string scen = write_file(dir + "/e.yaml",
                                      "env: car\nsetting: mixed\nagents: 4\nsize: 6\nmax_steps: 9\n"
                                      "candidates: 32\nmodel: " +
                                          model + "\n");
  ASSERT_EQ(camx("render " + scen + " --case 1 --video " + dir +
                     "/c1.mp4 --width 160 --height 120 --quiet",
                 &out),
            0)
      << out;
  auto info = render::probe_video(dir + "/c1.mp4");
  ASSERT_TRUE(info.ok()) << info.error().message;
  EXPECT_GE(info->frames, 2);
  EXPECT_LE(info->frames, 10);

  write_file(dir + "/bad.json", "{\"format\": \"camx-trace-1\", \"env\": \"car\"}");
  EXPECT_EQ(camx("render " + dir + "/bad.json --video " + dir + "/b.mp4", &out), 2);
  EXPECT_NE(out.find(dir + "/bad.json: key 'agents' is missing"), std::string::npos) << out;
  write_file(dir + "/junk.json", "not json");
  EXPECT_EQ(camx("render " + dir + "/junk.json --video " + dir + "/b.mp4", &out), 2);
  EXPECT_NE(out.find("is not JSON"), std::string::npos) << out;
  EXPECT_EQ(camx("render " + trace + " --video a.mp4 --frames d", &out), 2);
  EXPECT_NE(out.find("exactly one of --video"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/b.mp4"));
}

TEST(RenderCli, PlotsASweepAndNamesWhatIsWrongWithASummary) {
  const std::string dir = test::temp_dir("plot");
  const std::string model = small_model(dir);
  const std::string sweep = write_file(
      dir + "/s.yaml", "env: car\nsetting: mixed\nmethods: [cam, greedy]\nmodel: " + model +
                           "\ngrid:\n  agents: [2, 4, 8]\ncases: 2\n"
                           "max_steps: 15\ncandidates: 32\n");
  std::string out;
  ASSERT_EQ(camx("sweep " + sweep + " --out " + dir + "/o --quiet", &out), 0) << out;
  ASSERT_EQ(camx("plot " + dir + "/o --width 800 --height 400", &out), 0) << out;
  EXPECT_NE(out.find("2 series, x = agents"), std::string::npos) << out;
  auto img = render::read_png(dir + "/o/figure.png");
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img->width, 800);
  EXPECT_EQ(img->height, 400);

  EXPECT_EQ(camx("plot " + dir + "/nothing", &out), 2);
  EXPECT_NE(out.find(dir + "/nothing/summary.csv"), std::string::npos) << out;
  fs::create_directories(dir + "/broken");
  std::string text = test::read_text(dir + "/o/summary.csv");
  text += "1,2,3\n";
  write_file(dir + "/broken/summary.csv", text);
  EXPECT_EQ(camx("plot " + dir + "/broken", &out), 2);
  EXPECT_NE(out.find("summary.csv:8: 3 fields"), std::string::npos) << out;
  EXPECT_EQ(camx("plot " + dir + "/o --x-axis speed", &out), 2);
  EXPECT_NE(out.find("--x-axis must be agents, obstacles, size or density"), std::string::npos)
      << out;
}

TEST(RenderCli, LandscapeWritesTheFigureAndTheGrid) {
  const std::string dir = test::temp_dir("landscape");
  const std::string model = small_model(dir);
  const std::string scen =
      write_file(dir + "/e.yaml",
                 "env: car\nsetting: mixed\nagents: 6\nsize: 5\nmax_steps: 20\n"
                 "candidates: 32\nmodel: " +
                     model + "\n");
  std::string out;
  ASSERT_EQ(camx("landscape " + scen + " --step 3 --agent 2 --grid 21 --out " + dir +
                     "/l.png --csv " + dir + "/l.csv --width 600 --height 450",
                 &out),
            0)
      << out;
  EXPECT_NE(out.find("441 actions scored"), std::string::npos) << out;
  auto img = render::read_png(dir + "/l.png");
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img->width, 600);
  const std::string csv = test::read_text(dir + "/l.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 21 * 21 + 1);
  EXPECT_EQ(csv.substr(0, 15), "turn,theta,phi\n");

  EXPECT_EQ(camx("landscape " + scen + " --y-axis speed --out " + dir + "/x.png", &out), 2);
  EXPECT_NE(out.find("'speed' is not an action or state variable of env 'car' (turn, x, y, theta)"),
            std::string::npos)
      << out;
  EXPECT_EQ(camx("landscape " + scen + " --agent 6 --out " + dir + "/x.png", &out), 2);
  EXPECT_NE(out.find("--agent 6 is not in the scene (6 agents)"), std::string::npos) << out;
  EXPECT_EQ(camx("landscape " + scen + " --x-range 1,0 --out " + dir + "/x.png", &out), 2);
  EXPECT_NE(out.find("--x-range: expected lo,hi with lo < hi"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/x.png"));
}

}  // namespace camx
