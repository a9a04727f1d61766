// mpcbench and the regression gate (harness/orchestration/gate.py) as a user runs them:
// exit codes, messages, files.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "harness/app/config.h"
#include "harness/loop/tasks/registry.h"
#include "harness_support.h"
#include "problems/constraints/constraint_set.h"
#include "problems/costs/terms.h"
#include "solvers/parameter_table.h"
#include "solvers/registry.h"
#include "support.h"

namespace mpc {
namespace {

namespace fs = std::filesystem;

using test::kCircle;

struct Outcome {
  int code;
  std::string out, err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("mpcbench_cli_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `mpcbench ARGS` from `cwd` (the repo root unless given).
  Outcome mpcbench(const std::string& args, const fs::path& cwd = MPC_SOURCE_DIR) {
    return shell(std::string(MPCBENCH_EXE) + " " + args, cwd);
  }

  // Runs the gate (python3 -m harness.orchestration.gate ARGS) against this build's mpcbench.
  Outcome gate(const std::string& args) {
    return shell("/usr/bin/python3 -m harness.orchestration.gate --mpcbench " +
                     std::string(MPCBENCH_EXE) + " " + args,
                 MPC_SOURCE_DIR);
  }

  Outcome shell(const std::string& command_line, const fs::path& cwd) {
    const fs::path err = dir_ / "stderr.txt";
    const std::string command =
        "cd '" + cwd.string() + "' && " + command_line + " 2>'" + err.string() + "'";
    FILE* pipe = popen(command.c_str(), "r");
    std::string out;
    char buffer[4096];
    for (size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
    const int status = pclose(pipe);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, slurp(err)};
  }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path;
  }

  // The iiwa model with one piece of its text replaced.
  static std::string modelWith(const std::string& from, const std::string& to) {
    std::string xml = slurp(std::string(MPC_SOURCE_DIR) + "/problems/models/iiwa14.xml");
    const size_t at = xml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? xml : xml.replace(at, from.size(), to);
  }

