// URDF joints the controller does not drive: locked joints (revolute and
// prismatic) equal the same robot with those joints written as fixed at their
// positions; robot.actuated_joints chooses and orders the actuated joints;
// inertia is checked on the bodies after merging; the velocity-limit metric
// and the success rule that can require it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>

#include "core/model/spatial_robot.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/sim/simulate.hpp"
#include "core/util/error.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

std::string inertial(double mass, double ixx, double iyy, double izz, const std::string& origin = "") {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "<inertial>%s<mass value=\"%.17g\"/><inertia ixx=\"%.17g\" ixy=\"0\" ixz=\"0\" iyy=\"%.17g\" iyz=\"0\" "
                "izz=\"%.17g\"/></inertial>",
                origin.c_str(), mass, ixx, iyy, izz);
  return buf;
}
std::string link(const std::string& name, const std::string& in) { return "<link name=\"" + name + "\">" + in + "</link>"; }
std::string joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child,
                  const std::string& extra) {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/>" + extra + "</joint>";
}
std::string robot(const std::string& body) { return "<?xml version=\"1.0\"?><robot name=\"r\">" + body + "</robot>"; }
std::string xyz(const Eigen::Vector3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g", v.x(), v.y(), v.z());
  return buf;
}

// An arm with rotated frames: j1 and j3 actuated (kTwoJoints); "elbow_lock"
// (revolute, about z) between them and "finger" (prismatic, a side branch off
// l3) are locked unless written as fixed. `locked_as_fixed` writes them fixed at the
// positions q_elbow and q_finger, composed by hand.
const double kElbow = 0.7, kFinger = 0.03;
const json kTwoJoints = {"j1", "j3"};
const Eigen::Vector3d kFingerXyz(0.2, 0.1, 0.05), kFingerRpy(0.5, 0.1, -0.3);

