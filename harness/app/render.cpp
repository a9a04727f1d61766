#include "harness/app/render.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "harness/app/config.h"
#include "harness/app/output.h"
#include "problems/model.h"

extern char** environ;

namespace mpc {

namespace {

namespace fs = std::filesystem;

// What the scene draws from the CSV: the paths sampled every 50 ms (chords
// of 15 mm on the circle, 0.2 mm from it), as lines. Every geom costs
// llvmpipe time in each frame: at 20 ms the circle's video took 1.4 times as
// long, with capsules ~0.3 s a frame.
constexpr double kPathStep_s = 0.05;
constexpr double kArrowMetresPerNewton = 0.01;  // a 30 N push: a 0.3 m arrow
const char* const kInstallGl = "apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri";

// One recorded run, ready to be posed at any of its cycles.
struct Run {
  std::string solver, budget;
  std::shared_ptr<const ArmModel> arm;
  MjDataPtr data;
  int pushed_body = -1;
  std::vector<double> t_s, q_rad, ee_m, target_m, force_n;  // per row: 1, nq, 3, 3, 3
  size_t rows() const { return t_s.size(); }
};

// The CSV's columns named in `wanted`, row-major (row i's values at
// i * wanted.size()); InputError naming the file and the missing column.
std::vector<double> readColumns(const std::string& path, const std::vector<std::string>& wanted) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot be read");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream names(line);
  for (std::string name; std::getline(names, name, ',');) header.push_back(name);
  std::vector<size_t> index;
  for (const std::string& name : wanted) {
    const auto at = std::find(header.begin(), header.end(), name);
    if (at == header.end())
      throw InputError(path + ": no column " + name +
                       " (a time series written before it existed: run the job again)");
    index.push_back(static_cast<size_t>(at - header.begin()));
  }
  std::vector<double> values, row;
  for (size_t n = 2; std::getline(in, line); ++n) {
    row.clear();
    for (const char* p = line.c_str();;) {
      char* end = nullptr;
      row.push_back(std::strtod(p, &end));
      if (end == p) throw InputError(path + ": line " + std::to_string(n) + " is malformed");
      if (*end != ',') break;
      p = end + 1;
    }
    if (row.size() != header.size())
      throw InputError(path + ": line " + std::to_string(n) + " has " + std::to_string(row.size()) +
                       " fields, the header " + std::to_string(header.size()));
    for (size_t i : index) values.push_back(row[i]);
  }
  return values;
}

Run readRun(const std::string& metrics_path, const std::string& what) {
  nlohmann::json m;
  try {
    std::ifstream in(metrics_path);
    if (!in) throw InputError(what + " " + metrics_path + ": cannot be read");
    m = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(what + " " + metrics_path + ": not a metrics file (" + e.what() + ")");
  }
  checkResult(m, "run", metrics_path, what);
  Run run;
  std::string csv, model, ee_site, body;
  try {
    const nlohmann::json& c = m.at("config");
    csv = (fs::path(metrics_path).parent_path() / m.at("time_series").get<std::string>()).string();
    // The plant is the arm that moved (its own model when plant.model is set).
    model = c.at("plant").at("model").get<std::string>();
    ee_site = c.at("ee_site").get<std::string>();
    body = c.at("disturbance").at("body").get<std::string>();
    run.solver = m.at("solver").get<std::string>();
    run.budget = std::to_string(m.at("budget").at("iterations").get<int>()) + " it (" +
                 m.at("budget").at("mode").get<std::string>() + ")";
  } catch (const nlohmann::json::exception& e) {
    throw InputError(what + " " + metrics_path + ": not a metrics file of mpcbench run (" +
                     e.what() + ")");
  }
  try {
    run.arm = ArmModel::load(model, ee_site);
  } catch (const std::runtime_error& e) {
    throw InputError(what + " " + metrics_path + ": " + e.what());
  }
  const mjModel* mj = run.arm->mj();
  run.data = run.arm->makeData();
  run.pushed_body = mj_name2id(mj, mjOBJ_BODY, body.c_str());
  std::vector<std::string> wanted = {"t_s",        "ee_x_m",     "ee_y_m",    "ee_z_m",
                                     "target_x_m", "target_y_m", "target_z_m", "force_x_n",
                                     "force_y_n",  "force_z_n"};
  for (int j = 0; j < mj->nq; ++j) wanted.push_back("q_" + std::to_string(j) + "_rad");
  const std::vector<double> values = readColumns(csv, wanted);
  const size_t width = wanted.size();
  if (values.empty()) throw InputError(csv + ": no rows");
  for (size_t i = 0; i < values.size(); i += width) {
    const double* row = values.data() + i;
    run.t_s.push_back(row[0]);
    run.ee_m.insert(run.ee_m.end(), row + 1, row + 4);
    run.target_m.insert(run.target_m.end(), row + 4, row + 7);
    run.force_n.insert(run.force_n.end(), row + 7, row + 10);
    run.q_rad.insert(run.q_rad.end(), row + 10, row + width);
  }
  return run;
}

// A current OpenGL context with no window: EGL on Mesa's surfaceless
// platform, which renders with llvmpipe on the CPU. MuJoCo renders into its
// own offscreen framebuffer, so the context needs no surface.
class OffscreenGl {
 public:
  OffscreenGl() {
    display_ = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor))
      fail("no EGL display (Mesa's surfaceless platform)");
    const EGLint attributes[] = {EGL_RED_SIZE,        8, EGL_GREEN_SIZE,      8,
                                 EGL_BLUE_SIZE,       8, EGL_DEPTH_SIZE,      24,
                                 EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                 EGL_SURFACE_TYPE,    EGL_PBUFFER_BIT,     EGL_NONE};
    EGLConfig config;
    EGLint configs = 0;
    if (!eglChooseConfig(display_, attributes, &config, 1, &configs) || configs < 1)
      fail("no EGL config for desktop OpenGL");
    // MuJoCo's renderer is fixed-function OpenGL: the compatibility profile,
    // which EGL gives desktop GL by default.
    if (!eglBindAPI(EGL_OPENGL_API)) fail("EGL has no desktop OpenGL");
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, nullptr);
    if (context_ == EGL_NO_CONTEXT) fail("no EGL context");
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      fail("the EGL context cannot be made current");
  }
  // The display stays initialised: it is the process's one surfaceless
  // display (eglInitialize again is a no-op), and eglTerminate unloads
  // Mesa's driver, which leaves 112 bytes that LeakSanitizer reports.
  ~OffscreenGl() {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
  }
  OffscreenGl(const OffscreenGl&) = delete;
  OffscreenGl& operator=(const OffscreenGl&) = delete;

 private:
  [[noreturn]] void fail(const std::string& what) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%04x", eglGetError());
    throw std::runtime_error("offscreen rendering: " + what + ", EGL error " + code + " (" +
                             kInstallGl + ")");
  }
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

