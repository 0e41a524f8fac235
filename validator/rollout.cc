#include "validator/rollout.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "analyzer/error.h"
#include "analyzer/torque.h"

namespace graspscore {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSqueezeCtrl = -0.05;  // grip ctrl below any opening: full squeeze force [m]

// Roles of geoms in contact scans.
enum Role : unsigned char { kNone, kPadPlus, kPadMinus, kGripperOther, kTable, kObject };

// Distance travelled along a straight hand motion of length `distance` at cruise `speed`,
// with half-cosine speed ramps of `ramp` at both ends.
class Motion {
 public:
  Motion(double distance, double speed, double ramp) : distance_(distance), speed_(speed) {
    if (distance <= 0 || speed <= 0) return;
    ramp_ = ramp;
    cruise_ = distance / speed - ramp;
    if (cruise_ < 0) {
      ramp_ = distance / speed;
      cruise_ = 0;
    }
  }
  double duration() const { return distance_ > 0 && speed_ > 0 ? cruise_ + 2 * ramp_ : 0; }
  double At(double t) const {
    if (t <= 0 || duration() == 0) return 0;
    if (t >= duration()) return distance_;
    const double v = speed_, r = ramp_;
    if (r > 0 && t < r) return 0.5 * v * (t - r / kPi * std::sin(kPi * t / r));
    if (t < r + cruise_) return 0.5 * v * r + v * (t - r);
    const double tau = t - r - cruise_;
    return 0.5 * v * r + v * cruise_ + 0.5 * v * (tau + r / kPi * std::sin(kPi * tau / r));
  }