  fs::path dir_;
};

TEST_F(Cli, ListNamesEverySolverScenarioProviderAndModel) {
  const Outcome r = mpcbench("list");
  ASSERT_EQ(r.code, 0) << r.err;
  std::string solvers = "solvers:";
  for (const auto& n : solverNames()) solvers += " " + n;
  EXPECT_NE(r.out.find(solvers + "\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("scenarios: circle disturbance circle-wall circle-joint-limit\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("providers: analytic mujoco-fd\n"), std::string::npos) << r.out;
  std::string tasks = "tasks:";
  for (const std::string& t : taskTypes().names()) tasks += " " + t;
  EXPECT_NE(r.out.find(tasks + "\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("models: iiwa14 iiwa14_authors panda ur5e\n"), std::string::npos) << r.out;
}

TEST_F(Cli, ListMarkdownPrintsTheNamedTableAndNamesAnUnknownOne) {
  const Outcome r = mpcbench("list --markdown solver-params");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, solverParameterTable());
  const Outcome unknown = mpcbench("list --markdown solver-param");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("--markdown: no table 'solver-param' (one of config-keys"),
            std::string::npos)
      << unknown.err;
}

TEST_F(Cli, ListJsonNamesSolversWithRolesTermsFamiliesAndResultKinds) {
  const Outcome r = mpcbench("list --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto list = nlohmann::json::parse(r.out);
  ASSERT_EQ(list["solvers"].size(), solverNames().size());
  for (size_t i = 0; i < solverNames().size(); ++i) {
    EXPECT_EQ(list["solvers"][i]["name"], solverNames()[i]);
    EXPECT_EQ(list["solvers"][i]["roles"], nlohmann::json(solverRoles(solverNames()[i])));
  }
  // Exactly one reference, and it handles what the constrained circles ask of it.
  int references = 0;
  for (const auto& s : list["solvers"])
    for (const auto& role : s["roles"]) {
      EXPECT_TRUE(role == "reference" || role == "handles_constraints" ||
                  role == "handles_control_bounds")
          << role;
      references += role == "reference";
    }
  EXPECT_EQ(references, 1);
  const std::vector<std::string> ipopt = {"reference", "handles_constraints",
                                          "handles_control_bounds"};
  EXPECT_EQ(solverRoles("ipopt"), ipopt);
  EXPECT_EQ(list["tasks"], nlohmann::json(taskTypes().names()));
  EXPECT_TRUE(
      test::holdsInOrder(taskTypes().names(), {"circle", "figure_eight", "waypoints", "trajectory"}));
  EXPECT_EQ(list["providers"], nlohmann::json({"analytic", "mujoco-fd"}));
  EXPECT_EQ(list["scenarios"],
            nlohmann::json({"circle", "disturbance", "circle-wall", "circle-joint-limit"}));
  std::vector<std::string> types, names;
  for (const auto& t : list["cost_terms"]) {
    types.push_back(t["type"]);
    names.push_back(t["default_name"]);
    EXPECT_FALSE(t["residual"].get<std::string>().empty()) << t;
    EXPECT_FALSE(t["keys"].get<std::string>().empty()) << t;
  }
  EXPECT_EQ(types, termTypes().names());
  EXPECT_TRUE(test::holdsInOrder(names, {"state_reg", "ee_tracking", "torque_reg",
                                          "ee_orientation", "joint_velocity"}));
  // The families as the config's echo holds them: its keys, sorted.
  std::vector<std::string> families = constraintTypes().names();
  families.push_back("torque");
  std::sort(families.begin(), families.end());
  EXPECT_EQ(list["constraint_families"], nlohmann::json(families));
  EXPECT_EQ(list["result_kinds"], nlohmann::json({{"run", 1}, {"solve", 1}, {"soak", 1}}));
  EXPECT_EQ(list["models"], nlohmann::json({"iiwa14", "iiwa14_authors", "panda", "ur5e"}));
}

TEST_F(Cli, EverySubcommandHasHelp) {
  for (const auto& [sub, option] :
       {std::pair{"run", "--set"}, {"solve", "--solvers"}, {"list", "--help"}}) {
    const Outcome r = mpcbench(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find(option), std::string::npos) << sub << ": " << r.out;
  }
  EXPECT_EQ(mpcbench("run configs/circle.json --no-such-flag").code, 2);
}

TEST_F(Cli, HelpNamesTheConfigReferenceAndTheExitCodes) {
  const Outcome r = mpcbench("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("configs/README.md"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Exit codes: 0 done"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 bad input"), std::string::npos) << r.out;
}

TEST_F(Cli, WallClockModeSaysTheIterationCapStillApplies) {
  const Outcome r = mpcbench(
      "run configs/circle.json --set duration_s=0.01 --set solver.budget.mode=wall_clock "
      "--set solver.budget.iterations=3 --set solver.warmup_iterations=0 --out " +
      (dir_ / "wall.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("solver.budget.iterations = 3"), std::string::npos) << r.err;
}

TEST_F(Cli, SetOverridesReachTheRunAndItsFiles) {
  const fs::path out = dir_ / "run.json";
  const Outcome r = mpcbench(
      "run configs/circle.json --set duration_s=0.2 --set task.score_from_s=0 "
      "--set solver.name=gd --set solver.budget.iterations=3 "
      "--set 'task.center_m=[0.5,0,0.3]' --out " +
      out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto m = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(m["status"], "ok");
  EXPECT_EQ(m["solver"], "gd");
  // The run's name is what it runs, and its summary line says it.
  EXPECT_EQ(m["run_label"], "iiwa14_authors circle gd 3 it");
  EXPECT_EQ(m["run"]["solver"], "gd");
  EXPECT_EQ(m["run"]["budget"], "3 it");
  EXPECT_EQ(m["scenario"], "circle");
  EXPECT_EQ(r.out.rfind("iiwa14_authors circle gd 3 it: ok, tracking rms ", 0), 0u) << r.out;
  EXPECT_EQ(m["config"]["solver"]["name"], "gd");
  EXPECT_EQ(m["config"]["task"]["center_m"], nlohmann::json({0.5, 0, 0.3}));
  EXPECT_EQ(m["iterations_per_cycle"]["mean"], 3.0);
  EXPECT_EQ(m["cycles"], 200);
  EXPECT_EQ(m["time_series"], "run.csv");
  const std::string csv = slurp(dir_ / "run.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 201);
  EXPECT_EQ(csv.rfind("t_s,target_x_m,", 0), 0u);
  EXPECT_FALSE(test::holdsATemporary(dir_));
}

TEST_F(Cli, UnknownSetKeyIsAnErrorNamingIt) {
  const fs::path out = dir_ / "run.json";
  const Outcome r = mpcbench("run configs/circle.json --set ocp.horizn=3 --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "mpcbench: configs/circle.json: --set ocp.horizn: unknown key\n");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Cli, BadInputExitsTwoNamingFileAndKeyAndWritesNothing) {
  std::string valid_solvers;
  for (const auto& n : solverNames()) valid_solvers += (valid_solvers.empty() ? "" : ", ") + n;
  struct Case {
    std::string name, config, expected;  // config empty: the file does not exist
  };
  const std::vector<Case> cases = {
      {"unknown_key", R"({"ocp": {"horizn": 5}})", "ocp.horizn: unknown key"},
      {"wrong_type", R"({"duration_s": "long"})", "duration_s: must be a number (got \"long\")"},
      {"dt_zero", R"({"ocp": {"dt_s": 0}})", "ocp.dt_s: must be in (0, 1] (got 0)"},
      {"dt_negative", R"({"ocp": {"dt_s": -1}})", "ocp.dt_s: must be in (0, 1] (got -1)"},
      {"horizon_zero", R"({"ocp": {"horizon": 0}})",
       "ocp.horizon: must be an integer in [1, 1000] (got 0)"},
      {"negative_iterations", R"({"solver": {"budget": {"iterations": -4}}})",
       "solver.budget.iterations: must be an integer in [1, 1000000] (got -4)"},
      {"negative_wall_us", R"({"solver": {"budget": {"wall_us": -5}}})",
       "solver.budget.wall_us: must be in (0, 1e+07] (got -5)"},
      {"push_outside", R"({"scenario": "disturbance", "duration_s": 5})",
       "disturbance.pushes[1]: push from 7 s to 8 s is outside the run (duration_s = 5)"},
      {"unknown_solver", R"({"solver": {"name": "newton"}})",
       "solver.name: unknown solver 'newton' (valid: " + valid_solvers + ")"},
      {"missing_config", "", "cannot be read"},
      {"malformed", "{\"duration_s\": 3,\n}", "malformed JSON: parse error at line 2"},
      {"missing_model", R"({"model": "no_such_model.xml"})",
       "model: model file " + (dir_ / "no_such_model.xml").string() + ": cannot be read"},
      {"zero_timestep", R"({"model": "timestep0.xml"})",
       "timestep0.xml: option timestep must be a positive number (got 0)"},
      {"number_overflow", R"({"duration_s": 1e999})", "malformed JSON: number overflow"},
      {"null_vector", R"({"initial_q": null})", "initial_q: must not be null"},
      {"null_push", R"({"scenario": "disturbance", "disturbance": {"pushes": [null]}})",
       "disturbance.pushes[0]: must be an object (got null)"},
      {"world_body", R"({"scenario": "disturbance", "disturbance": {"body": "world"}})",
       "disturbance.body: 'world' is the world body"},
      {"shorter_than_a_cycle",
       R"({"duration_s": 0.0004, "task": {"start_s": 0, "score_to_s": 0.0004}})",
       "duration_s: shorter than one control cycle, the model's timestep 0.001 s"},
      {"empty_score_window", R"({"task": {"score_from_s": 0.0401, "score_to_s": 0.0405}})",
       "task.score_to_s: the scored window from 0.0401 s holds no control cycle"},
      {"negative_payload", R"({"plant": {"payload_kg": -1}})",
       "plant.payload_kg: must be in [0, 1000] (got -1)"},
      {"short_damping", R"({"plant": {"damping": [1, 2]}})",
       "plant.damping: must be an array of 7 numbers (got [1,2])"},
      {"negative_friction", R"({"plant": {"frictionloss": -0.5}})",
       "plant.frictionloss: must be >= 0 (got -0.5)"},
      {"fractional_delay", R"({"plant": {"torque_delay_cycles": 1.5}})",
       "plant.torque_delay_cycles: must be an integer (got 1.5)"},
      {"unknown_plant_key", R"({"plant": {"payload": 1}})", "plant.payload: unknown key"},
      {"plant_timestep", R"({"plant": {"model": "timestep2.xml"}})",
       "plant.model: " + (dir_ / "timestep2.xml").string() + " has timestep 0.002 s"},
      {"unknown_task", R"({"task": {"type": "spiral"}})", "task.type: unknown task type 'spiral'"},
      {"other_types_key", R"({"task": {"type": "figure_eight", "omega_rad_s": 1}})",
       "task.omega_rad_s: unknown key"},
      {"malformed_trajectory", R"({"task": {"type": "trajectory", "file": "bad.csv"}})",
       "task.file: " + (dir_ / "bad.csv").string() + ": line 3, column y: not a finite number"},
  };
  write("bad.csv", "t,x,y,z\n0,0.5,0,0.4\n1,0.5,a,0.4\n");
  write("timestep0.xml", modelWith("timestep=\"0.001\"", "timestep=\"0\""));
  write("timestep2.xml", modelWith("timestep=\"0.001\"", "timestep=\"0.002\""));
  for (const Case& c : cases) {
    const fs::path config =
        c.config.empty() ? dir_ / "absent.json" : write(c.name + ".json", c.config);
    const fs::path out = dir_ / (c.name + "_out.json");
    const Outcome r = mpcbench("run " + config.string() + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << c.name;
    // One line: the file, then the key path and what is wrong with it.
    EXPECT_EQ(r.err.rfind("mpcbench: " + config.string() + ": ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out) || test::holdsATemporary(dir_) ||
                 fs::exists(dir_ / (c.name + "_out.csv")))
        << c.name;
  }
}

TEST_F(Cli, DivergedRunStillWritesValidJson) {
  const fs::path out = dir_ / "diverged.json";
  // Without a tolerance the warm-up iterates, and a 1e30 N m step overflows its rollout.
  const Outcome r = mpcbench(
      "run configs/circle.json --set duration_s=2.1 "
      "--set solver.warmup_tolerance=0 "
      "--set solver.params.alpha=1e30 --out " +
      out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string text = slurp(out);
  const auto m = nlohmann::json::parse(text);
  EXPECT_EQ(m["status"], "diverged");
  EXPECT_EQ(m["diverged_at_cycle"], 0);
  EXPECT_EQ(m["divergence"], "the warm-up solve diverged");
  EXPECT_EQ(m["cycles"], 0);
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "diverged.csv"));
}

TEST_F(Cli, SolveRecordsEachSolversIterationsFromOneGuess) {
  const fs::path out = dir_ / "solve.json";
  const Outcome r = mpcbench(
      "solve configs/circle.json --solvers agd,gd "
      "--set solver.budget.iterations=5 --out " +
      out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto m = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(m["t0_s"], 2.0);  // the circle's start
  EXPECT_TRUE(m["build"].contains("git_commit"));
  EXPECT_EQ(m["kind"], "solve");
  EXPECT_EQ(m["schema"], 1);
  EXPECT_FALSE(m["solvers"].contains("nesterov"));
  for (const char* name : {"agd", "gd"}) {
    const auto& s = m["solvers"].at(name);
    EXPECT_EQ(s["roles"], nlohmann::json(solverRoles(name))) << name;
    ASSERT_EQ(s["iterations"].size(), 5u) << name;
    EXPECT_EQ(s["initial_cost"], m["solvers"]["agd"]["initial_cost"]) << name;
    EXPECT_EQ(s["final_cost"], s["iterations"].back()["cost"]) << name;
    EXPECT_EQ(s["status"], "max_iterations") << name;
    for (size_t k = 1; k < 5; ++k)
      EXPECT_GE(s["iterations"][k]["elapsed_us"], s["iterations"][k - 1]["elapsed_us"]) << name;
  }
  const Outcome bad = mpcbench("solve configs/circle.json --solvers agd,newton --out " +
                               (dir_ / "bad.json").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--solvers: unknown solver 'newton'"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad.json"));
}

TEST_F(Cli, DefaultOutputIsResultsLatestUnderTheWorkingDirectory) {
  const Outcome r =
      mpcbench("run " + kCircle + " --set duration_s=0.05 --set task.score_from_s=0", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "results/latest/circle.json"));
  EXPECT_TRUE(fs::exists(dir_ / "results/latest/circle.csv"));
}

TEST_F(Cli, CommandLineErrorsAreOneLineExitingTwo) {
  std::vector<std::pair<std::string, std::string>> cases = {
      {"frobnicate",
       "mpcbench: unknown command 'frobnicate' (valid: run, solve, soak, list, render)\n"},
      {"run", "mpcbench: config is required (see mpcbench --help)\n"},
      {"run configs/circle.json --bogus",
       "mpcbench: The following argument was not expected: --bogus (see mpcbench --help)\n"},
      {"run configs/circle.json --out ''",
       "mpcbench: --out: must name a file (got an empty path)\n"},
      {"solve configs/circle.json --solvers --out", "mpcbench: --solvers: needs a list of solver "
                                                   "names (got '--out')\n"},
  };
  for (const std::string list : {",", "''", "agd,", ",agd", "agd,,ddp"})
    cases.emplace_back("solve configs/circle.json --solvers " + list,
                       "mpcbench: --solvers: the list has an empty name\n");
  for (const auto& [args, message] : cases) {
    const bool has_out = args.find("--out") != std::string::npos;
    const Outcome r = mpcbench(has_out ? args : args + " --out " + (dir_ / "solve.json").string());
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(r.err, message) << args;
  }
  EXPECT_FALSE(fs::exists(dir_ / "solve.json"));
  // Repeated, the lists add up.
  const Outcome r = mpcbench("solve configs/circle.json --solvers agd --solvers gd "
                             "--set solver.budget.iterations=1 --out " +
                             (dir_ / "two.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto two = nlohmann::json::parse(slurp(dir_ / "two.json"));
  const auto& both = two["solvers"];
  EXPECT_TRUE(both.contains("agd") && both.contains("gd") && !both.contains("ddp"));
}

TEST_F(Cli, AnOutputPathThatIsNotARegularFileIsRefusedBeforeTheRun) {
  fs::create_directories(dir_ / "a_directory.json");
  fs::create_symlink(dir_ / "target.json", dir_ / "link.json");
  for (const std::string out : {"a_directory.json", "link.json", "trailing/"}) {
    for (const char* command : {"run", "solve"}) {
      const Outcome r = mpcbench(std::string(command) + " " + kCircle + " --out " + out, dir_);
      EXPECT_EQ(r.code, 2) << command << " " << out;
      EXPECT_EQ(r.err.rfind("mpcbench: --out ", 0), 0u) << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
  }
  EXPECT_FALSE(fs::exists(dir_ / "target.json"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.json"));
  EXPECT_FALSE(fs::exists(dir_ / "link.csv") || fs::exists(dir_ / "a_directory.csv"));
}

TEST_F(Cli, AnOutputThatCannotBeWrittenIsExitOneNamingIt) {
  // Its directory cannot be made: a file holds that name. (How a failed
  // write undoes the other files is tested in output_test.cpp.)
  std::ofstream(dir_ / "taken") << "a file";
  const fs::path out = dir_ / "taken" / "run.json";
  const Outcome r = mpcbench(
      "run configs/circle.json --set duration_s=0.05 --set task.score_from_s=0 --out " +
      out.string());
  EXPECT_EQ(r.code, 1);
  const std::string error = r.err.substr(r.err.find("mpcbench: "));
  EXPECT_EQ(error.rfind("mpcbench: " + (dir_ / "taken" / "run.csv").string() +
                            ": cannot be written: cannot create its directory: ",
                        0),
            0u)
      << r.err;
  EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1) << r.err;
  EXPECT_EQ(slurp(dir_ / "taken"), "a file");
  EXPECT_FALSE(test::holdsATemporary(dir_));
}

TEST_F(Cli, AMujocoErrorDuringTheRunIsOneLineNamingTheModel) {
  // A stack too small for the contacts of an arm pushed into the floor:
  // MuJoCo's own handler would print, wait for Enter and exit.
  const fs::path model = write("small_stack.xml", modelWith("<mujoco model=\"iiwa14\">",
                                                            "<mujoco model=\"iiwa14\">"
                                                            "<size nstack=\"150\"/>"));
  const fs::path out = dir_ / "run.json";
  const Outcome r = mpcbench(
      "run " + kCircle +
          " --set scenario=disturbance --set duration_s=0.5 --set task.start_s=0 "
          "--set task.score_from_s=0 --set task.score_to_s=0.5 --set solver.warmup_iterations=0 "
          "--set model=" +
          model.string() +
          " --set 'disturbance.pushes=[{\"start_s\": 0, \"duration_s\": 0.4, "
          "\"force_n\": [0, 0, -500]}]' --out " +
          out.string(),
      dir_);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("mpcbench: model file " + model.string() +
                       ": MuJoCo error during the run: Stack overflow"),
            std::string::npos)
      << r.err;
  // The error is the last line (after the run's progress line).
  const std::string error = r.err.substr(r.err.find("mpcbench: "));
  EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out) || fs::exists(dir_ / "MUJOCO_LOG.TXT"));
}

TEST_F(Cli, ASolverDivergingInEqualComputeCalibrationIsADivergedResult) {
  const std::string budget =
      " --set solver.params.alpha=1e12 --set solver.budget.mode=equal_compute ";
  const fs::path run = dir_ / "run.json", solve = dir_ / "solve.json";
  // Tracking from the start, so that the first gradient is not zero.
  Outcome r = mpcbench(
      "run configs/circle.json --set duration_s=0.05 --set task.start_s=0 "
      "--set task.score_from_s=0 --set solver.warmup_iterations=0" +
      budget + "--out " + run.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto m = nlohmann::json::parse(slurp(run));
  EXPECT_EQ(m["status"], "diverged");
  EXPECT_NE(m["divergence"].get<std::string>().find("calibration"), std::string::npos);
  r = mpcbench("solve configs/circle.json --solvers agd,ddp" + budget + "--out " + solve.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto s = nlohmann::json::parse(slurp(solve));
  EXPECT_EQ(s["solvers"]["agd"]["status"], "diverged");
  EXPECT_TRUE(s["solvers"]["agd"]["final_cost"].is_null());
  EXPECT_EQ(s["solvers"]["ddp"]["status"], "max_iterations");
}

TEST_F(Cli, ABadGateFileOrArgumentIsOneLineExitingTwoBeforeAnyRun) {
  const std::string run =
      R"({"name": "r", "config": "circle.json", "solver": "agd", "thresholds": {"x": 1}})";
  const std::string speed =
      R"("speed": {"iterations": 5, "solvers": ["agd", "ddp"], "max_iteration_time_ratio": 1})";
  const std::vector<std::pair<std::string, std::string>> files = {
      {"[]", "the document: must be an object"},
      {"{" + speed + "}", "runs: must be a non-empty array"},
      {R"({"runs": [{}], )" + speed + "}", "runs[0].name: must be a non-empty string"},
      {R"({"runs": [)" + run + "]}", "speed: must be an object"},
      {R"({"runs": [{"name": "r", "config": "circle.json", "solver": "agd", )"
       R"("thresholds": {"x": "1"}}], )" +
           speed + "}",
       "runs[0].thresholds.x: must be a number"},
      {R"({"runs": [{"name": "r", "config": "c.json", "solver": "agd", "thresholds": {}}], )" +
           speed + "}",
       "runs[0].config: no such file configs/c.json"},
  };
  for (const auto& [text, message] : files) {
    const fs::path file = write("gate.json", text);
    const Outcome r = gate("--gate " + file.string());
    EXPECT_EQ(r.code, 2) << text;
    EXPECT_EQ(r.err, "gate: " + file.string() + ": " + message + "\n") << text;
  }
  const fs::path valid = write("valid.json", R"({"runs": [)" + run + "], " + speed + "}");
  const std::vector<std::pair<std::string, std::string>> arguments = {
      {"--margin nan", "gate: --margin nan: must be a number >= 0\n"},
      {"--override sqp:solver.params.alpha=1",
       "gate: --override sqp:solver.params.alpha=1: no gate run uses solver 'sqp' "
       "(runs use: agd)\n"},
  };
  for (const auto& [args, message] : arguments) {
    const Outcome r = gate("--gate " + valid.string() + " " + args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(r.err, message) << args;
  }
  const Outcome r = shell("/usr/bin/python3 -m harness.orchestration.gate --mpcbench "
                          "/no/such/mpcbench --gate " +
                              valid.string(),
                          MPC_SOURCE_DIR);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "gate: --mpcbench /no/such/mpcbench: No such file or directory\n");
}

TEST_F(Cli, GateUpdateRefusesToLearnThresholdsFromADivergedRun) {
  const std::string text =
      R"({"runs": [{"name": "diverging", "config": "circle.json", "solver": "agd",
          "set": {"duration_s": 0.1, "task.start_s": 0, "task.score_from_s": 0,
                  "solver.warmup_iterations": 0, "solver.params.alpha": 1e12},
          "thresholds": {"tracking_error_mm.rms": 100}}],
          "speed": {"iterations": 5, "solvers": ["agd", "ddp"],
                    "max_iteration_time_ratio": 1}})";
  const fs::path file = write("gate.json", text);
  const Outcome r = gate("--gate " + file.string() + " --update");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("not updating, these would fail the next gate: diverging status = diverged"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(slurp(file), text);
}

}  // namespace
}  // namespace mpc
