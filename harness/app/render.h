// mpcbench render: a run's recorded joint positions replayed in MuJoCo's own
// renderer, offscreen through EGL (Mesa's software renderer: no display, no
// GPU needed), and encoded by ffmpeg to an H.264 MP4.
#pragma once

#include <string>

namespace mpc {

struct RenderOptions {
  std::string beside;             // a second run's metrics file, drawn to the right; "" none
  int width = 640, height = 480;  // pixels per run
  int fps = 30;                   // frames per second of simulated time
};

// Renders the run of metrics_path (a metrics file of `mpcbench run` and the
// CSV it names) to out: frame k shows the arm at t = k / fps (the last
// recorded cycle at or before it), the target path, the end effector's path
// so far, the push force as an arrow at the pushed body while it acts, and
// the solver and time in the top-left corner. With options.beside both runs
// share each frame, side by side, until the longer one ends. out appears
// only when ffmpeg succeeded (written to a temporary beside it, then
// renamed). Throws InputError on an unreadable or incomplete result (a CSV
// without the q_j_rad columns) and std::runtime_error, in one line saying
// what to install, without ffmpeg or an EGL display, or when encoding fails.
void renderCommand(const std::string& metrics_path, const std::string& out,
                   const RenderOptions& options = {});

}  // namespace mpc
