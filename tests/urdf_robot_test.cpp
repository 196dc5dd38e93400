// Reading URDF: what is accepted (fixed joints merged, trees, document order,
// effort limits) and every kind of document that is refused, with its error
// at /robot/urdf naming the joint or link.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <string_view>

#include "core/model/spatial_robot.hpp"
#include "core/scenario/scenario_json.hpp"
#include "core/util/error.hpp"
#include "core/util/json_file.hpp"

namespace ftclab {
namespace {

const char* kInertia1 = R"(<inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)";

std::string link(const std::string& name, const std::string& inertial = kInertia1) {
  return "<link name=\"" + name + "\">" + inertial + "</link>";
}
std::string joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child,
                  const std::string& extra = "") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/>" + extra + "</joint>";
}
std::string robot(const std::string& body) { return "<?xml version=\"1.0\"?><robot name=\"r\">" + body + "</robot>"; }

// The error of reading `xml`, which must fail at /robot/urdf.
std::string refusal(const std::string& xml) {
  try {
    read_urdf(xml);
  } catch (const SpecError& e) {
    EXPECT_EQ(e.path(), "/robot/urdf") << e.what();
    return e.message();
  }
  ADD_FAILURE() << "accepted: " << xml.substr(0, 200);
  return "";
}

TEST(Urdf, JointsInDocumentOrderAndFixedJointsMerged) {
  // j2 is listed before j1 and sits deeper in the tree; "tip" is fixed to l1.
  const std::string xml = robot(
      link("base", R"(<inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>)") +
      link("l1") + link("l2") + link("tip", R"(<inertial><origin xyz="0.5 0 0"/><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)") +
      joint("j2", "continuous", "l1", "l2", R"(<origin xyz="1 0 0"/><axis xyz="0 2 0"/>)") +
      joint("j1", "revolute", "base", "l1", R"(<origin xyz="0 0 1" rpy="0 0 1.5707963267948966"/><axis xyz="0 0 1"/><limit effort="7" velocity="1" lower="-1" upper="1"/>)") +
      joint("fix", "fixed", "l1", "tip", R"(<origin xyz="1 0 0"/>)"));
  const auto r = read_urdf(xml);
  ASSERT_EQ(r->n(), 2);
  EXPECT_EQ(r->joint_names, (std::vector<std::string>{"j2", "j1"}));
  const SpatialBody& l1 = r->bodies.at(r->body_of_joint[1]);
  const SpatialBody& l2 = r->bodies.at(r->body_of_joint[0]);
  EXPECT_EQ(l1.name, "l1");
  EXPECT_EQ(l2.name, "l2");
  EXPECT_EQ(l2.parent, r->body_of_joint[1]);
  EXPECT_LT(r->body_of_joint[1], r->body_of_joint[0]);  // parents first
  EXPECT_NEAR((l2.axis - Eigen::Vector3d::UnitY()).norm(), 0, 1e-15);  // normalised
  EXPECT_TRUE(std::isnan(r->effort_limit[0]));
  EXPECT_EQ(r->effort_limit[1], 7);
  // l1 with tip merged: 2 kg, mass centre at x = 0.75, inertia by the parallel-axis theorem.
  EXPECT_DOUBLE_EQ(l1.mass, 2.0);
  EXPECT_NEAR((l1.com - Eigen::Vector3d(0.75, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR(l1.inertia(0, 0), 0.2, 1e-15);
  EXPECT_NEAR(l1.inertia(1, 1), 0.2 + 2 * 0.75 * 0.75, 1e-15);
  EXPECT_NEAR(l1.inertia(2, 2), 0.2 + 2 * 0.75 * 0.75, 1e-15);
  EXPECT_NEAR((l1.rotation - Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix()).norm(), 0, 1e-12);
}

TEST(Urdf, TheExampleRobotsRead) {
  for (const char* name : {"paper_planar", "arm7_spacecraft", "dual_arm"}) {
    const auto r = read_urdf(read_file_text(std::string(FTCLAB_EXAMPLES_DIR) + "/robots/" + name + ".urdf", "", "URDF"));
    EXPECT_GE(r->n(), 2) << name;
  }
}

TEST(Urdf, RefusesWhatTheDynamicsCannotTake) {
  const std::string base = link("base");
  const auto one = [&](const std::string& type, const std::string& extra = "") {
    return robot(base + link("a") + joint("ja", type, "base", "a", extra));
  };
  // A prismatic joint is locked unless actuated (tests/urdf_joints_test.cpp): alone, nothing is left to control.
  EXPECT_NE(refusal(one("prismatic", R"(<limit effort="1" velocity="1" lower="0" upper="1"/>)")).find("no revolute or continuous joint"), std::string::npos);
  EXPECT_NE(refusal(one("floating")).find("joint 'ja' is floating"), std::string::npos);
  EXPECT_NE(refusal(one("planar")).find("joint 'ja' is planar"), std::string::npos);
  EXPECT_NE(refusal(one("continuous", R"(<axis xyz="0 0 0"/>)")).find("joint 'ja': its <axis>"), std::string::npos);
  EXPECT_NE(refusal(robot(base + link("a", "") + joint("ja", "continuous", "base", "a"))).find("link 'a' (moved by joint 'ja') has no mass"), std::string::npos);
  EXPECT_NE(refusal(robot(link("base", "") + link("a") + joint("ja", "continuous", "base", "a"))).find("the base link 'base' has no mass"), std::string::npos);
  EXPECT_NE(refusal(robot(base + link("a") + joint("ja", "fixed", "base", "a"))).find("no revolute or continuous joint"), std::string::npos);
  EXPECT_NE(refusal(robot(base + link("a", R"(<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)") +
                          joint("ja", "continuous", "base", "a"))).find("link 'a' (moved by joint 'ja'), with the links merged into it: its inertia tensor is not physical"), std::string::npos);
  EXPECT_NE(refusal(robot(base + link("a", R"(<inertial><mass value="-1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>)") +
                          joint("ja", "continuous", "base", "a"))).find("link 'a': negative mass"), std::string::npos);
  EXPECT_NE(refusal(robot(base + link("a", R"(<inertial><mass value="nan"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>)") +
                          joint("ja", "continuous", "base", "a"))).find("link 'a'"), std::string::npos);
  // A loop: a link with two parents; a joint naming a missing link.
  EXPECT_NE(refusal(robot(base + link("a") + link("b") + joint("ja", "continuous", "base", "a") + joint("jb", "continuous", "a", "b") +
                          joint("jc", "continuous", "b", "a"))).find("link 'a' has two parent joints"), std::string::npos);
  EXPECT_NE(refusal(robot(base + link("a") + joint("ja", "continuous", "base", "ghost"))).find("names the link 'ghost'"), std::string::npos);
  // Malformed elements and trees, each named.
  EXPECT_NE(refusal(robot(base + link("a", R"(<inertial><mass value="1"/></inertial>)") + joint("ja", "continuous", "base", "a")))
                .find("link 'a': <inertial> needs <mass> and <inertia>"), std::string::npos);  // urdfdom leaked here
  EXPECT_NE(refusal(one("continuous", R"(<origin xyz="1 2"/>)")).find("joint 'ja': <origin> \"xyz\" must be 3 numbers"), std::string::npos);
  EXPECT_NE(refusal(one("continuous", R"(<origin xyz="1 2 3 4"/>)")).find("must be 3 numbers"), std::string::npos);
  EXPECT_NE(refusal(one("revolute")).find("joint 'ja' is revolute and needs a <limit>"), std::string::npos);
  EXPECT_NE(refusal(one("hinge")).find("joint 'ja' has the unknown type \"hinge\""), std::string::npos);
  EXPECT_NE(refusal(robot(base + link("a") + link("b") + joint("ja", "continuous", "base", "a"))).find("2 root links"), std::string::npos);
  EXPECT_NE(refusal(robot(base + link("a") + link("a") + joint("ja", "continuous", "base", "a"))).find("link 'a' is defined twice"), std::string::npos);
  EXPECT_NE(refusal(robot(base + link("a") + joint("ja", "continuous", "base", "a") + joint("ja", "continuous", "a", "base")))
                .find("joint 'ja' is defined twice"), std::string::npos);
  EXPECT_NE(refusal(robot(base + link("a") + link("b") + joint("ja", "continuous", "base", "a") + joint("jb", "continuous", "b", "b")))
                .find("link 'b' is not connected"), std::string::npos);
  // A point mass on its joint axis (H singular), and numbers beyond 1e9 (overflow).
  EXPECT_NE(refusal(robot(base + link("a", R"(<inertial><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>)") +
                          joint("ja", "continuous", "base", "a"))).find("no moment of inertia about its joint axis"), std::string::npos);
  EXPECT_NE(refusal(one("continuous", R"(<axis xyz="1e200 0 0"/>)")).find("magnitude at most 1e9"), std::string::npos);
  // Decimal numbers only; one below the smallest double is the 0 it rounds to.
  EXPECT_NE(refusal(one("continuous", R"(<axis xyz="0x1p3 0 0"/>)")).find("\"xyz\" must be 3 numbers"), std::string::npos);
  EXPECT_EQ(read_urdf(one("continuous", R"(<origin xyz="1e-400 0 0"/>)"))->bodies.at(1).translation.x(), 0.0);
  EXPECT_NE(refusal(robot(base + link("a", R"(<inertial><mass value="1e308"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>)") +
                          joint("ja", "continuous", "base", "a"))).find("magnitude at most 1e9"), std::string::npos);
  // More than 20 actuated joints.
  std::string chain = base;
  std::string parent = "base";
  for (int i = 0; i <= kMaxLinks; ++i) {
    // append, not "l" + ...: GCC 12 warns falsely (-Wrestrict) on that form.
    const std::string child = std::string("l").append(std::to_string(i));
    chain += link(child);
    chain += joint(std::string("j").append(std::to_string(i)), "continuous", parent, child);
    parent = child;
  }
  EXPECT_NE(refusal(robot(chain)).find("21 actuated joints, more than the 20"), std::string::npos);
}

TEST(Urdf, RefusesHostileDocuments) {
  EXPECT_NE(refusal("<robot name=\"r\"><link name=\"a\">").find("malformed XML"), std::string::npos);
  EXPECT_NE(refusal("not xml at all").find("malformed XML"), std::string::npos);
  EXPECT_NE(refusal("<notarobot/>").find("root element must be <robot>"), std::string::npos);
  EXPECT_NE(refusal(std::string(kMaxUrdfBytes + 1, ' ')).find("more than the"), std::string::npos);
  std::string deep = "<robot name=\"r\">";
  for (int i = 0; i < 100000; ++i) deep += "<a>";
  EXPECT_NE(refusal(deep).find("nests elements deeper"), std::string::npos);
  EXPECT_NE(refusal(std::string("<robot name=\"r\">\0</robot>", 26)).find("NUL"), std::string::npos);
  // Entities are not expanded (TinyXML has no DTD support): the document is read as written or refused.
  const std::string laughs = "<?xml version=\"1.0\"?><!DOCTYPE r [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;\">"
                             "<!ENTITY c \"&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;\">]><robot name=\"&c;\">" + link("base") + "</robot>";
  refusal(laughs);
  const std::string external = "<?xml version=\"1.0\"?><!DOCTYPE r [<!ENTITY x SYSTEM \"file:///etc/passwd\">]>"
                               "<robot name=\"r\">" + link("base") + link("a") + joint("ja", "continuous", "base", "a") +
                               "<link name=\"&x;\"/></robot>";
  try {
    const auto r = read_urdf(external);
    for (const SpatialBody& b : r->bodies) EXPECT_EQ(b.name.find("root:"), std::string::npos);
  } catch (const SpecError& e) {
    EXPECT_EQ(e.path(), "/robot/urdf");
  }
}

TEST(Urdf, ScenarioKeys) {
  const std::string urdf = robot(link("base") + link("a") + joint("ja", "continuous", "base", "a", R"(<limit effort="3" velocity="1"/>)"));
  const nlohmann::json ok = {{"robot", {{"urdf", urdf}}}, {"actuators", {{"torque_limit", "urdf"}}}};
  const Scenario s = scenario_from_json(ok);
  EXPECT_EQ(s.n(), 1);
  EXPECT_EQ(s.actuators.torque_limit, std::vector<double>{3});
  EXPECT_EQ(scenario_to_json(scenario_from_json(scenario_to_json(s))), scenario_to_json(s));
  const auto error_at = [](const nlohmann::json& doc) {
    try {
      scenario_from_json(doc);
    } catch (const SpecError& e) {
      return e.path();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(error_at({{"robot", {{"urdf", urdf}, {"links", nlohmann::json::array()}}}}), "/robot/urdf");
  EXPECT_EQ(error_at({{"robot", {{"urdf_file", "x.urdf"}}}}), "/robot/urdf_file");
  EXPECT_EQ(error_at({{"robot", {{"urdf", 5}}}}), "/robot/urdf");
  EXPECT_EQ(error_at({{"actuators", {{"torque_limit", "urdf"}}}}), "/actuators/torque_limit");  // planar
  const std::string no_effort = robot(link("base") + link("a") + joint("ja", "continuous", "base", "a"));
  EXPECT_EQ(error_at({{"robot", {{"urdf", no_effort}}}, {"actuators", {{"torque_limit", "urdf"}}}}), "/actuators/torque_limit");
}

}  // namespace
}  // namespace ftclab