std::string arm(bool locked_as_fixed) {
  const Eigen::Matrix3d finger_r = (Eigen::AngleAxisd(kFingerRpy.z(), Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(kFingerRpy.y(), Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(kFingerRpy.x(), Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  const Eigen::Vector3d finger_axis = Eigen::Vector3d(1, 2, 0).normalized();
  const std::string elbow =
      locked_as_fixed ? joint("elbow_lock", "fixed", "l1", "l2", "<origin xyz=\"1 0 0\" rpy=\"0 0 " + std::to_string(0.4 + kElbow) + "\"/>")
                      : joint("elbow_lock", "revolute", "l1", "l2",
                              "<origin xyz=\"1 0 0\" rpy=\"0 0 0.4\"/><axis xyz=\"0 0 1\"/><limit effort=\"5\" velocity=\"2\" lower=\"-2\" upper=\"2\"/>");
  const std::string finger =
      locked_as_fixed
          ? joint("finger", "fixed", "l3", "pad", "<origin xyz=\"" + xyz(kFingerXyz + finger_r * (kFinger * finger_axis)) +
                                                      "\" rpy=\"" + xyz(kFingerRpy) + "\"/>")
          : joint("finger", "prismatic", "l3", "pad",
                  "<origin xyz=\"" + xyz(kFingerXyz) + "\" rpy=\"" + xyz(kFingerRpy) +
                      "\"/><axis xyz=\"1 2 0\"/><limit effort=\"20\" velocity=\"0.1\" lower=\"0\" upper=\"0.04\"/>");
  return robot(link("base", inertial(200, 30, 40, 50)) + link("l1", inertial(4, 0.05, 0.3, 0.3, "<origin xyz=\"0.5 0 0\"/>")) +
               link("l2", inertial(3, 0.04, 0.2, 0.2, "<origin xyz=\"0.4 0.1 0\" rpy=\"0.2 0 0\"/>")) +
               link("l3", inertial(2, 0.02, 0.1, 0.1, "<origin xyz=\"0.3 0 0\"/>")) +
               link("pad", inertial(0.5, 0.002, 0.003, 0.004, "<origin xyz=\"0.05 0 0.01\"/>")) +
               joint("j1", "revolute", "base", "l1",
                     "<origin xyz=\"0.3 0.2 0.5\" rpy=\"0.3 -0.2 0.5\"/><axis xyz=\"0 0 1\"/><limit effort=\"50\" velocity=\"1.5\" lower=\"-3\" upper=\"3\"/>") +
               elbow +
               joint("j3", "continuous", "l2", "l3", "<origin xyz=\"0.8 0 0\" rpy=\"0.1 0.2 0.3\"/><axis xyz=\"0 1 0\"/>") + finger);
}

// A short faulted PD run of `robot_json`.
Scenario run_of(const json& robot_json) {
  return scenario_from_json({{"robot", robot_json},
                             {"controller", {{"type", "ctc"}}},
                             {"reference", {{"amplitude", {0.4, 0.3}}, {"frequency", {0.5, 0.7}}}},
                             {"initial", {{"joint_rates", {0.2, -0.1}}}},
                             {"faults", {{{"actuator", 1}, {"start", 0.3}, {"effectiveness", 0.5}}}},
                             {"simulation", {{"duration", 1.0}, {"dt", 0.001}}},
                             {"evaluation", {{"settle_time", 0.5}}}});
}

void expect_same_robot(const SpatialRobot& a, const SpatialRobot& b, double tol) {
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (std::size_t k = 0; k < a.bodies.size(); ++k) {
    const SpatialBody &x = a.bodies[k], &y = b.bodies[k];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.parent, y.parent);
    EXPECT_EQ(x.joint, y.joint);
    EXPECT_NEAR(x.mass, y.mass, tol) << x.name;
    EXPECT_LT((x.com - y.com).norm(), tol) << x.name;
    EXPECT_LT((x.inertia - y.inertia).norm(), tol) << x.name;
    EXPECT_LT((x.rotation - y.rotation).norm(), tol) << x.name;
    EXPECT_LT((x.translation - y.translation).norm(), tol) << x.name;
    EXPECT_LT((x.axis - y.axis).norm(), tol) << x.name;
  }
}

TEST(UrdfJoints, LockedJointsEqualTheSameRobotWrittenWithFixedJoints) {
  const json locked = {{"urdf", arm(false)}, {"actuated_joints", kTwoJoints},
                       {"locked_positions", {{"elbow_lock", kElbow}, {"finger", kFinger}}}};
  const Scenario a = run_of(locked), b = run_of({{"urdf", arm(true)}});
  ASSERT_EQ(a.n(), 2);
  EXPECT_EQ(a.robot.spatial->joint_names, (std::vector<std::string>{"j1", "j3"}));
  EXPECT_EQ(a.robot.spatial->locked_positions, (std::map<std::string, double>{{"elbow_lock", kElbow}, {"finger", kFinger}}));
  expect_same_robot(*a.robot.spatial, *b.robot.spatial, 1e-12);
  const SimResult ra = simulate(a), rb = simulate(b);
  for (const char* m : {"iae", "itae", "max_torque", "control_energy", "final_error", "base_angle_final"})
    EXPECT_NEAR(metric_value(ra.metrics, m), metric_value(rb.metrics, m), 1e-12 * (1 + std::abs(metric_value(rb.metrics, m)))) << m;
  // Locked at 0 by default: a different robot than at kElbow.
  const Scenario zero = run_of({{"urdf", arm(false)}, {"actuated_joints", kTwoJoints}});
  EXPECT_EQ(zero.robot.spatial->locked_positions.at("elbow_lock"), 0.0);
  EXPECT_GT(std::abs(metric_value(simulate(zero).metrics, "iae") - metric_value(ra.metrics, "iae")), 1e-6);
  // The normalised document lists the joints as resolved, and reads back as the same scenario.
  const json doc = scenario_to_json(a);
  EXPECT_EQ(doc["robot"]["actuated_joints"], json({"j1", "j3"}));
  EXPECT_EQ(doc["robot"]["locked_positions"], json({{"elbow_lock", kElbow}, {"finger", kFinger}}));
  EXPECT_EQ(scenario_to_json(scenario_from_json(doc)), doc);
  // Overrides on the normalised document (--set, dispersions): a joint locked by
  // default can become actuated, and a joint's locked position can be added.
  json wider = scenario_to_json(run_of({{"urdf", arm(false)}, {"actuated_joints", kTwoJoints}}));
  EXPECT_EQ(wider["robot"]["locked_positions"], json::object());  // the defaults are not written
  set_by_pointer(wider, "/robot/locked_positions/finger", kFinger);
  set_by_pointer(wider, "/robot/actuated_joints", json({"j1", "elbow_lock", "j3"}));
  for (const char* p : {"/reference/amplitude", "/reference/frequency", "/reference/phase", "/reference/offset",
                        "/initial/joint_angles", "/initial/joint_rates", "/disturbance/amplitude",
                        "/disturbance/frequency", "/disturbance/phase", "/plant/link_mass_scale",
                        "/plant/link_inertia_scale"})
    wider[json::json_pointer(p)].push_back(0.0);
  wider["plant"]["link_mass_scale"][2] = wider["plant"]["link_inertia_scale"][2] = 1.0;
  const Scenario three = scenario_from_json(wider);
  EXPECT_EQ(three.robot.spatial->joint_names, (std::vector<std::string>{"j1", "elbow_lock", "j3"}));
  EXPECT_EQ(three.robot.spatial->locked_positions, (std::map<std::string, double>{{"finger", kFinger}}));
  EXPECT_THROW(set_by_pointer(wider, "/robot/not_a_field", 1), SpecError);
}

TEST(UrdfJoints, ActuatedJointsChooseAndOrderTheControlledJoints) {
  // j3 first, then j1; the elbow actuated too: per-joint arrays and actuators follow that order.
  const json chosen = {{"urdf", arm(false)}, {"actuated_joints", {"j3", "elbow_lock", "j1"}}, {"locked_positions", {{"finger", kFinger}}}};
  const Scenario s = scenario_from_json({{"robot", chosen}});
  const SpatialRobot& r = *s.robot.spatial;
  EXPECT_EQ(r.joint_names, (std::vector<std::string>{"j3", "elbow_lock", "j1"}));
  EXPECT_EQ(r.bodies.at(r.body_of_joint[0]).name, "l3");
  EXPECT_EQ(r.bodies.at(r.body_of_joint[1]).name, "l2");
  EXPECT_EQ(r.bodies.at(r.body_of_joint[2]).name, "l1");
  EXPECT_EQ(r.effort_limit[1], 5);
  EXPECT_EQ(r.velocity_limit[2], 1.5);
  EXPECT_TRUE(std::isnan(r.velocity_limit[0]));  // continuous, no <limit>
  // The same closed loop with the joints numbered the other way: the same run.
  const auto with_order = [&](bool reversed) {
    json robot = {{"urdf", arm(false)}, {"actuated_joints", kTwoJoints},
                  {"locked_positions", {{"elbow_lock", kElbow}, {"finger", kFinger}}}};
    if (reversed) robot["actuated_joints"] = {"j3", "j1"};
    json doc = scenario_to_json(run_of(robot));
    if (reversed)
      for (const char* p : {"/reference/amplitude", "/reference/frequency", "/reference/phase", "/reference/offset",
                            "/initial/joint_angles", "/initial/joint_rates", "/disturbance/amplitude",
                            "/disturbance/frequency", "/disturbance/phase"}) {
        json& v = doc[json::json_pointer(p)];
        v = json::array({v[0], v[1]});
        std::swap(v[0], v[1]);
      }
    if (reversed) doc["faults"][0]["actuator"] = 0;
    return simulate(scenario_from_json(doc)).metrics;
  };
  const Metrics plain = with_order(false), reversed = with_order(true);
  for (const char* m : {"iae", "max_torque", "final_error", "base_angle_final"})
    EXPECT_NEAR(metric_value(plain, m), metric_value(reversed, m), 1e-10 * (1 + std::abs(metric_value(plain, m)))) << m;
}

TEST(UrdfJoints, MistakesInTheChoiceNameTheirPath) {
  const auto error = [](const json& robot) -> std::pair<std::string, std::string> {
    try {
      scenario_from_json({{"robot", robot}});
    } catch (const SpecError& e) {
      return {e.path(), e.message()};
    }
    return {"accepted", ""};
  };
  const std::string urdf = arm(false);
  const auto expect = [&](const json& robot, const std::string& path, const std::string& words) {
    const auto [p, m] = error(robot);
    EXPECT_EQ(p, path) << m;
    EXPECT_NE(m.find(words), std::string::npos) << m;
  };
  expect({{"urdf", urdf}, {"actuated_joints", {"j1", "ghost"}}}, "/robot/actuated_joints/1", "no joint 'ghost'");
  expect({{"urdf", urdf}, {"actuated_joints", {"j1", "j1"}}}, "/robot/actuated_joints/1", "listed twice");
  expect({{"urdf", urdf}, {"actuated_joints", {"finger"}}}, "/robot/actuated_joints/0", "is prismatic");
  expect({{"urdf", urdf}, {"actuated_joints", json::array()}}, "/robot/actuated_joints", "expected 1 to");
  expect({{"urdf", urdf}, {"actuated_joints", {3}}}, "/robot/actuated_joints/0", "expected a string");
  expect({{"urdf", urdf}, {"locked_positions", {{"j1", 0.1}}}}, "/robot/locked_positions/j1", "is actuated");
  expect({{"urdf", urdf}, {"locked_positions", {{"elbow_lock", 0.1}}}}, "/robot/locked_positions/elbow_lock",
         "is actuated");  // revolute: actuated unless actuated_joints leaves it out
  expect({{"urdf", urdf}, {"locked_positions", {{"a/b", 0.1}}}}, "/robot/locked_positions/a~1b", "no joint 'a/b'");
  expect({{"urdf", urdf}, {"locked_positions", {{"finger", "x"}}}}, "/robot/locked_positions/finger", "expected a number");
  expect({{"urdf", urdf}, {"locked_positions", json::array()}}, "/robot/locked_positions", "expected an object");
  expect({{"actuated_joints", {"j1"}}}, "/robot/actuated_joints", "only a URDF robot");
  const std::string fixed = robot(link("base", inertial(10, 1, 1, 1)) + link("a", inertial(1, 0.1, 0.1, 0.1)) +
                                  link("b", inertial(1, 0.1, 0.1, 0.1)) + joint("ja", "continuous", "base", "a", "") +
                                  joint("fix", "fixed", "a", "b", ""));
  expect({{"urdf", fixed}, {"actuated_joints", {"fix"}}}, "/robot/actuated_joints/0", "is fixed");
  expect({{"urdf", fixed}, {"locked_positions", {{"fix", 1.0}}}}, "/robot/locked_positions/fix", "is fixed");
}

TEST(UrdfJoints, InertiaIsCheckedOnTheMergedBodiesAndARawLinkOnlyWarns) {
  // "sensor" misses the triangle inequality by 5.8e-6 kg m^2 (as a humanoid's
  // small link does); fixed to l1, the merged body is physical.
  const std::string sensor = link("sensor", inertial(0.05, 1e-3, 1e-3, 2.0058e-3));
  const std::string base = link("base", inertial(10, 1, 1, 1)) + link("l1", inertial(2, 0.01, 0.02, 0.02));
  const auto r = read_urdf(robot(base + sensor + joint("j1", "continuous", "base", "l1", "") +
                                 joint("mount", "fixed", "l1", "sensor", "<origin xyz=\"0.1 0 0\"/>")));
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_NE(r->warnings[0].find("link 'sensor'"), std::string::npos) << r->warnings[0];
  EXPECT_NE(r->warnings[0].find("5.8e-06"), std::string::npos) << r->warnings[0];  // significant digits, not 0.000000
  // The same link as a moving body of its own is what the dynamics would use: refused.
  try {
    read_urdf(robot(base + sensor + joint("j1", "continuous", "base", "l1", "") +
                    joint("j2", "continuous", "l1", "sensor", "<origin xyz=\"0.1 0 0\"/>")));
    ADD_FAILURE() << "accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.path(), "/robot/urdf");
    EXPECT_NE(e.message().find("link 'sensor' (moved by joint 'j2')"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("0.001, 0.001, 0.002006 kg m^2"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("5.8e-06"), std::string::npos) << e.message();
  }
}

TEST(UrdfJoints, VelocityLimitMetricIsThePeakRatioOfTheTrace) {
  const json robot_json = {{"urdf", arm(false)}, {"actuated_joints", kTwoJoints}};
  Scenario s = run_of(robot_json);
  s.simulation.record_every = 1;
  SimOptions options;
  options.record_trace = true;
  const SimResult r = simulate(s, options);
  // j1 has 1.5 rad/s, j3 none: the ratio is j1's peak |dq1| / 1.5 over the step ends.
  double peak = 0;
  const std::size_t dq1 = r.trace.column("dq1");
  for (std::size_t row = 1; row < r.trace.rows(); ++row) peak = std::max(peak, std::abs(r.trace.at(row, dq1)) / 1.5);
  EXPECT_GT(peak, 0.0);
  EXPECT_DOUBLE_EQ(r.metrics.max_velocity_ratio, peak);
  EXPECT_EQ(r.metrics.max_velocity_ratio_joint, 0);
  EXPECT_TRUE(r.metrics.success || !(r.metrics.max_error_after_settle <= s.evaluation.tolerance));

  // A limit below the peak fails the run only when the scenario asks.
  Scenario strict = s;
  auto tight = std::make_shared<SpatialRobot>(*s.robot.spatial);
  tight->velocity_limit = {peak * 1.5 / 2, NAN};  // half the peak rate
  strict.robot.spatial = tight;
  strict.evaluation.tolerance = 10;  // the tracking criterion passes
  const Metrics loose = simulate(strict).metrics;
  EXPECT_NEAR(loose.max_velocity_ratio, 2.0, 1e-12);
  EXPECT_TRUE(loose.success);
  strict.evaluation.within_velocity_limits = true;
  EXPECT_FALSE(simulate(strict).metrics.success);

  // Planar robots and URDFs without limits have no ratio (null in JSON); asking for it is an error.
  const Metrics planar = simulate(scenario_from_json({{"simulation", {{"duration", 0.2}}}, {"evaluation", {{"settle_time", 0.1}}}})).metrics;
  EXPECT_TRUE(std::isnan(planar.max_velocity_ratio));
  EXPECT_TRUE(metrics_to_json(planar)["max_velocity_ratio"].is_null());
  try {
    scenario_from_json({{"evaluation", {{"within_velocity_limits", true}}}});
    ADD_FAILURE() << "accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.path(), "/evaluation/within_velocity_limits");
  }
}

}  // namespace
}  // namespace ftclab
