// Exact mass properties of primitives and closed triangle meshes, and of objects made of
// such parts.
#pragma once

#include <optional>
#include <string>

#include "analyzer/object.h"

namespace graspscore {

// Volume [m³] of a part's shape (box, cylinder, capsule, sphere or closed mesh).
double PartVolume(const Part& part, const std::string& where);

// Mass properties of a part's shape in its own frame P for a uniform density [kg/m³].
MassProperties ShapeMassProperties(const Part& part, double density_kgm3,
                                   const std::string& where);

// Mass properties of a closed, consistently oriented triangle mesh for a density.
// Throws InputError (naming `where`) for an empty, open, non-manifold or zero-volume mesh.
MassProperties MeshMassProperties(const TriangleMesh& mesh, double density_kgm3,
                                  const std::string& where);

// Expresses mass properties given in P in frame O (X_OP: P in O).
MassProperties Transformed(const MassProperties& mp_P, const Pose& X_OP);

// Sum of several bodies' mass properties, all in one frame.
MassProperties Combined(const std::vector<MassProperties>& parts);

// Fills every part's props_O and the object's total props_O from each part's density or
// mass; when total_mass_kg is given, scales all parts so the total matches it (props_O then
// holds the scaled masses; density_kgm3 / mass_kg stay as given). Inside-out meshes are
// turned outward. Throws InputError naming the source and part for bad parts.
void ComputeMassProperties(ObjectModel& object, std::optional<double> total_mass_kg);

// Lowest z [m] of the object's geometry when placed at X_WO.
double LowestPointZ(const ObjectModel& object, const Pose& X_WO);

// The default resting pose: as modelled, translated so its lowest point is on z = 0.
Pose DefaultRestingPose(const ObjectModel& object);

}  // namespace graspscore
