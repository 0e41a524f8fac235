#include "analyzer/records.h"

#include <cmath>

namespace graspscore {

const char* TestKindName(TestKind test) {
  switch (test) {
    case TestKind::kLift: return "lift";
    case TestKind::kHold: return "hold";
    case TestKind::kSlide: return "slide";
  }
  return "?";
}

std::optional<TestKind> ParseTestKind(std::string_view name) {
  if (name == "lift") return TestKind::kLift;
  if (name == "hold") return TestKind::kHold;
  if (name == "slide") return TestKind::kSlide;
  return std::nullopt;
}

const char* CensoringName(Censoring c) {
  switch (c) {
    case Censoring::kNone: return "none";
    case Censoring::kHeld: return "held";
    case Censoring::kBelow: return "below";
  }
  return "?";
}

std::optional<Censoring> ParseCensoring(std::string_view name) {
  for (Censoring c : {Censoring::kNone, Censoring::kHeld, Censoring::kBelow})
    if (name == CensoringName(c)) return c;
  return std::nullopt;
}

const char* OutcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kStable: return "stable";
    case Outcome::kRotated: return "rotated";
    case Outcome::kSlipped: return "slipped";
    case Outcome::kDropped: return "dropped";
    case Outcome::kInfeasible: return "infeasible";
    case Outcome::kSimError: return "sim_error";
  }
  return "?";
}

std::optional<Outcome> ParseOutcome(std::string_view name) {
  for (int i = 0; i < kNumOutcomes; ++i)
    if (name == OutcomeName(static_cast<Outcome>(i))) return static_cast<Outcome>(i);
  return std::nullopt;
}

std::optional<Eigen::Vector3d> CoupleAxis(std::string_view name) {
  if (name.size() != 2 && name.size() != 4) return std::nullopt;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < name.size(); i += 2) {
    const char s = name[i], a = name[i + 1];
    if ((s != '+' && s != '-') || a < 'x' || a > 'z' || v[a - 'x'] != 0) return std::nullopt;
    v[a - 'x'] = s == '+' ? 1 : -1;
  }
  return v.normalized();
}

std::string CoupleName(int axis_a, int sign_a, int axis_b, int sign_b) {
  std::string n{sign_a < 0 ? '-' : '+', static_cast<char>('x' + axis_a)};
  if (axis_b >= 0) n += std::string{sign_b < 0 ? '-' : '+', static_cast<char>('x' + axis_b)};
  return n;
}

const char* CriticalLoadName(CriticalLoadKind k) {
  switch (k) {
    case CriticalLoadKind::kWeight: return "weight";
    case CriticalLoadKind::kCouple: return "couple";
    case CriticalLoadKind::kFriction: return "friction";
  }
  return "?";
}

std::optional<CriticalLoadKind> ParseCriticalLoad(std::string_view name) {
  for (auto k : {CriticalLoadKind::kWeight, CriticalLoadKind::kCouple, CriticalLoadKind::kFriction})
    if (name == CriticalLoadName(k)) return k;
  return std::nullopt;
}

}  // namespace graspscore