 private:
  double distance_, speed_, ramp_ = 0, cruise_ = 0;
};

int Steps(double seconds, double dt) {
  return std::max(0, static_cast<int>(std::llround(seconds / dt)));
}

std::uint64_t Mix(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t Hash(const std::string& s) {  // FNV-1a
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

double Millis(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

std::vector<TestSpec> MakeTests(bool lift, bool hold, bool slide, int slide_directions) {
  std::vector<TestSpec> tests;
  if (lift) tests.push_back({TestKind::kLift, -1, 0, 0});
  if (hold) tests.push_back({TestKind::kHold, -1, 0, 0});
  if (slide) {
    const std::vector<double> theta = SlideDirections(slide_directions);  // the analyzer's θ_k
    for (int k = 0; k < slide_directions; ++k)
      tests.push_back({TestKind::kSlide, k, slide_directions, theta[k]});
  }
  return tests;
}

RolloutRunner::RolloutRunner(const Scene& scene, const ValidatorParams& params)
    : scene_(scene), p_(params) {
  CheckValidatorParams(params, "validator parameters");
  d_ = MakeData(scene.model.get());
  const SceneIds& ids = scene.ids;
  role_.assign(scene.model->ngeom, kNone);
  for (int g : ids.gripper_geoms) role_[g] = kGripperOther;
  for (int g : ids.finger_plus_geoms) role_[g] = kPadPlus;
  for (int g : ids.finger_minus_geoms) role_[g] = kPadMinus;
  for (int g = ids.object_geom_begin; g < ids.object_geom_end; ++g) role_[g] = kObject;
  role_[ids.table_geom] = kTable;
}

void RolloutRunner::Save(State& s) const {
  const mjModel* m = scene_.model.get();
  const mjData* d = d_.get();
  s.qpos.assign(d->qpos, d->qpos + m->nq);
  s.qvel.assign(d->qvel, d->qvel + m->nv);
  s.act.assign(d->act, d->act + m->na);
  s.ctrl.assign(d->ctrl, d->ctrl + m->nu);
  s.qacc_warmstart.assign(d->qacc_warmstart, d->qacc_warmstart + m->nv);
  s.mocap_pos.assign(d->mocap_pos, d->mocap_pos + 3 * m->nmocap);
  s.mocap_quat.assign(d->mocap_quat, d->mocap_quat + 4 * m->nmocap);
  s.xfrc.assign(d->xfrc_applied, d->xfrc_applied + 6 * m->nbody);
  s.time = d->time;
}

void RolloutRunner::Restore(const State& s) {
  mjData* d = d_.get();
  std::copy(s.qpos.begin(), s.qpos.end(), d->qpos);
  std::copy(s.qvel.begin(), s.qvel.end(), d->qvel);
  std::copy(s.act.begin(), s.act.end(), d->act);
  std::copy(s.ctrl.begin(), s.ctrl.end(), d->ctrl);
  std::copy(s.qacc_warmstart.begin(), s.qacc_warmstart.end(), d->qacc_warmstart);
  std::copy(s.mocap_pos.begin(), s.mocap_pos.end(), d->mocap_pos);
  std::copy(s.mocap_quat.begin(), s.mocap_quat.end(), d->mocap_quat);
  std::copy(s.xfrc.begin(), s.xfrc.end(), d->xfrc_applied);
  mju_zero(d->qfrc_applied, scene_.model->nv);
  d->time = s.time;
  for (int i = 0; i < mjNWARNING; ++i) d->warning[i] = mjWarningStat{0, 0};
  d->pstack = 0;
}

void RolloutRunner::Step() {
  mj_step(scene_.model.get(), d_.get());
  ++total_steps_;
}

// Scans the contact list: each finger (its pad or its body) touching the object, the palm
// touching the object, the gripper touching the table. Returns true when a finger touches
// the object.
bool RolloutRunner::PadContacts(bool* plus, bool* minus, bool* palm, bool* table) const {
  const mjData* d = d_.get();
  *plus = *minus = *palm = *table = false;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    auto a = static_cast<Role>(role_[c.geom1]), b = static_cast<Role>(role_[c.geom2]);
    if (b == kObject) std::swap(a, b);
    if (a == kObject) {
      *plus |= b == kPadPlus;
      *minus |= b == kPadMinus;
      *palm |= b == kGripperOther;
    } else if ((a == kTable && b != kNone) || (b == kTable && a != kNone)) {
      *table = true;  // the table with a gripper geom (object contacts are handled above)
    }
  }
  return *plus || *minus;
}

std::string RolloutRunner::CheckPose(const Pose& X_WG, double opening_m) {
  const mjModel* m = scene_.model.get();
  mjData* d = d_.get();
  ResetToSettled(scene_, d);
  SetHandPose(scene_, d, X_WG);
  SetFingerOpening(scene_, d, opening_m);
  mj_fwdPosition(m, d);
  const SceneIds& ids = scene_.ids;
  bool table = false, object_finger = false, object_palm = false;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.dist > -p_.infeasible_penetration_m) continue;
    const int b1 = m->geom_bodyid[c.geom1], b2 = m->geom_bodyid[c.geom2];
    const bool g1 = b1 == ids.gripper_body || b1 == ids.finger_plus_body || b1 == ids.finger_minus_body;
    const bool g2 = b2 == ids.gripper_body || b2 == ids.finger_plus_body || b2 == ids.finger_minus_body;
    if (!g1 && !g2) continue;
    const int other = g1 ? c.geom2 : c.geom1;
    const int gb = g1 ? b1 : b2;
    if (other == ids.table_geom) table = true;
    if (IsObjectGeom(ids, other)) (gb == ids.gripper_body ? object_palm : object_finger) = true;
  }
  if (table) return "gripper_penetrates_table";
  if (object_palm) return "palm_penetrates_object";
  if (object_finger) return "fingers_penetrate_object";
  return "";
}

PreparedGrasp RolloutRunner::Prepare(const Grasp& grasp, std::uint64_t seed) {
  const auto start = std::chrono::steady_clock::now();
  const mjModel* m = scene_.model.get();
  mjData* d = d_.get();
  const SceneIds& ids = scene_.ids;
  const double dt = m->opt.timestep;
  const double max_opening = scene_.gripper.max_opening_m;

  PreparedGrasp out;
  out.grasp_id = grasp.id;
  snapshot_grasp_.clear();
  out.X_WG = scene_.X_WO_settled * grasp.X_OG;
  if (p_.pose_noise_m > 0 || p_.pose_noise_rad > 0) {
    std::mt19937_64 rng(Mix(seed ^ Mix(Hash(grasp.id))));
    std::normal_distribution<double> n01(0.0, 1.0);
    const Eigen::Vector3d dp(n01(rng), n01(rng), n01(rng));
    Eigen::Vector3d axis(n01(rng), n01(rng), n01(rng));
    const double angle = p_.pose_noise_rad * n01(rng);
    axis = axis.norm() > 0 ? axis.normalized() : Eigen::Vector3d::UnitX();
    out.X_WG.translation() += p_.pose_noise_m * dp;
    out.X_WG.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix() * out.X_WG.linear();
  }
  const auto fail = [&](Outcome o, const std::string& reason) {
    out.feasible = false;
    out.outcome = o;
    out.reason = reason;
    out.wall_ms = Millis(start);
    return out;
  };

  try {
    // Feasibility at the grasp pose: first with the approach opening, then wide open.
    double opening = grasp.width_m > 0
                         ? std::min(max_opening, grasp.width_m + 2 * p_.approach_clearance_m)
                         : max_opening;
    std::string why = CheckPose(out.X_WG, opening);
    if (!why.empty() && why != "gripper_penetrates_table" && opening < max_opening) {
      opening = max_opening;
      why = CheckPose(out.X_WG, opening);
    }
    if (why == "fingers_penetrate_object") why = "object_does_not_fit_opening";
    if (!why.empty()) return fail(Outcome::kInfeasible, why);
    const Eigen::Vector3d x_W = out.X_WG.linear().col(0);
    for (int i = 1; i <= p_.approach_checks; ++i) {
      Pose X = out.X_WG;
      X.translation() -= x_W * (p_.approach_distance_m * i / p_.approach_checks);
      why = CheckPose(X, opening);
      if (!why.empty()) return fail(Outcome::kInfeasible, "approach_path_collides: " + why);
    }

    // Approach from the backed-off pose.
    ResetToSettled(scene_, d);
    Pose X_start = out.X_WG;
    X_start.translation() -= x_W * p_.approach_distance_m;
    SetHandPose(scene_, d, X_start);
    SetFingerOpening(scene_, d, opening);
    mj_forward(m, d);
    const Motion approach(p_.approach_distance_m, p_.approach_speed_mps, p_.ramp_time_s);
    const int n_approach = Steps(approach.duration(), dt);
    double* mocap = d->mocap_pos + 3 * ids.hand_mocap;
    int steps = 0;
    for (int i = 1; i <= n_approach; ++i) {
      const Eigen::Vector3d p = X_start.translation() + x_W * approach.At(i * dt);
      mju_copy3(mocap, p.data());
      Step();
      ++steps;
    }
    mju_copy3(mocap, out.X_WG.translation().data());

    // Close: ramp the target opening down until both pads touch, then squeeze at full force
    // until the fingers stop.
    const int n_min = Steps(p_.close_min_time_s, dt), n_max = Steps(p_.close_max_time_s, dt);
    const int n_still = std::max(1, Steps(p_.close_still_time_s, dt));
    int still = 0;
    bool squeezing = false;
    for (int i = 0; i < n_max; ++i) {
      if (!squeezing)
        d->ctrl[ids.grip_actuator] =
            std::max(kSqueezeCtrl, opening - p_.close_speed_mps * (i + 1) * dt);
      Step();
      ++steps;
      if (!squeezing) {
        bool plus, minus, palm, table;
        PadContacts(&plus, &minus, &palm, &table);
        squeezing = (plus && minus) || d->ctrl[ids.grip_actuator] <= kSqueezeCtrl;
        if (squeezing) d->ctrl[ids.grip_actuator] = kSqueezeCtrl;
        continue;
      }
      const bool slow = std::abs(d->qvel[ids.finger_plus_dof]) < p_.close_still_speed_mps &&
                        std::abs(d->qvel[ids.finger_minus_dof]) < p_.close_still_speed_mps;
      still = slow ? still + 1 : 0;
      if (i + 1 >= n_min && still >= n_still) break;
    }
    for (int i = 0, n = Steps(p_.settle_time_s, dt); i < n; ++i) {
      Step();
      ++steps;
    }
    out.pre_steps = steps;
    if (DataWarningCount(d) > 0)
      return fail(Outcome::kSimError, "MuJoCo warning while grasping: " + DataWarningText(d));
    bool plus, minus, palm, table;
    PadContacts(&plus, &minus, &palm, &table);
    if (!plus || !minus)
      return fail(Outcome::kInfeasible, std::string("not_grasped: ") +
                                            (plus || minus ? "only one pad touches the object"
                                                           : "no pad touches the object"));
    const Pose X_WG_now = BodyPose(d, ids.gripper_body);
    const Pose X_WO_now = BodyPose(d, ids.object_body);
    out.X_GO_ref = X_WG_now.inverse() * X_WO_now;
    if (!out.X_GO_ref.matrix().allFinite())
      return fail(Outcome::kSimError, "state is not finite after grasping");
    out.opening_m = d->qpos[ids.finger_plus_qpos] + d->qpos[ids.finger_minus_qpos];
  } catch (const MujocoError& e) {
    d->pstack = 0;
    return fail(Outcome::kSimError, e.what());
  }
  Save(snapshot_);
  snapshot_grasp_ = grasp.id;
  out.feasible = true;
  out.wall_ms = Millis(start);
  return out;
}

RolloutResult RolloutRunner::Run(const PreparedGrasp& prepared, const TestSpec& test) {
  RolloutResult r;
  r.grasp_id = prepared.grasp_id;
  r.test = test;
  r.pre_steps = prepared.pre_steps;
  r.opening_m = prepared.opening_m;
  if (!prepared.feasible) {
    r.outcome = prepared.outcome;
    r.reason = prepared.reason;
    return r;
  }
  if (snapshot_grasp_ != prepared.grasp_id)
    throw std::logic_error("RolloutRunner::Run: grasp '" + prepared.grasp_id +
                           "' is not the one last prepared");
  const auto start = std::chrono::steady_clock::now();
  const mjModel* m = scene_.model.get();
  mjData* d = d_.get();
  const SceneIds& ids = scene_.ids;
  const double dt = m->opt.timestep;
  Restore(snapshot_);

  // The hand motion of the test.
  Eigen::Vector3d dir = Eigen::Vector3d::Zero();
  Motion motion(0, 0, 0);
  double hold_s = 0;
  switch (test.kind) {
    case TestKind::kLift:
      dir = Eigen::Vector3d::UnitZ();
      motion = Motion(p_.lift_height_m, p_.lift_speed_mps, p_.ramp_time_s);
      hold_s = p_.lift_hold_s;
      break;
    case TestKind::kHold:
      d->mocap_pos[3 * ids.table_mocap + 2] -= p_.table_away_m;
      hold_s = p_.hold_time_s;
      break;
    case TestKind::kSlide:
      dir = Eigen::Vector3d(std::cos(test.direction_rad), std::sin(test.direction_rad), 0);
      motion = Motion(p_.slide_distance_m, p_.slide_speed_mps, p_.ramp_time_s);
      hold_s = p_.slide_hold_s;
      break;
  }
  double* mocap = d->mocap_pos + 3 * ids.hand_mocap;
  const Eigen::Vector3d p0(mocap[0], mocap[1], mocap[2]);
  const int n = Steps(motion.duration() + hold_s, dt);
  const int n_drop = std::max(1, Steps(p_.dropped_no_contact_s, dt));
  const Pose X_OG_ref = prepared.X_GO_ref.inverse();
  const Eigen::Vector3d p_O_grasp = X_OG_ref.translation();  // object point at G's origin
  const Eigen::Matrix3d R_GO_ref = prepared.X_GO_ref.linear();

  Outcome event = Outcome::kStable;  // first rotation/slip event
  int event_step = -1, decided_step = -1, no_contact = 0;
  bool dropped = false, sim_error = false;
  // After a rotation or slip, keep going this long to see whether the object drops.
  const int n_confirm = Steps(p_.drop_confirm_s, dt);
  // At rest once the hand stopped: checked at the end of each window.
  const int n_motion = Steps(motion.duration(), dt);
  const int n_window = std::max(1, Steps(p_.rest_window_s, dt));
  Pose X_GO_window = prepared.X_GO_ref;
  bool at_rest = false;
  int i = 0;
  try {
    for (i = 1; i <= n; ++i) {
      const Eigen::Vector3d p = p0 + dir * motion.At(i * dt);
      mju_copy3(mocap, p.data());
      Step();
      if (DataWarningCount(d) > 0) {
        sim_error = true;
        r.reason = "MuJoCo warning: " + DataWarningText(d);
        break;
      }
      const Pose X_GO = BodyPose(d, ids.gripper_body).inverse() * BodyPose(d, ids.object_body);
      if (!X_GO.matrix().allFinite()) {
        sim_error = true;
        r.reason = "state is not finite";
        break;
      }
      r.rotation_rad = RotationAngle(R_GO_ref, X_GO.linear());
      r.slip_m = (X_GO * p_O_grasp).norm();
      r.max_rotation_rad = std::max(r.max_rotation_rad, r.rotation_rad);
      r.max_slip_m = std::max(r.max_slip_m, r.slip_m);
      bool plus, minus, palm, table;
      const bool touching = PadContacts(&plus, &minus, &palm, &table);
      r.contacts.pad_plus_end = plus;
      r.contacts.pad_minus_end = minus;
      r.contacts.lost_pad |= !(plus && minus);
      r.contacts.palm |= palm;
      r.contacts.gripper_table |= table;
      no_contact = touching ? 0 : no_contact + 1;

      if (!dropped && (no_contact >= n_drop || r.slip_m > p_.dropped_slip_m)) {
        dropped = true;
        decided_step = i;
        r.reason = no_contact >= n_drop ? "no pad touches the object" : "grasp point slipped out";
        if (p_.stop_when_decided) break;
      }
      if (event_step < 0 && !dropped) {
        if (r.max_rotation_rad > p_.rotated_rad) {
          event = Outcome::kRotated;
          event_step = i;
        } else if (r.max_slip_m > p_.slipped_m) {
          event = Outcome::kSlipped;
          event_step = i;
        }
      }
      if (p_.stop_when_decided && event_step >= 0 && !dropped && i - event_step >= n_confirm) {
        decided_step = event_step;
        break;
      }
      if (i >= n_motion && (i - n_motion) % n_window == 0) {
        if (i > n_motion && i < n && event_step < 0 && !dropped) {
          const double window_s = n_window * dt, left_s = (n - i) * dt;
          const double turn_rate = RotationAngle(X_GO_window.linear(), X_GO.linear()) / window_s;
          const double slip_rate = (X_GO * p_O_grasp - X_GO_window * p_O_grasp).norm() / window_s;
          at_rest = turn_rate < p_.rest_rotation_rate_radps && slip_rate < p_.rest_slip_rate_mps &&
                    r.max_rotation_rad + turn_rate * left_s < p_.rotated_rad &&
                    r.max_slip_m + slip_rate * left_s < p_.slipped_m;
          if (at_rest && p_.stop_when_decided) {
            decided_step = i;
            break;
          }
        }
        X_GO_window = X_GO;
      }
    }
  } catch (const MujocoError& e) {
    d->pstack = 0;
    sim_error = true;
    r.reason = e.what();
  }
  r.steps = std::min(i, n);
  if (sim_error) {
    r.outcome = Outcome::kSimError;
  } else {
    if (dropped) {
      r.outcome = Outcome::kDropped;
    } else if (event_step >= 0) {
      r.outcome = event;
      decided_step = event_step;
      r.reason = event == Outcome::kRotated ? "rotation exceeded the threshold"
                                            : "slip exceeded the threshold";
    } else {
      r.outcome = Outcome::kStable;
      if (at_rest && decided_step >= 0) r.reason = "at rest";
    }
    if (decided_step >= 0) r.decided_at_s = decided_step * dt;
    r.stability = r.outcome == Outcome::kDropped
                      ? 0.0
                      : 1.0 / std::max(r.rotation_rad, p_.min_score_rotation_rad);
  }
  r.wall_ms = Millis(start);
  return r;
}

std::vector<RolloutResult> ValidateGrasp(const Scene& scene, const ValidatorParams& params,
                                         const Grasp& grasp, const std::vector<TestSpec>& tests,
                                         std::uint64_t seed) {
  RolloutRunner runner(scene, params);
  const PreparedGrasp prepared = runner.Prepare(grasp, seed);
  std::vector<RolloutResult> results;
  for (const TestSpec& t : tests) results.push_back(runner.Run(prepared, t));
  return results;
}

}  // namespace graspscore
