// Analysis of a grasp set: lift and slide torques, clustering, ranking, recommendation,
// and the graspscore.analysis/1 file.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "analyzer/grasp.h"
#include "analyzer/gripper.h"
#include "analyzer/object.h"
#include "analyzer/torque.h"

namespace graspscore {

struct AnalysisOptions {
  double table_friction = 0.5;  // μ_t between object and table [-]
  int slide_directions = 16;    // K, directions θ_k = 2πk/K
  bool per_direction = false;   // keep τ_G of every slide direction
};

struct GraspAnalysis {
  Grasp grasp;
  LiftResult lift;
  SlideResult slide;
  std::vector<Eigen::Vector3d> slide_per_direction_tau_G;  // filled when per_direction
  int cluster = -1;           // 0-based cluster index
  int rank_lift = 0;          // 1-based rank among lift cluster representatives; 0 if none
  int rank_slide = 0;         // 1-based rank among slide cluster representatives; 0 if none
  bool recommended_lift = false;
  bool recommended_slide = false;
};

struct Analysis {
  std::string object_name;
  double mass_kg = 0.0;
  Eigen::Vector3d com_O = Eigen::Vector3d::Zero();
  Pose X_WO = Pose::Identity();
  GripperSpec gripper;
  AnalysisOptions options;
  std::vector<GraspAnalysis> grasps;
};

// Orientation distance [rad] between two grasp frames, treating G and G rotated by π about
// its approach axis x as the same grasp (the fingers are interchangeable).
double GraspAngleDistance(const Eigen::Matrix3d& R_OA, const Eigen::Matrix3d& R_OB);

// Greedy leader clustering in input order: a grasp joins the first cluster whose leader is
// within the position and angle thresholds, else starts a new one. Returns cluster indices.
std::vector<int> ClusterGrasps(const std::vector<Grasp>& grasps, const ClusteringParams& params);

// Ranks each cluster's best member by margin (ties by input order) and marks the first
// recommended_count with margin ≤ margin_threshold as recommended; fills cluster/rank fields.
void RankAndRecommend(std::vector<GraspAnalysis>& grasps, const GripperSpec& gripper);

// Full analysis of a grasp set on an object resting at object.X_WO.
Analysis AnalyzeGrasps(const ObjectModel& object, const GripperSpec& gripper,
                       const std::vector<Grasp>& grasps, const AnalysisOptions& options);

// The TorqueScene an analysis was computed in.
TorqueScene SceneOf(const Analysis& analysis);

// graspscore.analysis/1 document.
nlohmann::json AnalysisToJson(const Analysis& analysis);

// Reads a graspscore.analysis/1 file (as written by AnalysisToJson).
Analysis ReadAnalysis(const std::string& path);

}  // namespace graspscore
