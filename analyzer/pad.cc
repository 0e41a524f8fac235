#include "analyzer/pad.h"

#include "analyzer/error.h"

namespace graspscore {

double TorsionalFriction(const PadContact& pad, double object_friction) {
  return 2.0 / 3.0 * object_friction * pad.patch_radius_m;
}

const char* PadModelName(PadModel m) {
  switch (m) {
    case PadModel::kDome: return "dome";
    case PadModel::kBox: return "box";
    case PadModel::kGrid: return "grid";
  }
  return "?";
}

PadModel PadModelFromName(const std::string& name, const std::string& where,
                          const std::string& field) {
  for (PadModel m : {PadModel::kDome, PadModel::kBox, PadModel::kGrid})
    if (name == PadModelName(m)) return m;
  ThrowInput(where, field, "expected \"dome\", \"box\" or \"grid\", got \"" + name + "\"");
}

}  // namespace graspscore
