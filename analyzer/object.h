// Object models: rigid parts (primitives or closed triangle meshes) with their mass
// properties, friction and resting pose on the table.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "analyzer/pose.h"

namespace graspscore {

enum class Shape { kBox, kCylinder, kCapsule, kSphere, kMesh };

// Name as written in object files: "box", "cylinder", "capsule", "sphere", "mesh".
const char* ShapeName(Shape s);

// A closed triangle mesh in its part frame.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;  // [m]
  std::vector<Eigen::Vector3i> faces;     // counter-clockwise seen from outside
};

// Mass, centre of mass and inertia about the centre of mass, all in one frame.
struct MassProperties {
  double mass_kg = 0.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();  // about com, axes of the frame
};

// One rigid part. Sizes follow MuJoCo's geom conventions so that the scene builder can
// write them as they are: box: half extents; cylinder and capsule: (radius, half-length
// of the cylindrical section along the part's z, unused); sphere: (radius, unused, unused).
struct Part {
  std::string name;
  Shape shape = Shape::kBox;
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  TriangleMesh mesh;                          // only for Shape::kMesh (should be convex for sim)
  Pose X_OP = Pose::Identity();               // part frame P in object frame O
  std::optional<double> density_kgm3;         // one of density or mass is given
  std::optional<double> mass_kg;
  std::array<float, 4> rgba{0.7f, 0.7f, 0.7f, 1.0f};
  std::vector<Eigen::Vector2f> texcoords;     // a drawn mesh's texture coordinate per vertex, or empty
  std::string texture_file;                   // ... and its texture (PNG), or ""
  MassProperties props_O;                     // computed: this part's mass properties in O
};

// Where an object's mass properties (CoM, inertia) come from.
enum class MassSource {
  kGeometry,     // the collision geometry at uniform density, scaled to the mass
  kUrdfInertial, // a URDF's <inertial> (mass, origin, inertia)
  kObjectFile,   // a graspscore.object/1 file's com_m and inertia_kgm2
};

// "geometry", "urdf_inertial", "object_file".
const char* MassSourceName(MassSource s);

// Mass properties an object file states, with where they come from.
struct GivenMassProperties {
  MassProperties props_O;             // as the file gives them (before any --mass)
  MassSource source = MassSource::kUrdfInertial;
  std::string field;                  // the file's field, for errors ("inertial", "inertia_kgm2")
};

struct ObjectModel {
  std::string name;
  std::string source;                 // file it came from, or "builtin:<name>"
  double friction = 0.8;              // object surface sliding friction (gripper pads) [-]
  std::vector<Part> parts;             // the collision geometry
  std::vector<Part> visuals;           // what renders draw instead when given (a URDF's <visual>); no mass
  MassProperties props_O;             // total, in O
  MassSource mass_source = MassSource::kGeometry;   // what props_O came from
  std::optional<GivenMassProperties> given;          // what the file states (used unless geometry is asked for)
  Pose X_WO = Pose::Identity();       // resting pose on the table (lowest point on z = 0)
  std::vector<std::string> files;     // the files it was read from, where recorded (the Python module's
                                      // load_object): inputs of every command that uses it
};

}  // namespace graspscore
