// URDF to SpatialRobot: urdfdom parses the document and builds its link tree;
// this file merges fixed joints, orders the bodies, and checks everything the
// dynamics needs, naming the joint or link at fault.
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <console_bridge/console.h>
#include <mutex>

#include "core/model/spatial_robot.hpp"
#include "core/util/error.hpp"

namespace ftclab {
namespace {

constexpr int kMaxXmlDepth = 64;  // element nesting: the XML parser recurses

// Element nesting depth of an XML text, counted without parsing it, so that a
// hostile document cannot exhaust the stack of the recursive parser.
int xml_depth(const std::string& x) {
  int depth = 0, deepest = 0;
  const std::size_t n = x.size();
  const auto skip_to = [&](std::size_t i, const char* end) {
    const std::size_t k = x.find(end, i);
    return k == std::string::npos ? n : k + std::char_traits<char>::length(end);
  };
  for (std::size_t i = 0; i < n;) {
    if (x[i] != '<') { ++i; continue; }
    if (x.compare(i, 4, "<!--") == 0) { i = skip_to(i + 4, "-->"); continue; }
    if (x.compare(i, 9, "<![CDATA[") == 0) { i = skip_to(i + 9, "]]>"); continue; }
    if (x.compare(i, 2, "<?") == 0 || x.compare(i, 2, "<!") == 0) { i = skip_to(i + 2, ">"); continue; }
    const bool closing = i + 1 < n && x[i + 1] == '/';
    // The tag's end, outside quoted attribute values.
    std::size_t k = i + 1;
    char quote = 0;
    for (; k < n; ++k) {
      if (quote) { if (x[k] == quote) quote = 0; }
      else if (x[k] == '"' || x[k] == '\'') quote = x[k];
      else if (x[k] == '>') break;
    }
    if (closing) --depth;
    else if (!(k < n && x[k - 1] == '/')) deepest = std::max(deepest, ++depth);
    i = k + 1;
  }
  return deepest;
}

// urdfdom reports why a document failed through console_bridge: keep the
// first error instead of printing it. The handler is global, hence the lock.
class ErrorCapture final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first.empty()) first = text;
  }
  std::string first;
};

urdf::ModelInterfaceSharedPtr parse_with_urdfdom(const std::string& xml, std::string& error) {
  static std::mutex lock;
  const std::lock_guard<std::mutex> guard(lock);
  ErrorCapture capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    capture.first = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  error = capture.first;
  return model;
}

// The actuated joints' names in document order (urdfdom keeps them in a map).
std::vector<std::string> joint_order(const std::string& xml, const std::string& path) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error())
    throw SpecError(path, std::string("malformed XML: ") + doc.ErrorDesc() + " (line " +
                              std::to_string(doc.ErrorRow()) + ")");
  const TiXmlElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Value()) != "robot") throw SpecError(path, "the document's root element must be <robot>");
  std::vector<std::string> names;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* type = j->Attribute("type");
    const char* name = j->Attribute("name");
    if (type && name && (std::string(type) == "revolute" || std::string(type) == "continuous")) names.emplace_back(name);
  }
  return names;
}

