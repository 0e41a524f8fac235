// The statics model (`--model statics`): a grasp's lift, slides and limits from its contact
// set (analyzer/contact_set.h) and the scene's contact parameters, with no fitted scale
// factor (analyzer/README.md, "The statics model"). Margins:
//   lift (and hold)  1/λ*, λ* the largest multiple of the object's weight the contacts hold;
//   slide at θ       μ_t/μ*, μ* the table friction at which the slide stops being stable
//                    (SlideStaticsAt: held with the weight on the table, and no jam);
//   limits           the largest pure couple about ±x, ±y, ±z of G the contacts hold (the
//                    smaller sign), a derived figure [N·m].
// λ* and μ* are also the model's predictions of the critical tests' onsets (weight, couples
// with gravity on, table friction).
#pragma once

#include <Eigen/Core>

#include "analyzer/pose.h"
#include "analyzer/statics.h"
#include "analyzer/torque.h"

namespace graspscore {

// The ramps' ranges (validator/README.md, "Critical loads"): what λ* is capped at.
inline constexpr double kMaxWeightFactor = 64.0;  // multiple of m·g
inline constexpr double kMaxCoupleNm = 12.0;      // N·m
inline constexpr double kMaxTableFriction = 2.0;  // μ_t

// The statics parameters of a grasp in a scene: grip force and pad friction from its
// features, the pad's contact parameters from the scene.
StaticsParams StaticsParamsOf(const TorqueScene& scene, const GraspLoadPoint& g);

// Lift: τ_G as the other models (for the report), margin 1/λ* of the weight.
LiftResult StaticsLift(const TorqueScene& scene, const Pose& X_OG, const GraspLoadPoint& g);

// One slide direction: margin μ_t/μ*, critical_friction μ*, wedge_friction r/h of the leading
// support point.
SlideDirection StaticsSlideDirection(const TorqueScene& scene, const Pose& X_OG, const GraspLoadPoint& g,
                                     double theta_rad);

// The derived per-axis limits: the largest pure couple about each axis of G (both signs), at
// most the couple ramps' kMaxCoupleNm [N·m].
Eigen::Vector3d StaticsLimits(const TorqueScene& scene, const GraspLoadPoint& g);

// Predicted onset of the critical weight ramp: λ* as a multiple of m·g.
double PredictedCriticalWeight(const TorqueScene& scene, const Pose& X_OG, const GraspLoadPoint& g);

// Predicted onset of the couple ramp about sign·axis of G with the weight on the grasp [N·m].
double PredictedCriticalCouple(const TorqueScene& scene, const Pose& X_OG, const GraspLoadPoint& g, int axis,
                               int sign);

}  // namespace graspscore
