// mpcbench: the command line over harness/app/commands.h. Exit codes: 0 done
// (a diverged run is a result), 1 a failure producing or writing a result,
// 2 bad input (command line, config, --set, files), with a one-line message.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <iostream>
#include <sstream>

#include "harness/app/commands.h"
#include "harness/app/config.h"
#include "harness/app/render.h"
#include "harness/loop/soak.h"
#include "solvers/parameter_table.h"

namespace {

int error(const std::string& what, int code) {
  std::string line = what;
  std::replace(line.begin(), line.end(), '\n', ' ');
  std::cerr << "mpcbench: " << line << "\n";
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  // A result past the file size limit (ulimit -f) is a failed write with its
  // one-line error (EFBIG) and no file left, not a process killed mid-write.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"Closed-loop MPC benchmark: AGD, DDP and friends on a torque-controlled arm."};
  app.require_subcommand(1);
  app.footer(
      "Every config key, its default and its unit: configs/README.md.\n"
      "Exit codes: 0 done (a diverged run is a result), 1 a failure producing or writing a "
      "result, 2 bad input (command line, config, --set, files).");
  std::string config, out;
  std::vector<std::string> overrides, solver_lists;
  auto common = [&](CLI::App* sub) {
    sub->add_option("config", config, "scenario config (JSON), e.g. configs/circle.json")
        ->required();
    sub->add_option("--set", overrides,
                    "override a config key: key.path=value, value as JSON or a bare string "
                    "(repeatable)")
        ->allow_extra_args(false);
  };
  CLI::App* run = app.add_subcommand("run", "run the closed loop, write metrics JSON and a CSV");
  common(run);
  run->add_option("--out", out, "metrics file (default results/latest/<config stem>.json)");
  CLI::App* solve =
      app.add_subcommand("solve", "one OCP solve per solver from the same initial guess");
  common(solve);
  // Split here, not by CLI11, whose delimiter lets `--solvers ,` swallow the
  // next option as a value.
  solve
      ->add_option("--solvers", solver_lists,
                   "comma-separated solver names (default: all; repeatable)")
      ->allow_extra_args(false);
  solve->add_option("--out", out, "output file (default results/latest/<config stem>-solve.json)");
  CLI::App* soak = app.add_subcommand(
      "soak", "a long run under seeded random pushes, memory and solve time sampled (JSON)");
  common(soak);
  mpc::SoakOptions soak_options;
  soak->add_option("--out", out, "result file (JSON)")->required();
  soak->add_option("--seed", soak_options.seed, "seeds the random pushes (default 1)");
  soak->add_option("--sample-s", soak_options.sample_s,
                   "simulated seconds per sample (default 10)");
  CLI::App* list = app.add_subcommand("list", "list solvers, scenarios and dynamics providers");
  bool list_json = false;
  list->add_flag("--json", list_json,
                 "as JSON: solvers with their roles, tasks, providers, scenarios, cost terms, "
                 "constraint families, models, result kinds");
  std::string markdown;
  list->add_option("--markdown", markdown,
                   "one of configs/README.md's generated tables, by its block's name:" +
                       [] {
                         std::string names;
                         for (const std::string& n : mpc::readmeTableNames()) names += " " + n;
                         return names;
                       }());
  CLI::App* render = app.add_subcommand(
      "render", "replay a run in MuJoCo offscreen (EGL) to an H.264 MP4 through ffmpeg");
  std::string metrics;
  mpc::RenderOptions render_options;
  render->add_option("metrics", metrics, "metrics file of mpcbench run (its CSV beside it)")
      ->required();
  render->add_option("--out", out, "video file, e.g. RUN.mp4")->required();
  render->add_option("--beside", render_options.beside,
                     "a second run's metrics file, drawn to the right in the same frames");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    // CLI11 says "A subcommand is required" for `mpcbench foo` too.
    const std::string first = argc > 1 ? argv[1] : "";
    bool known = false;
    for (const CLI::App* sub : {run, solve, soak, list, render})
      known |= first == sub->get_name();
    if (!first.empty() && first[0] != '-' && !known)
      return error("unknown command '" + first + "' (valid: run, solve, soak, list, render)", 2);
    return error(std::string(e.what()) + " (see mpcbench --help)", 2);
  }
  if (out.empty() && (run->count("--out") > 0 || solve->count("--out") > 0 ||
                      soak->count("--out") > 0 || render->count("--out") > 0))
    return error("--out: must name a file (got an empty path)", 2);
  try {
    if (*run) {
      const mpc::RunOutput result = mpc::runCommand(config, overrides, out, true);
      std::cout << mpc::runSummary(result) << "\n";
    } else if (*solve) {
      std::vector<std::string> solvers;
      for (const std::string& list : solver_lists) {
        if (!list.empty() && list[0] == '-')  // CLI11 took the next option as the value
          return error("--solvers: needs a list of solver names (got '" + list + "')", 2);
        std::stringstream names(list + ",");  // "a," is "a" and ""
        for (std::string name; std::getline(names, name, ',');) solvers.push_back(name);
      }
      std::cout << mpc::solveCommand(config, solvers, overrides, out) << "\n";
    } else if (*soak) {
      std::cout << mpc::soakCommand(config, overrides, out, soak_options) << "\n";
    } else if (*render) {
      mpc::renderCommand(metrics, out, render_options);
      std::cout << out << "\n";
    } else if (!markdown.empty()) {
      std::cout << mpc::readmeTable(markdown);
    } else {
      std::cout << (list_json ? mpc::listJson().dump(2) + "\n" : mpc::listText());
    }
  } catch (const mpc::InputError& e) {
    return error(e.what(), 2);
  } catch (const std::exception& e) {
    return error(e.what(), 1);
  }
  return 0;
}
