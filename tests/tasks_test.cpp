// The task types of harness/loop/tasks/: each one's geometry and time law exactly,
// the trajectory file's interpolation and its errors, and the registry.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "harness/loop/tasks/circle.h"
#include "harness/loop/tasks/figure_eight.h"
#include "harness/loop/tasks/registry.h"
#include "harness/loop/tasks/trajectory.h"
#include "harness/loop/tasks/waypoints.h"
#include "support.h"

namespace mpc {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

// Central differences of a task's position: velocity and acceleration at s.
Vector3d velocity(const Task& task, double s, double h = 1e-5) {
  return (task.position(s + h) - task.position(s - h)) / (2 * h);
}
Vector3d acceleration(const Task& task, double s, double h = 1e-4) {
  return (task.position(s + h) - 2 * task.position(s) + task.position(s - h)) / (h * h);
}

TEST(PlaneBasis, IsOrthonormalAndRightHandedWithTheNormal) {
  for (const Vector3d& n : {Vector3d(1, 0, 0), Vector3d(1, 2, 3), Vector3d(0, 0, -2),
                            Vector3d(0, 1, 0)}) {
    const PlaneBasis b = planeBasis(n);
    EXPECT_NEAR(b.across.norm(), 1, 1e-15);
    EXPECT_NEAR(b.up.norm(), 1, 1e-15);
    EXPECT_NEAR(b.across.dot(b.up), 0, 1e-15);
    EXPECT_NEAR(b.across.dot(n), 0, 1e-15);
    EXPECT_NEAR(b.up.dot(n), 0, 1e-15);
    EXPECT_LT((b.across.cross(b.up) - n.normalized()).norm(), 1e-15) << n.transpose();
  }
  // Normal x: across y, up z, exactly (the paper's circle depends on it).
  const PlaneBasis x = planeBasis(Vector3d::UnitX());
  EXPECT_EQ(x.across, Vector3d::UnitY());
  EXPECT_EQ(x.up, Vector3d::UnitZ());
  EXPECT_THROW(planeBasis(Vector3d::Zero()), std::invalid_argument);
}

TEST(CircleTask, WithTheNormalXItIsThePapersCircleBitForBit) {
  const Vector3d p0(0.6, 0, 0.155);
  const CircleTask circle(p0, 0.15, 2.0, Vector3d::UnitX());
  EXPECT_EQ(circle.position(0), p0);
  for (double t = 2.0; t < 19; t += 0.0137) {
    const double s = t - 2.0, phase = 2.0 * s;
    const Vector3d paper = p0 + Vector3d(0, 0.15 * std::sin(phase), 0.15 * (1 - std::cos(phase)));
    ASSERT_EQ(circle.position(s), paper) << "t = " << t;
  }
}

TEST(CircleTask, LiesInItsPlaneAtItsRadiusWithItsPeriod) {
  const Vector3d p0(0.4, -0.1, 0.5), normal(1, 1, 2);
  const double radius = 0.12, omega = 3.0, period = 2 * M_PI / omega;
  const CircleTask circle(p0, radius, omega, normal);
  const Vector3d centre = circle.centre();
  EXPECT_NEAR((centre - p0).norm(), radius, 1e-15);
  for (double s = 0; s < 2 * period; s += 0.01) {
    const Vector3d p = circle.position(s);
    ASSERT_NEAR((p - centre).norm(), radius, 1e-15) << s;
    ASSERT_NEAR((p - centre).dot(normal.normalized()), 0, 1e-15) << s;
    ASSERT_LT((circle.position(s + period) - p).norm(), 1e-14) << s;
    // The speed is r w everywhere.
    ASSERT_NEAR(velocity(circle, s).norm(), radius * omega, 1e-8) << s;
  }
  // Half a period later it is across the centre from the start.
  EXPECT_LT((circle.position(period / 2) - (2 * centre - p0)).norm(), 1e-15);
  // It starts along `across`.
  EXPECT_LT((velocity(circle, 0).normalized() - planeBasis(normal).across).norm(), 1e-9);
}

TEST(FigureEightTask, IsAGeronoLemniscateThroughItsStartWithItsPeriod) {
  const Vector3d p0(0.45, 0, 0.5), normal(0, 0, 1);
  const double a = 0.15, period = 4.0;
  const FigureEightTask eight(p0, a, period, normal);
  const PlaneBasis b = planeBasis(normal);
  EXPECT_EQ(eight.position(0), p0);
  EXPECT_LT((eight.position(period / 2) - p0).norm(), 1e-15);
  EXPECT_LT((eight.position(period / 4) - (p0 + a * b.across)).norm(), 1e-15);
  EXPECT_LT((eight.position(3 * period / 4) - (p0 - a * b.across)).norm(), 1e-15);
  double highest = 0;
  for (double s = 0; s < period; s += 0.001) {
    const Vector3d d = eight.position(s) - p0;
    const double x = d.dot(b.across), y = d.dot(b.up);
    ASSERT_NEAR(d.dot(normal), 0, 1e-15) << s;
    ASSERT_NEAR(a * a * y * y, x * x * (a * a - x * x), 1e-15) << s;
    ASSERT_LT((eight.position(s + period) - eight.position(s)).norm(), 1e-14) << s;
    highest = std::max(highest, y);
  }
  EXPECT_NEAR(highest, a / 2, 1e-6);  // at phi = pi / 4
}

TEST(WaypointsTask, PassesEachWaypointAtItsTimeAtRest) {
  const std::vector<Waypoint> points = {{0.5, {0.4, 0, 0.5}},
                                        {1.5, {0.5, 0.2, 0.3}},
                                        {2.0, {0.3, -0.1, 0.6}},
                                        {3.5, {0.4, 0, 0.5}}};
  const WaypointsTask task(points);
  // Held before the first waypoint and after the last.
  EXPECT_EQ(task.position(0), points[0].position_m);
  EXPECT_EQ(task.position(100), points[3].position_m);
  for (const Waypoint& w : points) {
    EXPECT_EQ(task.position(w.time_s), w.position_m) << w.time_s;
    EXPECT_LT(velocity(task, w.time_s).norm(), 1e-8) << w.time_s;
    EXPECT_LT(acceleration(task, w.time_s).norm(), 1e-2) << w.time_s;
  }
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    const Waypoint &from = points[i], &to = points[i + 1];
    const double T = to.time_s - from.time_s;
    const Vector3d delta = to.position_m - from.position_m;
    // Halfway in time is halfway in space, at the peak speed 15/8 |delta| / T.
    const double mid = from.time_s + T / 2;
    EXPECT_LT((task.position(mid) - (from.position_m + delta / 2)).norm(), 1e-15) << i;
    EXPECT_NEAR(velocity(task, mid).norm(), 15.0 / 8 * delta.norm() / T, 1e-8) << i;
    // On the segment's straight line, and the time law's acceleration inside it
    // (at tau = 0.2: (60 tau - 180 tau^2 + 120 tau^3) |delta| / T^2).
    const double s = from.time_s + 0.2 * T;
    const Vector3d offset = task.position(s) - from.position_m;
    EXPECT_LT(offset.cross(delta).norm(), 1e-15) << i;
    EXPECT_NEAR(acceleration(task, s).norm(), 5.76 * delta.norm() / (T * T), 1e-4) << i;
  }
}

