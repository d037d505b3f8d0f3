// A robot described in URDF, read with urdfdom (the ROS parser) into a Model:
// its links become rigid bodies with their inertials, its revolute, continuous
// and fixed joints keep their origins and axes, and a joint's <dynamics> damping
// and friction become its losses (JointLosses). A link without mass on a fixed
// joint is a frame: its children hang from its parent at the composed pose. A
// floating root link without mass (a "world" frame) carries the links welded to
// it as one body, their composite, as Pinocchio's free flyer does.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "postcapture/multibody/model.hpp"

namespace postcapture {

struct UrdfOptions {
  std::string base;       // the link that becomes the root ("": the URDF's root link)
  bool floating = true;   // the root on a free joint (6 DoF), else fixed
};

// The model (finalized) and what of the file it does not carry: each joint's
// position, effort and velocity limits, which the model does not yet model, one
// line per joint.
struct UrdfRobot {
  Model model;
  std::vector<std::string> warnings;
  // Every link of the file as a frame of the model: a body's own frame, or where
  // a link without a body of its own (a frame, or one welded into the base) sits.
  std::map<std::string, FrameRef> links;
  // Each moving joint of the file by its name: the link (body) it moves.
  std::map<std::string, std::string> joints;
};

// std::invalid_argument naming the file (or `source`), the element and the
// parser's message.
UrdfRobot load_urdf(const std::string& path, const UrdfOptions& options = {});
UrdfRobot parse_urdf(const std::string& xml, const std::string& source = "<string>", const UrdfOptions& options = {});

}  // namespace postcapture
