// mpcbench render on a short run with a push: the video's frames and size as
// ffprobe reads them back, frames that change with time, and the errors of a
// machine without ffmpeg.
#include "harness/app/render.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "harness/app/commands.h"
#include "harness_support.h"

namespace mpc {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int code;
  std::string out;
};

// Runs a shell command line; its exit code and standard output.
Outcome shell(const std::string& command_line) {
  FILE* pipe = popen(command_line.c_str(), "r");
  std::string out;
  char buffer[4096];
  for (size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string firstLine(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

class Render : public ::testing::Test {
 protected:
  // One 0.5 s disturbance run (500 cycles) with a push from 0.2 to 0.4 s,
  // shared by the tests.
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("mpc_render_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    runCommand(test::kDisturbance,
               {"duration_s=0.5", "task.score_from_s=0", "solver.warmup_iterations=100",
                R"(disturbance.pushes=[{"start_s": 0.2, "duration_s": 0.2, "force_n": [0, 30, 0]}])"},
               run(), false);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string run() { return (dir_ / "run.json").string(); }
  static std::string path(const std::string& name) { return (dir_ / name).string(); }

  // The video's "width,height,frames" as ffprobe counts them by decoding.
  static std::string probe(const std::string& video) {
    return shell("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                 "stream=width,height,nb_read_frames -of csv=p=0 '" + video + "'")
        .out;
  }
  // The decoded RGB bytes of the frame shown at t_s.
  static std::string frameAt(const std::string& video, double t_s) {
    return shell("ffmpeg -loglevel error -ss " + std::to_string(t_s) + " -i '" + video +
                 "' -frames:v 1 -f rawvideo -pix_fmt rgb24 -")
        .out;
  }
  static fs::path dir_;
};
fs::path Render::dir_;

TEST_F(Render, TheCsvEndsWithTheJointPositionsItReplays) {
  const std::string header = firstLine(path("run.csv"));
  const std::string tail = ",q_0_rad,q_1_rad,q_2_rad,q_3_rad,q_4_rad,q_5_rad,q_6_rad";
  ASSERT_GE(header.size(), tail.size());
  EXPECT_EQ(header.substr(header.size() - tail.size()), tail) << header;
}

TEST_F(Render, AShortRunGivesOneFramePerThirtiethOfASecondAtItsSize) {
  const std::string video = path("short.mp4");
  renderCommand(run(), video);
  // Cycles at 0, 1, ..., 499 ms: frames at k / 30 s for k = 0 .. 14.
  EXPECT_EQ(probe(video), "640,480,15\n");
  EXPECT_FALSE(test::holdsATemporary(dir_));
}

TEST_F(Render, AFrameDuringThePushDiffersFromOneBeforeIt) {
  const std::string video = path("frames.mp4");
  renderCommand(run(), video);
  const std::string before = frameAt(video, 0.1), during = frameAt(video, 0.3);
  ASSERT_EQ(before.size(), 640u * 480 * 3);
  ASSERT_EQ(during.size(), before.size());
  EXPECT_NE(before, during);
  EXPECT_EQ(frameAt(video, 0.1), before);  // decoding is deterministic: the change is the run's
}

TEST_F(Render, BesideDrawsBothRunsIntoOneFrameTwiceAsWide) {
  const std::string video = path("beside.mp4");
  renderCommand(run(), video, RenderOptions{run()});
  EXPECT_EQ(probe(video), "1280,480,15\n");
}

TEST_F(Render, WithoutFfmpegTheErrorIsOneLineSayingWhatToInstallAndNoFileAppears) {
  const std::string video = path("none.mp4"), err = path("stderr.txt");
  const Outcome r = shell("PATH=/nonexistent " + std::string(MPCBENCH_EXE) + " render '" + run() +
                          "' --out '" + video + "' 2>'" + err + "'");
  EXPECT_EQ(r.code, 1);
  std::ifstream in(err);
  std::stringstream message;
  message << in.rdbuf();
  EXPECT_EQ(message.str(), "mpcbench: render: ffmpeg not found on PATH (apt-get install ffmpeg)\n");
  EXPECT_FALSE(fs::exists(video));
  EXPECT_FALSE(test::holdsATemporary(dir_));
}

TEST_F(Render, WithoutAnEglDriverTheErrorIsOneLineSayingWhatToInstallAndNoFileAppears) {
  // libglvnd finds no vendor library: what a machine without libegl-mesa0 sees.
  const std::string video = path("nogl.mp4"), err = path("stderr.txt");
  const Outcome r = shell("__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json " +
                          std::string(MPCBENCH_EXE) + " render '" + run() + "' --out '" + video +
                          "' 2>'" + err + "'");
  EXPECT_EQ(r.code, 1);
  std::ifstream in(err);
  std::stringstream message;
  message << in.rdbuf();
  const std::string text = message.str();
  EXPECT_EQ(text.rfind("mpcbench: offscreen rendering: no EGL display", 0), 0u) << text;
  EXPECT_NE(text.find("(apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri)\n"),
            std::string::npos);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_FALSE(fs::exists(video));
  EXPECT_FALSE(test::holdsATemporary(dir_));
}

TEST_F(Render, ATimeSeriesWithoutJointPositionsIsBadInputNamingTheColumn) {
  // The run's files with the CSV cut back to its columns before q_0_rad.
  std::ifstream in(path("run.csv"));
  std::ofstream out(path("old.csv"));
  for (std::string line; std::getline(in, line);) {
    size_t cut = 0;
    for (int fields = 0; fields < 26; ++fields) cut = line.find(',', cut) + 1;
    out << line.substr(0, cut - 1) << "\n";
  }
  out.close();
  std::ifstream metrics(run());
  std::stringstream text;
  text << metrics.rdbuf();
  std::string json = text.str();
  const std::string name = "\"run.csv\"";
  json.replace(json.find(name), name.size(), "\"old.csv\"");
  std::ofstream(path("old.json")) << json;
  try {
    renderCommand(path("old.json"), path("old.mp4"));
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no column q_0_rad"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path("old.mp4")));
}

}  // namespace
}  // namespace mpc
