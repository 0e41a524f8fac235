// Grippers from URDF: a parallel gripper (a palm link and two prismatic fingers) imported into
// an MJCF gripper of fetch_gripper.xml's structure and a graspscore.gripper/1 spec; and the one
// loader of every --gripper input (fetch, panda, a spec file, a URDF).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "analyzer/gripper.h"

namespace graspscore {

struct GripperUrdfOptions {
  std::string palm_link;                         // the link the fingers slide on ("": the root link)
  std::optional<Eigen::Vector3d> approach_axis;  // G's +x in the palm frame (default: towards the pads)
  bool strict_inertia = false;                   // refuse an invalid inertia instead of taking the geometry's
  std::function<void(const std::string&)> warn;  // where warnings go (default: stderr)
};

// Imports a parallel gripper from a URDF (mjcf/README.md, "Grippers from URDF"):
// - the fingers: the palm's two prismatic child joints, moving in opposite directions along one
//   axis, each from 0 to the same upper limit (max opening: their sum); the first is the +y
//   finger; the grip force is the smaller effort limit (the squeeze each finger can push with);
// - G: +y the first finger's axis, +x the approach, +z = x × y, its origin between the pads'
//   inner faces, which must touch (within 1 mm) at zero travel; the mapping is stated in
//   spec.frame;
// - the pads: each finger's collision element nearest the closing plane; the pad models
//   (dome, box, grid) are sized to it;
// - collision boxes, cylinders and spheres as they are (links fixed to the palm or a finger
//   included); a mesh as its convex hull; masses and inertias from <inertial> (required); an
//   inertia that is no rigid body's (not positive definite, all zero, the triangle inequality
//   violated) is the link's collision geometry's at the stated mass, with a warning
//   (options.strict_inertia: refused);
// - every number through the range table (analyzer/ranges.h: sizes, origins, vertices, scales,
//   axes, travel, effort, masses, inertias), each finger's geometry within kFingerPalmGapM of
//   the palm's, the pads facing each other;
// - the visuals drawn in renders (geom group kVisualGroup), the collision geometry hidden there
//   for the links they draw; a visual mesh file that is missing: a warning, that link's
//   collision geometry drawn;
// - the simulation settings (solver, contacts, the coupling, the force-limited actuator) are
//   fetch_gripper.xml's;
// - torque-model parameters, clustering and ranking: the shipped Fetch's, marked as not
//   calibrated for this gripper in tau_max_source.
// The MJCF is held in spec.mjcf_files. InputError naming the file, link or joint otherwise.
GripperSpec ImportGripperUrdf(const std::string& path, const GripperUrdfOptions& options = {});

// The built-in grippers' names (fetch, panda).
std::vector<std::string> BuiltinGripperNames();

// Any --gripper input: "" or a built-in name, a graspscore.gripper/1 file (one with "urdf"
// imports that URDF, beside the file, with the options in "urdf_import", and its other fields
// replace the imported ones), or a URDF (by its .urdf extension). `import`'s strict_inertia and
// warn apply to a URDF's import (a spec's urdf_import gives the palm link and approach axis).
GripperSpec LoadGripper(const std::string& arg, const GripperUrdfOptions& import = {});

// Writes the spec (<dir>/<name>_gripper.json) and, for an imported gripper, its MJCF files
// beside it, so that LoadGripper of the written spec gives the same gripper. Returns the
// spec.s path.
std::string WriteGripperFiles(const GripperSpec& spec, const std::string& dir);

}  // namespace graspscore
