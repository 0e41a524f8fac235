// Grippers from URDF: a parallel gripper (a palm link and two prismatic fingers) imported into
// an MJCF gripper of fetch_gripper.xml's structure and a graspscore.gripper/1 spec; and the one
// loader of every --gripper input (fetch, panda, a spec file, a URDF).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "analyzer/gripper.h"

namespace graspscore {

struct GripperUrdfOptions {
  std::string palm_link;                         // the link the fingers slide on ("": the root link)
  std::optional<Eigen::Vector3d> approach_axis;  // G's +x in the palm frame (default: towards the pads)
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
//   included); a mesh by its bounding box; masses and inertias from <inertial> (required);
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
// replace the imported ones), or a URDF (by its .urdf extension).
GripperSpec LoadGripper(const std::string& arg);

// Writes the spec (<dir>/<name>_gripper.json) and, for an imported gripper, its MJCF files
// beside it, so that LoadGripper of the written spec gives the same gripper. Returns the
// spec.s path.
std::string WriteGripperFiles(const GripperSpec& spec, const std::string& dir);

}  // namespace graspscore
