// URDF to SpatialRobot. TinyXML-2 parses the document; this file reads the
// URDF elements the dynamics needs (links' <inertial>, joints' type, parent,
// child, <origin>, <axis>, <limit effort velocity>), builds the tree, merges
// fixed and locked joints, orders the bodies, and checks everything, naming
// the joint or link at fault. Neither urdfdom nor the TinyXML 2.6 it is built on is used:
// tests/fuzz/fuzz_urdf.cpp found urdfdom's error paths leaking (744 bytes for
// an <inertial> without <inertia>) and TinyXML 2.6 reading past its buffer on
// a malformed document, which a service fed hostile documents cannot afford.
// docs/model.md section 9 lists what is read.
#include <tinyxml2.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <string_view>

#include "core/model/spatial_robot.hpp"
#include "core/util/error.hpp"
#include "core/util/json_reader.hpp"

namespace ftclab {
namespace {

constexpr int kMaxXmlDepth = 64;  // element nesting: the XML parser recurses
// Any number of a URDF, in magnitude: sums and products of a thousand links
// stay finite (a kilometre-sized, 1e9-kg robot is still a robot).
constexpr double kMaxMagnitude = 1e9;

// A figure in a message, to four significant digits (1.7e-07, not 0.000000).
std::string figure(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// Why a rotational inertia (about the mass centre) is not physical, or nothing
// if it is: its principal moments must be >= 0 and satisfy the triangle
// inequality, to a relative 1e-12.
std::optional<std::string> unphysical_inertia(const Eigen::Matrix3d& I) {
  const Eigen::Vector3d m = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues();
  const double tol = 1e-12 * std::max(1.0, m.cwiseAbs().maxCoeff());
  if (m.minCoeff() >= -tol && m[0] + m[1] >= m[2] - tol) return std::nullopt;
  return "its inertia tensor is not physical: principal moments " + figure(m[0]) + ", " + figure(m[1]) + ", " +
         figure(m[2]) + " kg m^2 must be >= 0 and satisfy the triangle inequality (the largest misses it by " +
         figure(std::max(-m.minCoeff(), m[2] - m[0] - m[1])) + ")";
}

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

// Reads the attributes of one element; errors name `where` (a link or joint).
class Attributes {
 public:
  Attributes(const tinyxml2::XMLElement& e, std::string where, const std::string& path)
      : e_(e), where_(std::move(where)), path_(path) {}

  std::optional<std::string> text(const char* name) const {
    const char* v = e_.Attribute(name);
    return v ? std::optional<std::string>(v) : std::nullopt;
  }
  std::string required_text(const char* name) const {
    const auto v = text(name);
    if (!v || v->empty()) fail(std::string("needs a \"") + name + "\" attribute");
    return *v;
  }
  // n finite numbers separated by white space.
  std::vector<double> numbers(const char* name, int n) const {
    const std::string s = required_text(name);
    std::vector<double> out;
    const char* p = s.c_str();
    for (int i = 0; i < n; ++i) {
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(p, &end);
      // Decimal numbers only (strtod also reads hex floats, "inf" and "nan");
      // one too small for a double (1e-400) reads as the 0 it rounds to.
      const bool hex = std::string_view(p, end - p).find_first_of("xX") != std::string_view::npos;
      const bool overflow = errno == ERANGE && std::abs(v) >= 1.0;
      if (end == p || hex || overflow || !(std::abs(v) <= kMaxMagnitude)) break;
      out.push_back(v);
      p = end;
    }
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
    if (static_cast<int>(out.size()) != n || *p != '\0')
      fail(std::string("\"") + name + "\" must be " + std::to_string(n) + " number" + (n > 1 ? "s" : "") +
           " of magnitude at most 1e9, got \"" + s.substr(0, 60) + "\"");
    return out;
  }
  double number(const char* name) const { return numbers(name, 1)[0]; }
  [[noreturn]] void fail(const std::string& what) const {
    throw SpecError(path_, where_ + ": <" + e_.Name() + "> " + what);
  }

 private:
  const tinyxml2::XMLElement& e_;
  std::string where_;
  const std::string& path_;
};

// <origin xyz rpy>: absent parts are zero; R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Isometry3d read_origin(const tinyxml2::XMLElement* parent, const std::string& where, const std::string& path) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const tinyxml2::XMLElement* o = parent->FirstChildElement("origin");
  if (!o) return T;
  const Attributes a(*o, where, path);
  if (a.text("xyz")) {
    const auto v = a.numbers("xyz", 3);
    T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  if (a.text("rpy")) {
    const auto r = a.numbers("rpy", 3);
    T.linear() = (Eigen::AngleAxisd(r[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(r[1], Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(r[0], Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
  }
  return T;
}

// The mass properties of one link in its own frame (zero without <inertial>).
struct MassPart {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about com
};

// A raw link's unphysical inertia is only a warning: the dynamics use the
// bodies after merging, which are checked (TreeBuilder::check_body).
MassPart read_inertial(const tinyxml2::XMLElement& link, const std::string& where, const std::string& path,
                       std::vector<std::string>& warnings) {
  MassPart part;
  const tinyxml2::XMLElement* in = link.FirstChildElement("inertial");
  if (!in) return part;
  const tinyxml2::XMLElement* mass = in->FirstChildElement("mass");
  const tinyxml2::XMLElement* inertia = in->FirstChildElement("inertia");
  if (!mass || !inertia) throw SpecError(path, where + ": <inertial> needs <mass> and <inertia>");
  part.mass = Attributes(*mass, where, path).number("value");
  if (part.mass < 0) throw SpecError(path, where + ": negative mass " + figure(part.mass) + " kg");
  const Attributes ia(*inertia, where, path);
  const double ixx = ia.number("ixx"), ixy = ia.number("ixy"), ixz = ia.number("ixz"), iyy = ia.number("iyy"),
               iyz = ia.number("iyz"), izz = ia.number("izz");
  Eigen::Matrix3d I;
  I << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  if (const auto why = unphysical_inertia(I))
    warnings.push_back(where + ": " + *why + "; accepted because the body it belongs to after merging is physical");
  const Eigen::Isometry3d frame = read_origin(in, where, path);
  part.com = frame.translation();
  part.inertia = frame.linear() * I * frame.linear().transpose();
  return part;
}

// Adds a part (given in body b's frame) to a body: the combined mass centre,
// and inertias moved to it by the parallel-axis theorem.
void merge_mass(SpatialBody& b, const MassPart& p) {
  if (p.mass == 0.0 && p.inertia.isZero()) return;
  const double m = b.mass + p.mass;
  const Eigen::Vector3d c = m > 0 ? ((b.mass * b.com + p.mass * p.com) / m).eval() : b.com;
  const auto shift = [&](double mass, const Eigen::Vector3d& at) {
    const Eigen::Vector3d d = at - c;
    return (mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose())).eval();
  };
  b.inertia = b.inertia + shift(b.mass, b.com) + p.inertia + shift(p.mass, p.com);
  b.mass = m;
  b.com = c;
}

MassPart in_frame(const MassPart& p, const Eigen::Isometry3d& T) {
  return {p.mass, T * p.com, T.linear() * p.inertia * T.linear().transpose()};
}

struct Joint {
  std::string name, type, parent, child;
  Eigen::Isometry3d origin;
  Eigen::Vector3d axis;
  double effort = NAN;    // [N m]; NaN: none given
  double velocity = NAN;  // [rad/s]; NaN: none given
  bool movable() const { return type != "fixed"; }
  bool rotates() const { return type == "revolute" || type == "continuous"; }
};

struct Link {
  std::string name;
  MassPart mass;
  std::vector<int> child_joints;  // document order
  int parent_joint = -1;
};

Joint read_joint(const tinyxml2::XMLElement& e, const std::string& path) {
  Joint j;
  j.name = Attributes(e, "a <joint>", path).required_text("name");
  const std::string where = "joint '" + j.name + "'";
  const Attributes a(e, where, path);
  j.type = a.required_text("type");
  if (j.type != "revolute" && j.type != "continuous" && j.type != "prismatic" && j.type != "fixed") {
    if (j.type == "floating" || j.type == "planar")
      throw SpecError(path, where + " is " + j.type +
                                ": only revolute and continuous (actuated or locked), prismatic (locked) and fixed "
                                "joints are supported");
    throw SpecError(path, where + " has the unknown type \"" + j.type + "\"");
  }
  const tinyxml2::XMLElement* parent = e.FirstChildElement("parent");
  const tinyxml2::XMLElement* child = e.FirstChildElement("child");
  if (!parent || !child) throw SpecError(path, where + " needs <parent> and <child>");
  j.parent = Attributes(*parent, where, path).required_text("link");
  j.child = Attributes(*child, where, path).required_text("link");
  j.origin = read_origin(&e, where, path);
  j.axis = Eigen::Vector3d::UnitX();  // URDF's default
  if (const tinyxml2::XMLElement* axis = e.FirstChildElement("axis")) {
    const auto v = Attributes(*axis, where, path).numbers("xyz", 3);
    j.axis = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  if (j.movable() && !(j.axis.norm() > 1e-12)) throw SpecError(path, where + ": its <axis> must be a non-zero vector");
  const tinyxml2::XMLElement* limit = e.FirstChildElement("limit");
  if (j.type == "revolute" && !limit) throw SpecError(path, where + " is revolute and needs a <limit>");
  if (limit) {
    const Attributes la(*limit, where, path);
    if (la.text("effort")) {
      const double effort = la.number("effort");
      if (effort > 0) j.effort = effort;
    }
    if (la.text("velocity")) {
      const double velocity = la.number("velocity");
      if (velocity > 0) j.velocity = velocity;
    }
  }
  return j;
}

// The role of every joint of the document: actuated (its index in the
// controller's order) or held at a position (fixed: 0; locked: its position).
struct JointRoles {
  std::vector<int> actuated;     // per document joint: its actuated index, -1 if fixed or locked
  std::vector<double> position;  // per document joint: where a locked one is held [rad or m]
  std::vector<int> order;        // the actuated joints' document indices, in actuated order
};

// The joints of `choice`, checked against the document; errors at choice_path.
JointRoles joint_roles(const std::vector<Joint>& joints, const UrdfJointChoice& choice, const std::string& choice_path) {
  JointRoles r;
  r.actuated.assign(joints.size(), -1);
  r.position.assign(joints.size(), 0.0);
  std::map<std::string, int> index;
  std::string movable;  // "'a', 'b', ..." for messages
  for (std::size_t k = 0; k < joints.size(); ++k) {
    index[joints[k].name] = static_cast<int>(k);
    if (joints[k].movable()) movable += (movable.empty() ? "'" : ", '") + joints[k].name + "'";
  }
  if (movable.empty()) movable = "none";
  const std::string actuated_path = choice_path + "/actuated_joints";
  if (choice.actuated.empty()) {
    for (std::size_t k = 0; k < joints.size(); ++k)
      if (joints[k].rotates()) r.order.push_back(static_cast<int>(k));
  } else {
    for (std::size_t a = 0; a < choice.actuated.size(); ++a) {
      const std::string& name = choice.actuated[a];
      const std::string p = spec::join(actuated_path, a);
      const auto it = index.find(name);
      if (it == index.end())
        throw SpecError(p, "the URDF has no joint '" + name + "'; its movable joints are " + movable);
      const Joint& j = joints[it->second];
      if (!j.movable()) throw SpecError(p, "joint '" + name + "' is fixed: it cannot be actuated");
      if (j.type == "prismatic")
        throw SpecError(p, "joint '" + name + "' is prismatic: a prismatic joint can be locked (left out of "
                           "actuated_joints, at its robot.locked_positions entry) but not actuated yet");
      if (r.actuated[it->second] >= 0) throw SpecError(p, "joint '" + name + "' is listed twice");
      r.actuated[it->second] = static_cast<int>(a);
      r.order.push_back(it->second);
    }
  }
  for (std::size_t a = 0; a < r.order.size(); ++a) r.actuated[r.order[a]] = static_cast<int>(a);
  for (const auto& [name, value] : choice.locked_positions) {
    const std::string p = spec::join(choice_path + "/locked_positions", name);
    const auto it = index.find(name);
    if (it == index.end()) throw SpecError(p, "the URDF has no joint '" + name + "'; its movable joints are " + movable);
    const Joint& j = joints[it->second];
    if (!j.movable()) throw SpecError(p, "joint '" + name + "' is fixed: it has no position to lock");
    if (r.actuated[it->second] >= 0)
      throw SpecError(p, "joint '" + name + "' is actuated: only a joint left out of actuated_joints is locked");
    if (!(std::abs(value) <= kMaxMagnitude))
      throw SpecError(p, "a locked position must be a number of magnitude at most 1e9, got " + figure(value));
    r.position[it->second] = value;
  }
  return r;
}

// The child frame of joint j held at position q, in its parent's frame.
Eigen::Isometry3d held_frame(const Joint& j, double q) {
  if (!j.movable() || q == 0.0) return j.origin;
  const Eigen::Vector3d a = j.axis.normalized();
  if (j.type == "prismatic") return j.origin * Eigen::Translation3d(q * a);
  return j.origin * Eigen::AngleAxisd(q, a);
}

class TreeBuilder {
 public:
  TreeBuilder(std::map<std::string, Link>& links, const std::vector<Joint>& joints, const JointRoles& roles,
              std::vector<std::string> warnings, const std::string& path)
      : links_(links), joints_(joints), roles_(roles), path_(path) {
    for (std::size_t k = 0; k < joints.size(); ++k)
      if (joints[k].movable() && roles.actuated[k] < 0) robot_.locked_positions[joints[k].name] = roles.position[k];
    for (int k : roles.order) {
      robot_.joint_names.push_back(joints[k].name);
      robot_.effort_limit.push_back(joints[k].effort);
      robot_.velocity_limit.push_back(joints[k].velocity);
    }
    robot_.body_of_joint.assign(robot_.joint_names.size(), -1);
    robot_.warnings = std::move(warnings);
  }

  SpatialRobot build(Link& root) {
    SpatialBody base;
    base.name = root.name;
    robot_.bodies.push_back(base);
    visit(root, 0, Eigen::Isometry3d::Identity());
    if (visited_ != static_cast<int>(links_.size()))
      for (const auto& [name, link] : links_)
        if (link.parent_joint >= 0 && !reached_.count(name))
          throw SpecError(path_, "link '" + name + "' is not connected to the root link '" + root.name +
                                     "' (the joints form a loop)");
    for (std::size_t b = 0; b < robot_.bodies.size(); ++b) check_body(robot_.bodies[b], b == 0);
    return std::move(robot_);
  }

 private:
  // Adds `link` (whose frame is T in body b's frame) and its subtree.
  void visit(Link& link, int b, const Eigen::Isometry3d& T) {
    ++visited_;
    reached_[link.name] = true;
    merge_mass(robot_.bodies[b], in_frame(link.mass, T));
    for (int ji : link.child_joints) {
      const Joint& j = joints_[ji];
      Link& child = links_.at(j.child);
      const int joint = roles_.actuated[ji];
      if (joint < 0) {  // fixed or locked: the child is part of body b
        const Eigen::Isometry3d held = T * held_frame(j, roles_.position[ji]);
        if (!held.translation().isZero()) robot_.bodies[b].ends.push_back(held.translation());
        visit(child, b, held);
        continue;
      }
      const Eigen::Isometry3d origin = T * j.origin;
      SpatialBody body;
      body.name = child.name;
      body.parent = b;
      body.joint = joint;
      body.rotation = origin.linear();
      body.translation = origin.translation();
      body.axis = j.axis.normalized();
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
    if (!(std::isfinite(b.mass) && b.inertia.allFinite() && b.com.allFinite() && b.translation.allFinite()))
      throw SpecError(path_, what + ": its mass properties or frame overflow");
    if (const auto why = unphysical_inertia(b.inertia))
      throw SpecError(path_, what + ", with the links merged into it: " + *why);
    if (base && !(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(b.inertia, Eigen::EigenvaluesOnly).eigenvalues().minCoeff() > 0))
      throw SpecError(path_, what + " needs an inertia tensor with all principal moments > 0");
    if (!base) {
      // A moment about its own axis: a point mass on the axis would make H singular.
      const double axial = b.axis.dot(b.inertia * b.axis) + b.mass * b.com.cross(b.axis).squaredNorm();
      const double scale = b.inertia.trace() + b.mass * b.com.squaredNorm();
      if (!(axial > 1e-12 * scale))
        throw SpecError(path_, what + " has no moment of inertia about its joint axis (a point mass on the axis)");
    }
    if (b.ends.empty() && !b.com.isZero()) b.ends.push_back(b.com);
  }


  std::map<std::string, Link>& links_;
  const std::vector<Joint>& joints_;
  const JointRoles& roles_;
  const std::string& path_;
  SpatialRobot robot_;
  int visited_ = 0;
  std::map<std::string, bool> reached_;
};

std::atomic<long long> urdf_parses{0};

}  // namespace

long long urdf_parse_count() { return urdf_parses.load(); }

std::shared_ptr<const SpatialRobot> read_urdf(const std::string& xml, const std::string& path,
                                              const UrdfJointChoice& choice, const std::string& choice_path) {
  urdf_parses.fetch_add(1, std::memory_order_relaxed);
  if (xml.size() > kMaxUrdfBytes)
    throw SpecError(path, "the URDF document has " + std::to_string(xml.size()) + " bytes, more than the " +
                              std::to_string(kMaxUrdfBytes) + " allowed");
  if (xml.find('\0') != std::string::npos) throw SpecError(path, "the URDF document contains a NUL character");
  if (xml_depth(xml) > kMaxXmlDepth)
    throw SpecError(path, "the URDF document nests elements deeper than " + std::to_string(kMaxXmlDepth) + " levels");
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw SpecError(path, std::string("malformed XML: ") + tinyxml2::XMLDocument::ErrorIDToName(doc.ErrorID()) +
                              " (line " + std::to_string(doc.ErrorLineNum()) + ")");
  const tinyxml2::XMLElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Name()) != "robot") throw SpecError(path, "the document's root element must be <robot>");

  std::map<std::string, Link> links;
  std::vector<std::string> warnings;
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    if (links.size() >= static_cast<std::size_t>(kMaxUrdfLinks))
      throw SpecError(path, "more than " + std::to_string(kMaxUrdfLinks) + " links");
    Link l;
    l.name = Attributes(*e, "a <link>", path).required_text("name");
    l.mass = read_inertial(*e, "link '" + l.name + "'", path, warnings);
    if (!links.emplace(l.name, l).second) throw SpecError(path, "link '" + l.name + "' is defined twice");
  }
  std::vector<Joint> joints;
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    Joint j = read_joint(*e, path);
    for (const Joint& other : joints)
      if (other.name == j.name) throw SpecError(path, "joint '" + j.name + "' is defined twice");
    for (const std::string* l : {&j.parent, &j.child})
      if (!links.count(*l)) throw SpecError(path, "joint '" + j.name + "' names the link '" + *l + "', which is not defined");
    Link& child = links.at(j.child);
    if (child.parent_joint >= 0)
      throw SpecError(path, "link '" + j.child + "' has two parent joints ('" + joints[child.parent_joint].name +
                                "' and '" + j.name + "'): a URDF robot is a tree");
    child.parent_joint = static_cast<int>(joints.size());
    links.at(j.parent).child_joints.push_back(static_cast<int>(joints.size()));
    joints.push_back(std::move(j));
  }
  if (links.empty()) throw SpecError(path, "the robot has no <link>");
  std::vector<std::string> roots;
  for (const auto& [name, link] : links)
    if (link.parent_joint < 0) roots.push_back(name);
  if (roots.size() != 1)
    throw SpecError(path, roots.empty() ? std::string("every link has a parent joint: the joints form a loop")
                                        : "the robot has " + std::to_string(roots.size()) + " root links ('" + roots[0] +
                                              "', '" + roots[1] + "', ...): one, the base, is needed");
  const JointRoles roles = joint_roles(joints, choice, choice_path);
  if (roles.order.size() > static_cast<std::size_t>(kMaxLinks))
    throw SpecError(choice.actuated.empty() ? path : choice_path + "/actuated_joints",
                    "the robot has " + std::to_string(roles.order.size()) + " actuated joints, more than the " +
                        std::to_string(kMaxLinks) + " allowed" +
                        (choice.actuated.empty() ? " (robot.actuated_joints can choose some and lock the rest)" : ""));
  if (roles.order.empty()) throw SpecError(path, "the robot has no revolute or continuous joint: nothing to control");
  SpatialRobot r = TreeBuilder(links, joints, roles, std::move(warnings), path).build(links.at(roots[0]));
  return std::make_shared<const SpatialRobot>(std::move(r));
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
