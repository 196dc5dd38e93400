// read_urdf (core/model/spatial_robot.hpp) on arbitrary text. Its contract: a
// document is refused with a SpecError at /robot/urdf, or gives a robot the
// dynamics can take: 1 to kMaxLinks joints, each moving one body, parents
// before children, positive masses, finite frames and unit axes.
#include <cmath>
#include <cstdint>
#include <string>

#include "core/model/spatial_robot.hpp"
#include "core/util/error.hpp"
#include "tests/fuzz/fuzz_check.hpp"

using namespace ftclab;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  std::shared_ptr<const SpatialRobot> robot;
  try {
    robot = read_urdf(xml);
  } catch (const SpecError& e) {
    if (e.path() != "/robot/urdf") fuzz::contract_broken("a URDF error not at /robot/urdf", e.what());
    return 0;
  }
  const int n = robot->n();
  if (n < 1 || n > kMaxLinks || static_cast<int>(robot->bodies.size()) != n + 1)
    fuzz::contract_broken("an accepted URDF has a wrong number of joints or bodies", std::to_string(n));
  for (std::size_t b = 0; b < robot->bodies.size(); ++b) {
    const SpatialBody& body = robot->bodies[b];
    const bool ok = body.mass > 0 && std::isfinite(body.mass) && body.inertia.allFinite() && body.com.allFinite() &&
                    body.rotation.allFinite() && body.translation.allFinite() &&
                    (b == 0 ? body.parent == -1 : (body.parent >= 0 && body.parent < static_cast<int>(b) &&
                                                   std::abs(body.axis.norm() - 1) < 1e-12 &&
                                                   robot->body_of_joint.at(body.joint) == static_cast<int>(b)));
    if (!ok) fuzz::contract_broken("an accepted URDF has a body the dynamics cannot take", body.name);
  }
  return 0;
}