// Whether name is an executable file in a directory of PATH, as posix_spawnp
// looks it up.
bool onPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty() && access((fs::path(dir) / name).c_str(), X_OK) == 0) return true;
  return false;
}

// ffmpeg reading raw RGB frames on its stdin and writing an H.264 MP4 to a
// temporary beside out; finish() renames it to out when ffmpeg succeeded.
// Anything else (an exception on the way) removes the temporary.
class Encoder {
 public:
  Encoder(const std::string& out, int width, int height, int fps)
      : out_(out), temporary_(out + ".tmp." + std::to_string(getpid())) {
    if (!onPath("ffmpeg"))
      throw std::runtime_error("render: ffmpeg not found on PATH (apt-get install ffmpeg)");
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    const std::string rate = std::to_string(fps);
    // yuv420p: the pixel format every player decodes.
    std::vector<std::string> args = {"ffmpeg", "-loglevel", "error", "-y", "-f", "rawvideo",
                                     "-pix_fmt", "rgb24", "-s", size, "-r", rate, "-i", "-",
                                     "-c:v", "libx264", "-pix_fmt", "yuv420p", "-f", "mp4",
                                     temporary_};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0)
      throw std::runtime_error(std::string("render: no pipe to ffmpeg: ") + std::strerror(errno));
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
    const int spawned = posix_spawnp(&pid_, "ffmpeg", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(fds[0]);
    if (spawned != 0) {
      close(fds[1]);
      throw std::runtime_error(std::string("render: ffmpeg cannot be started: ") +
                               std::strerror(spawned) + " (apt-get install ffmpeg)");
    }
    pipe_ = fds[1];
    // A dead ffmpeg makes write() fail with EPIPE instead of killing this
    // process with SIGPIPE.
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &ignore, &old_sigpipe_);
  }
  ~Encoder() {
    if (pid_ > 0) stop();
    std::error_code ec;
    fs::remove(temporary_, ec);
    sigaction(SIGPIPE, &old_sigpipe_, nullptr);
  }
  Encoder(const Encoder&) = delete;
  Encoder& operator=(const Encoder&) = delete;

  void write(const std::vector<unsigned char>& frame) {
    for (size_t done = 0; done < frame.size();) {
      const ssize_t n = ::write(pipe_, frame.data() + done, frame.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0)
        throw std::runtime_error("render: ffmpeg stopped reading frames for " + out_ + ": " +
                                 std::strerror(errno));
      done += static_cast<size_t>(n);
    }
  }

  void finish() {
    const int status = stop();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      throw std::runtime_error("render: ffmpeg failed encoding " + out_ +
                               " (its messages above; exit status " + std::to_string(status) + ")");
    std::error_code ec;
    fs::rename(temporary_, out_, ec);
    if (ec) throw std::runtime_error(out_ + ": cannot be written: " + ec.message());
  }

 private:
  // Ends ffmpeg's input and waits for it; its wait status.
  int stop() {
    close(pipe_);
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    return status;
  }
  std::string out_, temporary_;
  pid_t pid_ = -1;
  int pipe_ = -1;
  struct sigaction old_sigpipe_ {};
};