TEST(WaypointsTask, RejectsNoWaypointsAndTimesThatDoNotIncrease) {
  EXPECT_THROW(WaypointsTask({}), std::invalid_argument);
  EXPECT_THROW(WaypointsTask({{1.0, Vector3d::Zero()}, {1.0, Vector3d::Ones()}}),
               std::invalid_argument);
}

class TrajectoryFileTest : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = ::testing::TempDir() + "/tasks_test_" + name + ".csv";
    std::ofstream(path) << text;
    return path;
  }
  // The error message of reading the file, or "no error".
  std::string error(const std::string& name, const std::string& text) {
    const std::string path = write(name, text);
    try {
      readTrajectoryFile(path);
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;  // names the file first
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;  // one line
      return what.substr(path.size() + 2);
    }
    return "no error";
  }
};

TEST_F(TrajectoryFileTest, InterpolatesLinearlyAndHoldsAfterTheEnd) {
  const std::string path = write("positions",
                                 "# a comment, then an empty line\n\n"
                                 "t, x, y, z\n"
                                 "0, 0.4, 0, 0.5\n"
                                 "1, 0.5, 0.2, 0.5\n"
                                 "3, 0.5, 0.2, 0.1\n");
  TrajectoryTask task(path, readTrajectoryFile(path));
  EXPECT_FALSE(task.hasOrientation());
  EXPECT_EQ(task.position(0), Vector3d(0.4, 0, 0.5));
  EXPECT_EQ(task.position(1), Vector3d(0.5, 0.2, 0.5));
  EXPECT_EQ(task.position(3), Vector3d(0.5, 0.2, 0.1));
  EXPECT_LT((task.position(0.25) - Vector3d(0.425, 0.05, 0.5)).norm(), 1e-15);
  EXPECT_LT((task.position(2.5) - Vector3d(0.5, 0.2, 0.2)).norm(), 1e-15);
  EXPECT_EQ(task.position(7), Vector3d(0.5, 0.2, 0.1));
  EXPECT_EQ(task.keys(), nlohmann::json({{"file", path}}));
}

