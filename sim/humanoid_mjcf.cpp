#include "sim/humanoid_mjcf.h"

#include <array>
#include <cstdio>

namespace ocean::sim {
namespace {

// A number with every digit a double needs, so that MuJoCo reads back exactly our value.
std::string num(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", x);
  return buffer;
}

template <size_t N>
std::string nums(const std::array<double, N>& a) {
  std::string s;
  for (size_t i = 0; i < N; ++i) {
    if (i > 0) s += ' ';
    s += num(a[i]);
  }
  return s;
}

void write_body(const HumanoidModel& model, int b, const std::string& indent, std::string& out) {
  const HumanoidBody& body = model.bodies[b];
  std::array<double, 3> pos = body.pos;
  if (body.parent < 0) pos[2] = model.start_height;
  out += indent + "<body name=\"" + std::string(body.name) + "\" pos=\"" + nums(pos) +
         "\" quat=\"" + nums(body.quat) + "\">\n";
  const std::string in = indent + "  ";
  if (body.parent < 0)
    out += in +
           "<joint name=\"root\" type=\"free\" limited=\"false\" armature=\"0\" damping=\"0\"/>\n";
  for (int k = 0; k < body.joint_count; ++k) {
    const HumanoidJoint& joint = model.joints[body.joints[k]];
    out += in + "<joint name=\"" + std::string(joint.name) + "\" type=\"hinge\" pos=\"" +
           nums(joint.pos) + "\" axis=\"" + nums(joint.axis) + "\" limited=\"true\" range=\"" +
           num(joint.lower) + " " + num(joint.upper) + "\" stiffness=\"" + num(joint.stiffness) +
           "\" damping=\"" + num(joint.damping) + "\" armature=\"" + num(joint.armature) + "\"/>\n";
  }
  for (int g = 0; g < body.geom_count; ++g) {
    const HumanoidGeom& geom = body.geoms[g];
    if (geom.shape == GeomShape::kCapsule) {
      const std::array<double, 6> fromto{geom.from[0], geom.from[1], geom.from[2],
                                         geom.to[0],   geom.to[1],   geom.to[2]};
      out += in + "<geom name=\"" + std::string(geom.name) + "\" type=\"capsule\" fromto=\"" +
             nums(fromto) + "\" size=\"" + num(geom.radius) + "\"/>\n";
    } else {
      out += in + "<geom name=\"" + std::string(geom.name) + "\" type=\"sphere\" pos=\"" +
             nums(geom.from) + "\" size=\"" + num(geom.radius) + "\"/>\n";
    }
  }
  for (int c = 0; c < kHumanoidBodies; ++c)
    if (model.bodies[c].parent == b) write_body(model, c, in, out);
  out += indent + "</body>\n";
}

}  // namespace

std::string humanoid_mjcf(const HumanoidModel& model, const HumanoidMjcfOptions& options) {
  const std::string friction = num(model.friction) + " 0.1 0.1";
  std::string out = "<mujoco model=\"ocean_humanoid\">\n";
  out += "  <compiler angle=\"radian\" inertiafromgeom=\"true\"/>\n";
  out += "  <option timestep=\"" + num(model.timestep) + "\" gravity=\"0 0 " + num(-model.gravity) +
         "\" integrator=\"" + std::string(options.integrator) + "\" solver=\"" +
         std::string(options.solver) + "\" iterations=\"" + std::to_string(options.iterations) +
         "\"/>\n";
  out += "  <default>\n";
  out += "    <geom contype=\"1\" conaffinity=\"1\" condim=\"1\" margin=\"0.001\" friction=\"" +
         friction + "\" density=\"" + num(model.density) + "\"/>\n";
  out += "    <motor ctrllimited=\"true\" ctrlrange=\"" + num(-model.ctrl_limit) + " " +
         num(model.ctrl_limit) + "\"/>\n";
  out += "  </default>\n";
  out += "  <worldbody>\n";
  out += "    <geom name=\"floor\" type=\"plane\" size=\"20 20 0.125\" condim=\"3\" friction=\"" +
         friction + "\"/>\n";
  write_body(model, 0, "    ", out);
  out += "  </worldbody>\n";
  out += "  <actuator>\n";
  for (const HumanoidJoint& joint : model.joints)
    out += "    <motor name=\"" + std::string(joint.name) + "\" joint=\"" +
           std::string(joint.name) + "\" gear=\"" + num(joint.gear) + "\"/>\n";
  out += "  </actuator>\n";
  out += "</mujoco>\n";
  return out;
}

}  // namespace ocean::sim