Eigen::Isometry3d to_isometry(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

bool finite(const Eigen::Isometry3d& T) { return T.matrix().allFinite(); }

// The mass properties of one URDF link in a body frame (T: link frame in body frame).
struct MassPart {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about com
};

MassPart link_mass(const urdf::Link& link, const Eigen::Isometry3d& T, const std::string& path) {
  MassPart part;
  if (!link.inertial) return part;
  const urdf::Inertial& in = *link.inertial;
  const std::string where = "link '" + link.name + "'";
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Eigen::Isometry3d frame = T * to_isometry(in.origin);
  if (!std::isfinite(in.mass) || !I.allFinite() || !finite(frame))
    throw SpecError(path, where + ": its <inertial> has a value that is not a finite number");
  if (in.mass < 0) throw SpecError(path, where + ": negative mass " + std::to_string(in.mass));
  // A physical inertia: principal moments >= 0 satisfying the triangle inequality.
  const Eigen::Vector3d m = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues();
  const double tol = 1e-12 * std::max(1.0, m.cwiseAbs().maxCoeff());
  if (m.minCoeff() < -tol || m[0] + m[1] < m[2] - tol)
    throw SpecError(path, where + ": its inertia tensor is not physical (principal moments " + std::to_string(m[0]) +
                              ", " + std::to_string(m[1]) + ", " + std::to_string(m[2]) +
                              " must be >= 0 and satisfy the triangle inequality)");
  part.mass = in.mass;
  part.com = frame.translation();
  part.inertia = frame.linear() * I * frame.linear().transpose();
  return part;
}

// Adds a part to a body: the combined mass centre, and inertias moved to it
// by the parallel-axis theorem.
void merge_mass(SpatialBody& b, const MassPart& p) {
  const double m = b.mass + p.mass;
  if (p.mass == 0.0 && p.inertia.isZero()) return;
  const Eigen::Vector3d c = m > 0 ? ((b.mass * b.com + p.mass * p.com) / m).eval() : b.com;
  const auto shift = [&](double mass, const Eigen::Vector3d& at) {
    const Eigen::Vector3d d = at - c;
    return (mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose())).eval();
  };
  b.inertia = b.inertia + shift(b.mass, b.com) + p.inertia + shift(p.mass, p.com);
  b.mass = m;
  b.com = c;
}

class TreeBuilder {
 public:
  TreeBuilder(const std::vector<std::string>& order, const std::string& path) : order_(order), path_(path) {
    robot_.joint_names = order;
    robot_.body_of_joint.assign(order.size(), -1);
    robot_.effort_limit.assign(order.size(), NAN);
  }

  SpatialRobot build(const urdf::Link& root) {
    SpatialBody base;
    base.name = root.name;
    robot_.bodies.push_back(base);
    visit(root, 0, Eigen::Isometry3d::Identity());
    for (std::size_t b = 0; b < robot_.bodies.size(); ++b) check_body(robot_.bodies[b], b == 0);
    return std::move(robot_);
  }

 private:
  // Adds `link` (whose frame is T in body b's frame) and its subtree.
  void visit(const urdf::Link& link, int b, const Eigen::Isometry3d& T) {
    if (++links_ > kMaxUrdfLinks) throw SpecError(path_, "more than " + std::to_string(kMaxUrdfLinks) + " links");
    merge_mass(robot_.bodies[b], link_mass(link, T, path_));
    for (std::size_t c = 0; c < link.child_joints.size(); ++c) {
      const urdf::Joint& j = *link.child_joints[c];
      const urdf::Link& child = *link.child_links.at(c);
      const std::string where = "joint '" + j.name + "'";
      const Eigen::Isometry3d origin = T * to_isometry(j.parent_to_joint_origin_transform);
      if (!finite(origin)) throw SpecError(path_, where + ": its <origin> is not finite");
      if (j.type == urdf::Joint::FIXED) {
        if (!origin.translation().isZero()) robot_.bodies[b].ends.push_back(origin.translation());
        visit(child, b, origin);
        continue;
      }
      if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS)
        throw SpecError(path_, where + " is " + type_name(j.type) +
                                   ": only revolute and continuous (actuated) and fixed joints are supported");
      const auto at = std::find(order_.begin(), order_.end(), j.name);
      if (at == order_.end()) throw SpecError(path_, where + " is not a top-level <joint> of the document");
      const int joint = static_cast<int>(at - order_.begin());
      const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
      if (!axis.allFinite() || axis.norm() < 1e-12) throw SpecError(path_, where + ": its <axis> must be a non-zero vector");
      SpatialBody body;
      body.name = child.name;
      body.parent = b;
      body.joint = joint;
      body.rotation = origin.linear();
      body.translation = origin.translation();
      body.axis = axis.normalized();
      if (j.limits && std::isfinite(j.limits->effort) && j.limits->effort > 0) robot_.effort_limit[joint] = j.limits->effort;
      robot_.bodies[b].ends.push_back(origin.translation());
      robot_.body_of_joint[joint] = static_cast<int>(robot_.bodies.size());
      robot_.bodies.push_back(body);
      visit(child, static_cast<int>(robot_.bodies.size()) - 1, Eigen::Isometry3d::Identity());
    }
  }

  void check_body(SpatialBody& b, bool base) const {
    const std::string what = base ? "the base link '" + b.name + "'"
                                  : "link '" + b.name + "' (moved by joint '" + robot_.joint_names[b.joint] + "')";
    if (!(b.mass > 0))
      throw SpecError(path_, what + " has no mass: " + (base ? "the base" : "a moving link") +
                                 " needs an <inertial> with a mass > 0");
    if (base && !(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(b.inertia, Eigen::EigenvaluesOnly).eigenvalues().minCoeff() > 0))
      throw SpecError(path_, what + " needs an inertia tensor with all principal moments > 0");
    if (b.ends.empty() && !b.com.isZero()) b.ends.push_back(b.com);
  }

  static std::string type_name(int type) {
    switch (type) {
      case urdf::Joint::PRISMATIC: return "prismatic";
      case urdf::Joint::FLOATING: return "floating";
      case urdf::Joint::PLANAR: return "planar";
      default: return "of an unknown type";
    }
  }

  const std::vector<std::string>& order_;
  const std::string& path_;
  SpatialRobot robot_;
  int links_ = 0;
};

}  // namespace

