#include "cli/run/plot_run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_util.h"

namespace camx::run {

namespace {

const char* kHeader =
    "point,env,setting,agents,min_obstacles,size,density,method,model,episodes,safety_rate_mean,"
    "safety_rate_std,reward_mean,reward_std,success_rate_mean,success_rate_std,collisions_mean,"
    "collisions_std,steps_mean,obstacles_mean\n";

// a small figure request for DIR, whose summary.csv holds the header and these rows
PlotRequest small_plot(const std::string& dir, const std::string& rows) {
  std::ofstream(dir + "/summary.csv") << kHeader << rows;
  PlotRequest r;
  r.dir = dir;
  r.width = 400;
  r.height = 300;
  return r;
}

}  // namespace

TEST(PlotRun, ASummaryBecomesAFigureAlongTheAxisThatVaries) {
  const std::string dir = test::temp_dir("plot-run");
  PlotRequest r = small_plot(dir,
                             "0,car,mixed,8,-1,32,1,cam,m,10,0.99,0.01,9,0.5,1,0,1,1,100,480\n"
                             "1,car,mixed,64,-1,32,1,cam,m,10,0.98,0.01,8,0.5,1,0,2,1,120,480\n"
                             "0,car,mixed,8,-1,32,1,greedy,,10,0.9,0.02,7,0.5,1,0,5,1,90,480\n"
                             "1,car,mixed,64,-1,32,1,greedy,,10,0.8,0.02,6,0.5,1,0,9,1,95,480\n");
  std::string report;
  const RunStatus st = run_plot(r, report);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_TRUE(std::filesystem::exists(dir + "/figure.png"));
  EXPECT_NE(report.find("2 series, x = agents): cam, greedy"), std::string::npos) << report;
  r.x = "nowhere";
  EXPECT_EQ(run_plot(r, report).code, kBadInput);
}

// a method's model is named in its label only when that method ran with several models
TEST(PlotRun, AMethodsModelIsNamedOnlyWhenItRanWithSeveral) {
  const std::string dir = test::temp_dir("plot-models");
  PlotRequest r =
      small_plot(dir,
                 "0,car,mixed,8,-1,32,1,cam,camx,10,0.99,0.01,9,0.5,1,0,1,1,100,480\n"
                 "0,car,mixed,8,-1,32,1,cam,reference,10,0.98,0.01,9,0.5,1,0,1,1,100,480\n"
                 "0,car,mixed,8,-1,32,1,ddpg,ddpg,10,0.97,0.01,8,0.5,1,0,2,1,120,480\n"
                 "0,car,mixed,8,-1,32,1,greedy,,10,0.9,0.02,7,0.5,1,0,5,1,90,480\n");
  std::string report;
  ASSERT_TRUE(run_plot(r, report).ok());
  EXPECT_NE(report.find("4 series, x = agents): cam (camx), cam (reference), ddpg, greedy\n"),
            std::string::npos)
      << report;
}

// an axis that x determines (the dynamic setting's map grows with the agents) is not a series
// of its own; one that varies at equal x is
TEST(PlotRun, AnAxisThatFollowsTheXAxisDoesNotSplitTheSeries) {
  const std::string dir = test::temp_dir("plot-follows");
  PlotRequest r =
      small_plot(dir,
                 "0,car,dynamic,8,-1,11,10,cam,m,10,0.99,0.01,9,0.5,1,0,1,1,100,480\n"
                 "1,car,dynamic,64,-1,32,10,cam,m,10,0.98,0.01,8,0.5,1,0,2,1,120,480\n"
                 "0,car,dynamic,8,-1,11,10,greedy,,10,0.9,0.02,7,0.5,1,0,5,1,90,480\n"
                 "1,car,dynamic,64,-1,32,10,greedy,,10,0.8,0.02,6,0.5,1,0,9,1,95,480\n");
  std::string report;
  ASSERT_TRUE(run_plot(r, report).ok());
  EXPECT_NE(report.find("2 series, x = agents"), std::string::npos) << report;
  r = small_plot(dir,
                 "0,car,mixed,8,-1,16,1,cam,m,10,0.99,0.01,9,0.5,1,0,1,1,100,480\n"
                 "1,car,mixed,8,-1,32,1,cam,m,10,0.98,0.01,8,0.5,1,0,2,1,120,480\n"
                 "2,car,mixed,64,-1,16,1,cam,m,10,0.97,0.01,8,0.5,1,0,2,1,120,480\n"
                 "3,car,mixed,64,-1,32,1,cam,m,10,0.96,0.01,8,0.5,1,0,2,1,120,480\n");
  ASSERT_TRUE(run_plot(r, report).ok());
  EXPECT_NE(report.find("2 series, x = agents"), std::string::npos) << report;  // size 16, 32
}

TEST(PlotRun, ABrokenSummaryIsRefusedNamingTheFileAndLine) {
  const std::string dir = test::temp_dir("plot-bad");
  PlotRequest r;
  r.dir = dir;
  std::string report;
  EXPECT_EQ(run_plot(r, report).code, kBadInput);  // no summary.csv
  std::ofstream(dir + "/summary.csv") << kHeader << "0,car,mixed,8\n";
  const RunStatus st = run_plot(r, report);
  EXPECT_EQ(st.code, kBadInput);
  EXPECT_NE(st.message.find(dir + "/summary.csv:2"), std::string::npos) << st.message;
  r.width = 50;
  EXPECT_NE(run_plot(r, report).message.find("--width/--height"), std::string::npos);
}

TEST(PlotRun, ATrainingLogBecomesItsCurves) {
  const std::string dir = test::temp_dir("plot-train");
  const char* head =
      "episode,loss_critic,loss_actor,loss,warmup,lr,unsafe_rate,success_rate,return,"
      "transitions,val_unsafe_rate,val_success_rate,val_reward,val_collisions,val_best\n";
  std::ofstream(dir + "/train_log.csv") << head << "10,1,1,2,1,0.0003,0.3,0.5,4,100,,,,,\n"
                                        << "20,1,1,1.5,0,0.0003,0.2,0.6,5,200,0.1,0.7,3,20,1\n"
                                        << "30,1,1,1.2,0,0.0003,0.1,0.8,6,300,,,,,\n";
  PlotRequest r;
  r.dir = dir;
  r.width = 600;
  r.height = 300;
  std::string report;
  const RunStatus st = run_plot(r, report);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_TRUE(std::filesystem::exists(dir + "/training.png"));
  EXPECT_NE(report.find("3 rounds, 1 validations"), std::string::npos) << report;
  std::ofstream(dir + "/train_log.csv") << head << "10,1,1,x,1,0.0003,0.3,0.5,4,100,,,,,\n";
  const RunStatus bad = run_plot(r, report);
  EXPECT_EQ(bad.code, kBadInput);
  EXPECT_NE(bad.message.find("train_log.csv"), std::string::npos) << bad.message;
}

}  // namespace camx::run
