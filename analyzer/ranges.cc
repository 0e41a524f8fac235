#include "analyzer/ranges.h"

#include <cmath>

#include "analyzer/error.h"
#include "analyzer/json_util.h"
#include "analyzer/object.h"

namespace graspscore {

std::string RangeText(const Range& r) {
  std::string s = (r.lo_open ? "(" : "[") + FormatNumber(r.lo) + ", " + FormatNumber(r.hi) + "]";
  return *r.unit ? s + " " + r.unit : s;
}

bool InRange(double v, const Range& r) {
  return std::isfinite(v) && (r.lo_open ? v > r.lo : v >= r.lo) && v <= r.hi;
}

double CheckRange(double v, const Range& r, const std::string& where, const std::string& field) {
  if (!InRange(v, r)) ThrowInput(where, field, "must be in " + RangeText(r) + ", got " + FormatNumber(v));
  return v;
}

void CheckVec(const Eigen::Vector3d& v, const Range& r, const std::string& where,
              const std::string& field) {
  for (int i = 0; i < 3; ++i) CheckRange(v[i], r, where, field + "[" + std::to_string(i) + "]");
}

namespace {

// One part's inputs, as given (before mass properties).
void CheckPart(const Part& p, const std::string& where, const std::string& field) {
  if (p.shape != Shape::kMesh) {
    const int n = p.shape == Shape::kBox ? 3 : p.shape == Shape::kSphere ? 1 : 2;
    for (int i = 0; i < n; ++i)
      CheckRange(p.size_m[i], ranges::kSizeM, where, field + ".size[" + std::to_string(i) + "]");
  }
  CheckVec(p.X_OP.translation(), ranges::kPositionM, where, field + ".pos");
  for (size_t v = 0; v < p.mesh.vertices.size(); ++v) {
    const Eigen::Vector3d x = p.X_OP * p.mesh.vertices[v];
    for (int i = 0; i < 3; ++i)
      if (!InRange(x[i], ranges::kPositionM))
        ThrowInput(where, field + ".vertices[" + std::to_string(v) + "]",
                   "must lie within " + RangeText(ranges::kPositionM) + " of the object's origin, got " +
                       FormatNumber(x[i]));
  }
  if (p.density_kgm3) CheckRange(*p.density_kgm3, ranges::kDensityKgm3, where, field + ".density");
  if (p.mass_kg) CheckRange(*p.mass_kg, ranges::kMassKg, where, field + ".mass");
}

}  // namespace

void CheckObjectRanges(const ObjectModel& object, const std::string& where) {
  for (size_t i = 0; i < object.parts.size(); ++i) {
    const Part& p = object.parts[i];
    CheckPart(p, where, "parts[" + std::to_string(i) + "] (" + p.name + ")");
  }
  CheckRange(object.friction, ranges::kFriction, where, "friction");
}

void CheckMassRanges(const MassProperties& m, const std::string& where) {
  CheckRange(m.mass_kg, ranges::kMassKg, where, "mass_kg");
  CheckVec(m.com_m, ranges::kPositionM, where, "centre of mass");
  if (!m.inertia_kgm2.allFinite())
    ThrowInput(where, "inertia", "is not finite (the parts' sizes and masses overflow)");
}

}  // namespace graspscore
