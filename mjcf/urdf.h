// Importing an object from a URDF file (urdfdom): one link, collision geometry as parts; and the
// one loader of every object input.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "analyzer/object.h"

namespace graspscore {

// Loads a one-link URDF as an object. Each collision element becomes parts: primitives as
// they are, meshes through ReadMeshFile with every mesh of the file (every `o` group of an
// OBJ) one convex part. The mass is the URDF's <inertial> mass unless mass_kg is given; the
// centre of mass and inertia are computed from the collision geometry at uniform density
// (the URDF's inertia and CoM origin are not used; mjcf/README.md says why). The friction is
// a pybullet <contact><lateral_friction> when present. A visual mesh file that is missing is a
// warning (to `warn`, default stderr) and the collision geometry is drawn. Throws InputError
// naming the file.
ObjectModel LoadUrdfObject(const std::string& path, std::optional<double> mass_kg,
                           const std::function<void(const std::string&)>& warn = nullptr);

// Any object input: a URDF (by its .urdf extension) through LoadUrdfObject, else LoadObject
// (built-in name, graspscore.object/1 JSON, mesh file).
// An ACRONYM grasp file (.h5) gives its object (ReadAcronymObject), its mesh found under
// mesh_root (default: the file's folder).
ObjectModel LoadAnyObject(const std::string& spec, std::optional<double> mass_kg, const std::string& mesh_root = "");

}  // namespace graspscore