std::shared_ptr<const SpatialRobot> read_urdf(const std::string& xml, const std::string& path) {
  if (xml.size() > kMaxUrdfBytes)
    throw SpecError(path, "the URDF document has " + std::to_string(xml.size()) + " bytes, more than the " +
                              std::to_string(kMaxUrdfBytes) + " allowed");
  if (xml.find('\0') != std::string::npos) throw SpecError(path, "the URDF document contains a NUL character");
  if (xml_depth(xml) > kMaxXmlDepth)
    throw SpecError(path, "the URDF document nests elements deeper than " + std::to_string(kMaxXmlDepth) + " levels");
  const std::vector<std::string> order = joint_order(xml, path);
  std::string error;
  const urdf::ModelInterfaceSharedPtr model = parse_with_urdfdom(xml, error);
  if (!model || !model->getRoot())
    throw SpecError(path, "not a valid URDF robot" + (error.empty() ? std::string() : ": " + error));
  if (order.size() > static_cast<std::size_t>(kMaxLinks))
    throw SpecError(path, "the robot has " + std::to_string(order.size()) + " actuated joints, more than the " +
                              std::to_string(kMaxLinks) + " allowed");
  for (std::size_t i = 0; i < order.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (order[i] == order[k]) throw SpecError(path, "joint '" + order[i] + "' is defined twice");
  SpatialRobot robot = TreeBuilder(order, path).build(*model->getRoot());
  if (order.empty()) throw SpecError(path, "the robot has no revolute or continuous joint: nothing to control");
  for (std::size_t j = 0; j < order.size(); ++j)
    if (robot.body_of_joint[j] < 0)
      throw SpecError(path, "joint '" + order[j] + "' does not connect the robot's tree");
  return std::make_shared<const SpatialRobot>(std::move(robot));
}

SpatialRobot scaled(const SpatialRobot& robot, const PlantScales& s) {
  SpatialRobot out = robot;
  for (SpatialBody& b : out.bodies) {
    const double mass_scale = b.joint < 0 ? s.base_mass_scale : s.link_mass_scale.at(b.joint);
    const double inertia_scale = b.joint < 0 ? s.base_inertia_scale : s.link_inertia_scale.at(b.joint);
    b.mass *= mass_scale;
    b.inertia *= inertia_scale;
  }
  return out;
}

}  // namespace ftclab
