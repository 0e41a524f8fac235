// How the finger pads touch the object: the pad contact model and its contact parameters, one
// description that the scene (mjcf/scene.h composes the MuJoCo model from it) and the statics
// analysis (analyzer/statics.h) both read, so that the two cannot disagree about μ's partners:
// the patch radius, condim, the dome's shape.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

namespace graspscore {

// The pad contact model (mjcf/README.md, "Pad contact models").
enum class PadModel {
  kDome,  // one shallow ellipsoid per pad: one well-placed contact, torsion from condim ≥ 4
  kBox,   // one box per pad: box–box pairs give a patch of contacts, other pairs one contact
  kGrid,  // 5 × 3 small boxes per pad: a sampled pressure patch for every object shape
};

// "dome", "box", "grid".
const char* PadModelName(PadModel m);

// Parses a pad model name; throws InputError naming where/field otherwise.
PadModel PadModelFromName(const std::string& name, const std::string& where,
                          const std::string& field);

// Contact parameters of the finger–object contacts. The sliding friction μ is the object's.
struct PadContact {
  PadModel model = PadModel::kDome;
  int condim = 4;                        // 3: sliding; 4: + torsional; 6: + rolling [-]
  // Radius a of the pressure patch that one contact stands for [m]. Its torsional friction
  // (the most torque about the contact normal per newton of normal force) is that of a
  // uniform-pressure disc, (2/3)·μ·a. For the dome, one contact per pad: the closing-axis
  // limit is τmax_y ≈ 2 · F_grip · (2/3)·μ·a = 0.107 N·m at 100 N, μ 0.8, a = 1 mm.
  double patch_radius_m = 0.001;
  double rolling_friction_m = 0.0001;    // rolling friction [m] (condim 6 only)
  bool multiccd = false;                 // MuJoCo 2.2.2's experimental multi-point convex collision
};

// Torsional friction coefficient [m] of a finger–object contact: (2/3)·μ·a.
double TorsionalFriction(const PadContact& pad, double object_friction);

// Reads the pad options present in j ({model, condim, patch_radius_m, rolling_friction_m,
// multiccd}) into `pad`, each checked; InputError naming `where` and the field.
void ReadPadContact(const nlohmann::json& j, const std::string& where, PadContact& pad);

// Checks a pad's options (condim 3, 4 or 6; the radii's ranges).
void CheckPadContact(const PadContact& pad, const std::string& where);

// {model, condim, multiccd, patch_radius_m, rolling_friction_m}.
nlohmann::json PadContactToJson(const PadContact& pad);

// The dome pad's shape on each finger, in the finger's pad frame (x along the pad, y the
// finger's closing direction towards the object, z across the pad), as pad_dome_<side>.xml
// and fetch_gripper.xml build it for the Fetch: an ellipsoid whose apex is the pad surface,
// in front of the finger body (the shell) whose inner face lies `shell_recess_m` behind the
// apex. An imported gripper's domes are sized to its pads with the same depth and recess
// (mjcf/gripper_urdf.cc). Semi-axes along x and z are half the pad's length and height.
inline constexpr double kDomeDepth_m = 0.0015;    // the ellipsoid's semi-axis along the closing direction [m]
inline constexpr double kShellRecess_m = 0.001;   // the finger body's face behind the dome's apex [m]

}  // namespace graspscore
