// The contacts a closing dome-pad gripper makes with the object, as the simulation will have
// them: for each finger, the dome's contact with each part it presses on and, where a tilted
// or curved face reaches past the dome's rim, the finger body's (the shell's) contact, each
// with its point, its normal and the room the dome contact has to roll. The statics analysis
// (analyzer/statics.h) balances the loads with forces at these contacts.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "analyzer/gripper.h"
#include "analyzer/object.h"
#include "analyzer/pad.h"
#include "analyzer/pose.h"

namespace graspscore {

struct PartBound;

// Which surface of a finger touches the object.
enum class ContactSurface { kDome = 0, kShell = 1 };

// "dome" | "shell".
const char* ContactSurfaceName(ContactSurface s);

// One finger–object contact, in G.
struct FingerContact {
  int finger = 1;                                    // +1: the +y finger; −1: the −y finger
  ContactSurface surface = ContactSurface::kDome;
  int part = -1;                                     // the object part touched
  Eigen::Vector3d p_G = Eigen::Vector3d::Zero();     // the contact point [m]
  Eigen::Vector3d n_G = Eigen::Vector3d::Zero();     // unit normal, the direction the finger pushes the object
  // Dome contacts: how far the pressure can move along the pad from the contact before the
  // rollout's rotation criterion is reached or the dome meets the shell, towards +x, −x, +z
  // and −z of G [m] (0 for the shell).
  double roll_m[4] = {0, 0, 0, 0};
};

// The contacts of one grasp.
struct ContactSet {
  bool found = false;                 // both fingers touch the object
  std::string why_not;                // when not found: which finger misses
  std::vector<FingerContact> contacts;
};

// How the contact set is searched and what the pads are made of.
struct ContactSetSearch {
  int rays_along_x = 31;             // rays over the finger's length [-]
  int rays_along_z = 15;             // rays over the finger's height [-]
  double squeeze_m = 3e-4;           // how far the pad presses into the object at full grip
                                     // (the dome's penetration at 100 N, mjcf/README.md) [m]
  double rotation_criterion_rad = 0.0873;  // the rollouts' "rotated" threshold (5°) [rad]
};

// Closes each finger (its dome of the pad's length × height, kDomeDepth_m deep, in front of
// the finger body recessed kShellRecess_m behind the dome's apex) along ∓y onto the object
// fixed at X_OG, the pad faces starting at y = ±opening/2 (0: the gripper's maximum), and
// returns every surface within squeeze_m of the finger's first touch: one contact per
// (surface, part), at its deepest point, with the object's normal there.
ContactSet FindContactSet(const ObjectModel& object, const GripperSpec& gripper, const Pose& X_OG,
                          double opening_m, const std::vector<PartBound>* bounds = nullptr,
                          const ContactSetSearch& search = {});

}  // namespace graspscore