// Rows between the points of a drawn path.
size_t pathStep(const Run& run) {
  const double dt = run.rows() > 1 ? run.t_s[1] - run.t_s[0] : 1.0;
  return std::max<size_t>(1, static_cast<size_t>(std::lround(kPathStep_s / dt)));
}

void addConnector(mjvScene* scn, int type, double width, const double* a, const double* b,
                  const float rgba[4]) {
  if (scn->ngeom >= scn->maxgeom) return;
  mjvGeom* g = scn->geoms + scn->ngeom++;
  mjv_initGeom(g, type, nullptr, nullptr, nullptr, rgba);
  mjv_makeConnector(g, type, width, a[0], a[1], a[2], b[0], b[1], b[2]);
}

// A path through the points of rows [0, end) taken every `step` rows, a line
// width_px pixels wide.
void addPath(mjvScene* scn, const std::vector<double>& xyz, size_t end, size_t step,
             double width_px, const float rgba[4]) {
  for (size_t i = step; i < end + step; i += step) {
    const double* a = xyz.data() + 3 * (i - step);
    const double* b = xyz.data() + 3 * std::min(i, end - 1);
    // A resting point draws nothing (a zero-length connector has no axis).
    if (std::hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]) > 1e-6)
      addConnector(scn, mjGEOM_LINE, width_px, a, b, rgba);
  }
}

// Poses run at `row` and fills scn with the arm and what the issue asks
// for: target path, end-effector path so far, the push force.
void drawRun(Run& run, size_t row, const mjvOption& option, mjvCamera& camera, mjvScene* scn) {
  const mjModel* m = run.arm->mj();
  mjData* d = run.data.get();
  mju_copy(d->qpos, run.q_rad.data() + row * m->nq, m->nq);
  mj_kinematics(m, d);
  mj_camlight(m, d);
  mjv_updateScene(m, d, &option, nullptr, &camera, mjCAT_ALL, scn);
  const size_t step = pathStep(run);
  const float target_rgba[4] = {0.1f, 0.7f, 0.2f, 0.8f}, ee_rgba[4] = {0.1f, 0.3f, 0.9f, 1.0f},
              force_rgba[4] = {0.9f, 0.1f, 0.1f, 1.0f};
  addPath(scn, run.target_m, run.rows(), step, 2, target_rgba);
  addPath(scn, run.ee_m, row + 1, step, 3, ee_rgba);
  const double* f = run.force_n.data() + 3 * row;
  if (run.pushed_body >= 0 && (f[0] != 0 || f[1] != 0 || f[2] != 0)) {
    // The arrow ends at the body's centre of mass, where the force acts.
    // MuJoCo 2.2.2's renderer draws an arrow connector half as long as the
    // points it joins (checked on rendered frames), so the end point given
    // is twice as far from the tail.
    const double* at = d->xipos + 3 * run.pushed_body;
    double tail[3], end[3];
    for (int k = 0; k < 3; ++k) {
      tail[k] = at[k] - kArrowMetresPerNewton * f[k];
      end[k] = at[k] + kArrowMetresPerNewton * f[k];
    }
    addConnector(scn, mjGEOM_ARROW, 0.015, tail, end, force_rgba);
  }
}

}  // namespace

