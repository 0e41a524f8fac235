// The torque models and their calibratable parameters (analyzer/torque.h computes with
// them; the gripper spec and the limits file carry them).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string_view>

namespace graspscore {

enum class TorqueModel { kThesis = 0, kTable = 1, kContact = 2, kStatics = 3 };
inline constexpr int kNumTorqueModels = 4;

// "thesis" | "table" | "contact" | "statics".
const char* TorqueModelName(TorqueModel model);

// "thesis, table, contact or statics": the names, for messages.
const char* TorqueModelChoices();

// The model named `name`, or nullopt.
std::optional<TorqueModel> ParseTorqueModel(std::string_view name);

// Every model, in enum order.
inline constexpr TorqueModel kTorqueModels[] = {TorqueModel::kThesis, TorqueModel::kTable,
                                                TorqueModel::kContact, TorqueModel::kStatics};

// True for the models whose slides know the table (table, contact, statics).
inline bool KnowsTheTable(TorqueModel m) { return m != TorqueModel::kThesis; }

// The calibratable parameters of every model (each model reads the ones it uses).
struct ModelParams {
  Eigen::Vector3d tau_max_Nm{2.5, 0.12, 3.2};         // thesis, table: limits about x, y, z [N·m]
  // contact: the scales of its limits about x and z [-] and its torsion lever about y [m]
  Eigen::Vector3d contact_lever_m{0.8, 0.0015, 0.8};
  double wedge_factor = 1.0;          // table, contact: scales the support's reach in μ* [-]
  double jam_amplification = 20.0;    // table, contact: A, the normal force a jam builds, in m·g [-]
};

// What a grasp's limits depend on under the contact model.
struct GraspFeatures {
  double grip_force_N = 100.0;  // squeeze per pad [N]
  double pad_friction = 0.8;    // pad–object μ [-]
  double separation_m = 0.0;    // contacts' distance along the closing axis [m]
  double pad_offset = 0.0;      // contacts' distance from the pads' centre along their length, in half lengths [0, 1]
  double patch_share = 1.0;     // share of the pad face lying on the object (GraspContacts) [0, 1]
};

// The contact model's shape (analyzer/README.md, "Torque models"): the torsion of a pad whose
// face lies on a tenth or more of the object is full, an edge's or a point's half of it; the
// pressure couple about x and z acts over these lengths of the pad when the contacts are at
// its centre, and shrinks to nothing at its end.
inline constexpr double kFullPatchShare = 0.1;
inline constexpr double kEdgeTorsionShare = 0.5;
inline constexpr double kPressureLeverX_m = 0.02;
inline constexpr double kPressureLeverZ_m = 0.06;

}  // namespace graspscore
