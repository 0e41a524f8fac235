// urdfdom at graspscore's boundary, shared by the object (mjcf/urdf.cc) and gripper
// (mjcf/gripper_urdf.cc) importers. Internal to mjcf/ (mjcf/internal/ is not installed).
#pragma once

#include <urdf_model/model.h>
#include <urdf_world/types.h>

#include <filesystem>
#include <string>

#include "analyzer/object.h"
#include "analyzer/pose.h"

namespace graspscore {

// Reads and parses a URDF file (a regular file, valid UTF-8, urdfdom's parse without its
// console messages); its text in *text when given. InputError naming the file otherwise.
urdf::ModelInterfaceSharedPtr ReadUrdfModel(const std::string& path, std::string* text = nullptr);

// A URDF pose as a Pose.
Pose UrdfPose(const urdf::Pose& p);

// Resolves a URDF mesh reference relative to the URDF's folder `dir`; package://<pkg>/rest is
// looked up as rest, then <pkg>/rest, next to the URDF.
std::filesystem::path ResolveUrdfMesh(const std::string& ref, const std::filesystem::path& dir);

// The mass properties an <inertial> states, in its link's frame: the inertia given in the
// frame of <origin> (rotated by its rpy), about the CoM at its xyz. `where` names the link.
GivenMassProperties GivenOf(const urdf::Inertial& in, const std::string& where);

}  // namespace graspscore