void renderCommand(const std::string& metrics_path, const std::string& out,
                   const RenderOptions& options) {
  checkOutputPath(out, "--out");
  std::vector<Run> runs;
  runs.push_back(readRun(metrics_path, "run"));
  if (!options.beside.empty()) {
    runs.push_back(readRun(options.beside, "--beside"));
    // One GL context holds the meshes and textures of one model.
    if (runs[1].arm->path() != runs[0].arm->path())
      throw InputError("--beside " + options.beside + ": simulates " + runs[1].arm->path() +
                       ", not " + metrics_path + "'s " + runs[0].arm->path());
  }
  const int width = options.width * static_cast<int>(runs.size()), height = options.height;
  double t_end = 0;
  for (const Run& run : runs) t_end = std::max(t_end, run.t_s.back());
  const long frames = std::lround(std::floor(t_end * options.fps + 1e-9)) + 1;

  Encoder encoder(out, width, height, options.fps);
  OffscreenGl gl;
  // The offscreen buffer takes its size from the model it is made for.
  MjModelPtr sized(mj_copyModel(nullptr, runs[0].arm->mj()));
  sized->vis.global.offwidth = width;
  sized->vis.global.offheight = height;
  // llvmpipe renders on the CPU: the default 4096 x 4096 shadow map took over
  // a quarter of its time per frame, 4x multisampling a third.
  sized->vis.quality.shadowsize = 1024;
  sized->vis.quality.offsamples = 0;
  mjrContext context;
  mjr_defaultContext(&context);
  struct FreeContext {  // also what a failed mjr_makeContext made
    mjrContext* c;
    ~FreeContext() { mjr_freeContext(c); }
  } free_context{&context};
  try {
    mjr_makeContext(sized.get(), &context, mjFONTSCALE_150);
  } catch (const MujocoError& e) {
    throw std::runtime_error(std::string("offscreen rendering: MuJoCo found no OpenGL (") +
                             e.what() + ") (" + kInstallGl + ")");
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &context);
  if (context.currentBuffer != mjFB_OFFSCREEN)
    throw std::runtime_error("offscreen rendering: MuJoCo has no offscreen framebuffer (" +
                             std::string(kInstallGl) + ")");

  mjvOption option;
  mjv_defaultOption(&option);
  // A view from the front and to the side: the circle's plane (x = const)
  // at an angle, the arm's base to the left.
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  camera.type = mjCAMERA_FREE;
  camera.lookat[0] = 0.35;
  camera.lookat[1] = 0.0;
  camera.lookat[2] = 0.35;
  camera.distance = 1.4;
  camera.azimuth = 150;
  camera.elevation = -15;
  std::vector<mjvScene> scenes(runs.size());
  struct FreeScenes {
    std::vector<mjvScene>& s;
    ~FreeScenes() {
      for (mjvScene& scn : s) mjv_freeScene(&scn);
    }
  } free_scenes{scenes};
  for (size_t r = 0; r < runs.size(); ++r) {
    mjv_defaultScene(&scenes[r]);
    const mjModel* m = runs[r].arm->mj();
    // The model's geoms, the two paths and the arrow.
    const size_t paths = 2 * (runs[r].rows() / pathStep(runs[r]) + 1);
    mjv_makeScene(m, &scenes[r], m->ngeom + static_cast<int>(paths) + 1);
  }

  std::vector<unsigned char> pixels(3 * static_cast<size_t>(width) * height), frame(pixels.size());
  std::vector<size_t> row(runs.size(), 0);
  const size_t stride = 3 * static_cast<size_t>(width);
  for (long k = 0; k < frames; ++k) {
    const double t = static_cast<double>(k) / options.fps;
    for (size_t r = 0; r < runs.size(); ++r) {
      Run& run = runs[r];
      while (row[r] + 1 < run.rows() && run.t_s[row[r] + 1] <= t + 1e-9) ++row[r];
      const mjrRect viewport{static_cast<int>(r) * options.width, 0, options.width, height};
      drawRun(run, row[r], option, camera, &scenes[r]);
      mjr_render(viewport, &scenes[r], &context);
      const double* f = run.force_n.data() + 3 * row[r];
      char push[64] = "none", values[256];
      if (f[0] != 0 || f[1] != 0 || f[2] != 0)
        std::snprintf(push, sizeof push, "(%g, %g, %g) N", f[0], f[1], f[2]);
      std::snprintf(values, sizeof values, "%s\n%s\n%.2f s\n%s", run.solver.c_str(),
                    run.budget.c_str(), run.t_s[row[r]], push);
      mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, "solver\nbudget\ntime\npush", values,
                  &context);
    }
    mjr_readPixels(pixels.data(), nullptr, mjrRect{0, 0, width, height}, &context);
    // OpenGL's rows run bottom to top, a video's top to bottom.
    for (int y = 0; y < height; ++y)
      std::memcpy(frame.data() + y * stride, pixels.data() + (height - 1 - y) * stride, stride);
    encoder.write(frame);
  }
  encoder.finish();
}

}  // namespace mpc
