// The torque models and their calibratable parameters (analyzer/torque.h computes with
// them; the gripper spec and the limits file carry them).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string_view>

namespace graspscore {

enum class TorqueModel { kThesis = 0, kTable = 1, kContact = 2 };
inline constexpr int kNumTorqueModels = 3;

// "thesis" | "table" | "contact".
const char* TorqueModelName(TorqueModel model);

// The model named `name`, or nullopt.
std::optional<TorqueModel> ParseTorqueModel(std::string_view name);

// Every model, in enum order.
inline constexpr TorqueModel kTorqueModels[] = {TorqueModel::kThesis, TorqueModel::kTable,
                                                TorqueModel::kContact};

// True for the models whose slides know the table (table, contact).
inline bool KnowsTheTable(TorqueModel m) { return m != TorqueModel::kThesis; }

// The calibratable parameters of every model (each model reads the ones it uses).
struct ModelParams {
  Eigen::Vector3d tau_max_Nm{2.5, 0.12, 3.2};         // thesis, table: limits about x, y, z [N·m]
  Eigen::Vector3d contact_lever_m{0.004, 0.0013, 0.018};  // contact: c_x, c_y, c_z [m]
  double wedge_factor = 1.0;  // table, contact: jams when wedge_factor·μ_t reaches μ* [-]
};

// What a grasp's limits depend on under the contact model.
struct GraspFeatures {
  double grip_force_N = 100.0;  // squeeze per pad [N]
  double pad_friction = 0.8;    // pad–object μ [-]
  double separation_m = 0.0;    // contacts' distance along the closing axis [m]
};

}  // namespace graspscore