TEST_F(TrajectoryFileTest, SlerpsTheOrientationBetweenSamples) {
  // A quarter turn about z in 2 s, the second quaternion written unnormalised
  // (norm 1 + 4e-4) and on the far hemisphere (-q is the same rotation).
  const double c = std::sqrt(0.5);
  const std::string path = write("orientations",
                                 "t,x,y,z,qw,qx,qy,qz\n"
                                 "0,0,0,0,1,0,0,0\n"
                                 "2,1,0,0," + std::to_string(-c * 1.0004) + ",0,0," +
                                     std::to_string(-c * 1.0004) + "\n");
  TrajectoryTask task(path, readTrajectoryFile(path));
  ASSERT_TRUE(task.hasOrientation());
  EXPECT_NEAR(task.orientation(0).angularDistance(Quaterniond::Identity()), 0, 1e-15);
  const Quaterniond end(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()));
  EXPECT_NEAR(task.orientation(2).angularDistance(end), 0, 1e-6);
  EXPECT_NEAR(task.orientation(9).angularDistance(end), 0, 1e-6);
  // Slerp: at a quarter of the time, a quarter of the angle.
  for (double f : {0.25, 0.5, 0.75}) {
    const Quaterniond q = task.orientation(2 * f);
    EXPECT_NEAR(q.norm(), 1, 1e-12);
    EXPECT_NEAR(q.angularDistance(Quaterniond(Eigen::AngleAxisd(f * M_PI / 2, Vector3d::UnitZ()))),
                0, 1e-6)
        << f;
    EXPECT_LT((task.position(2 * f) - Vector3d(f, 0, 0)).norm(), 1e-15);
  }
}

TEST_F(TrajectoryFileTest, AMalformedFileNamesTheLineAndTheColumn) {
  const std::string header = "t,x,y,z\n";
  EXPECT_EQ(error("header", "time,x,y,z\n0,0,0,0\n"),
            "line 1: the header must be t,x,y,z or t,x,y,z,qw,qx,qy,qz (got 'time,x,y,z')");
  EXPECT_EQ(error("fields", header + "0,0,0,0\n1,0,0\n"), "line 3: has 3 fields, the header 4");
  EXPECT_EQ(error("number", "# comment\n" + header + "0,0,0,0\n1,0,zero,0\n"),
            "line 4, column y: not a finite number (got 'zero')");
  EXPECT_EQ(error("empty_field", header + "0,0,,0\n"),
            "line 2, column y: not a finite number (got '')");
  EXPECT_EQ(error("nan", header + "0,0,0,nan\n"),
            "line 2, column z: not a finite number (got 'nan')");
  EXPECT_EQ(error("backwards", header + "0,0,0,0\n1,0,0,0\n1,0,0,0\n"),
            "line 4, column t: must be greater than the previous sample's 1 (got 1)");
  EXPECT_EQ(error("negative", header + "-1,0,0,0\n"), "line 2, column t: must be >= 0 (got -1)");
  EXPECT_EQ(error("quaternion", "t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,0,0,1,1,0,0\n"),
            "line 3, column qw: the quaternion (qw, qx, qy, qz) must be unit (its norm is 1.41421)");
  EXPECT_EQ(error("no_samples", "# only\n" + header), "no samples after the header");
  EXPECT_EQ(error("no_header", ""), "no header line (t,x,y,z)");
  EXPECT_EQ(error("good", header + "0,0,0,0\n"), "no error");
  EXPECT_THROW(readTrajectoryFile(::testing::TempDir() + "/no_such_file.csv"),
               std::invalid_argument);
}

TEST(TaskRegistry, NamesEveryTypeAndRejectsOthers) {
  EXPECT_TRUE(test::holdsInOrder(taskTypeNames(),
                                 {"circle", "figure_eight", "waypoints", "trajectory"}));
  Params keys(nlohmann::json::object(), "task");
  try {
    makeTask("spiral", keys, "");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(e.what(), "unknown task type 'spiral' (valid: " + taskTypes().joinedNames() + ")");
  }
}

}  // namespace
}  // namespace mpc
