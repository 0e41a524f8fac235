// Geometry of object parts for the grasp proposer: surface sampling with outward
// normals, ray casting, and convex collision tests (GJK) of oriented boxes against
// parts and against the table.
//
// Every part is treated as convex: primitives are, and a mesh part stands for the convex
// hull of its vertices (as MuJoCo collides it). Mesh rays cross the mesh's triangles and
// report the span from the first to the last crossing, which is exact for a convex mesh.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "analyzer/object.h"

namespace graspscore {

// Uniform double in [0, 1) from the top 53 bits of one draw; the same sequence on every
// platform (std::uniform_real_distribution is implementation-defined).
double Uniform01(std::mt19937_64& rng);

// A point on an object's surface with its outward unit normal, both in O.
struct SurfacePoint {
  Eigen::Vector3d p_O = Eigen::Vector3d::Zero();   // [m]
  Eigen::Vector3d n_O = Eigen::Vector3d::UnitZ();  // outward unit normal
  int part = -1;                                   // index into ObjectModel::parts
};

// Surface area [m²] of a part's shape (a mesh: the sum of its triangles' areas).
double PartSurfaceArea(const Part& part);

// Draws `count` points uniformly by area over the surfaces of all parts (a part is picked
// with probability proportional to its area, then a point uniformly on it). Points on a
// part's surface that lie inside another part are included: see OnOuterSurface.
// Deterministic for the generator's state.
std::vector<SurfacePoint> SampleSurface(const ObjectModel& object, int count,
                                        std::mt19937_64& rng);

// True when p_O lies inside the part by more than depth_m (a mesh: inside all of its
// face planes, i.e. its hull when it is convex).
bool PointInsidePart(const Part& part, const Eigen::Vector3d& p_O, double depth_m);

struct PartBound;

// True when a point of part `point.part`'s surface is not inside any other part by more
// than depth_m, i.e. it lies on the surface of the object as a whole. `bounds`
// (PartBounds(object)), when given, let it skip parts far from the point.
bool OnOuterSurface(const ObjectModel& object, const SurfacePoint& point, double depth_m,
                    const std::vector<PartBound>* bounds = nullptr);

// The stretch of a line o + t·d inside one part: entry and exit parameters [m for unit d]
// and the outward unit normals there (in the frame of o and d).
struct RaySpan {
  double t_in = 0.0;
  double t_out = 0.0;
  Eigen::Vector3d n_in = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_out = Eigen::Vector3d::Zero();
  int part = -1;
};

// Where the whole line o_O + t·d_O (d_O unit, t of any sign) is inside the part, if
// anywhere. `part_index` is copied into the span.
std::optional<RaySpan> RaySpanOfPart(const Part& part, int part_index,
                                     const Eigen::Vector3d& o_O, const Eigen::Vector3d& d_O);

// A ray hit: parameter, point and outward unit normal in O, and the part hit.
struct RayHit {
  double t = 0.0;                                  // [m] along the unit direction
  Eigen::Vector3d p_O = Eigen::Vector3d::Zero();   // [m]
  Eigen::Vector3d n_O = Eigen::Vector3d::Zero();   // outward unit normal of the surface
  int part = -1;
  bool started_inside = false;  // the origin is inside a part (then t = 0, n_O = −d_O)
};

// First point of the ray o_O + t·d_O, t ∈ [0, t_max_m], inside any part of the object.
// `bounds`, when given, let the ray skip parts it cannot meet.
std::optional<RayHit> RayCast(const ObjectModel& object, const Eigen::Vector3d& o_O,
                              const Eigen::Vector3d& d_O, double t_max_m,
                              const std::vector<PartBound>* bounds = nullptr);

// Casts from a surface point p_O into the object along d_O and returns where the ray
// leaves it, possibly through other parts: the inside stretch starts with the spans
// whose entry is within join_m of p_O (t_in ≤ join_m < t_out) and grows with every span
// that begins within join_m of its current end. Returns nothing when the ray does not
// enter the object at p_O.
// `bounds` as for RayCast.
std::optional<RayHit> RayExit(const ObjectModel& object, const Eigen::Vector3d& p_O,
                              const Eigen::Vector3d& d_O, double join_m = 1e-6,
                              const std::vector<PartBound>* bounds = nullptr);

// An oriented box: centre and axes X_AB in some frame A, and half extents.
struct OrientedBox {
  Pose X_AB = Pose::Identity();
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Zero();  // [m]
};

// A convex set given by its support mapping, in a frame A.
struct ConvexShape {
  Shape shape = Shape::kBox;
  Eigen::Matrix3d R_AP = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_AP = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();           // as Part::size_m
  const std::vector<Eigen::Vector3d>* vertices = nullptr;     // kMesh: points in P (borrowed)

  // A point of the set farthest along d_A (any one when several are).
  Eigen::Vector3d Support(const Eigen::Vector3d& d_A) const;
};

// A part's shape in frame A, given the object frame O in A. For a mesh the shape borrows
// part.mesh.vertices: the part must outlive it.
ConvexShape PartShape(const Part& part, const Pose& X_AO = Pose::Identity());

// An oriented box as a convex shape in its frame A.
ConvexShape BoxShape(const OrientedBox& box_A);

// Euclidean distance [m] between two convex shapes in one frame (GJK); 0 when they
// overlap or touch. Accurate to about 1e-9 relative.
double GjkDistance(const ConvexShape& a, const ConvexShape& b);

// True when two convex shapes in one frame overlap or touch (GJK with an early exit on
// a separating direction).
bool GjkIntersect(const ConvexShape& a, const ConvexShape& b);

// True when the box (in O) penetrates the part by more than about tolerance_m: the box
// shrunk by tolerance_m on every side still meets the part. Every reported penetration
// is at least tolerance_m deep, and every one deeper than √3·tolerance_m is reported.
bool BoxPenetratesPart(const OrientedBox& box_O, const Part& part, double tolerance_m);

// A sphere and an oriented box that bound a part, in O.
struct PartBound {
  Eigen::Vector3d center_O = Eigen::Vector3d::Zero();  // sphere centre [m]
  double radius_m = 0.0;                               // sphere radius [m]
  OrientedBox box_O;                                   // box around the part (in P's axes)
};

// Bounds of every part, in O (for quick rejection).
std::vector<PartBound> PartBounds(const ObjectModel& object);

// True when two oriented boxes in one frame overlap (separating axis test, 15 axes).
bool BoxesOverlap(const OrientedBox& a, const OrientedBox& b);

// Index of the first part the box (in O) penetrates as BoxPenetratesPart says, or −1.
// `bounds` are PartBounds(object).
int BoxPenetratesObject(const OrientedBox& box_O, const ObjectModel& object,
                        const std::vector<PartBound>& bounds, double tolerance_m);

// Lowest z [m] of a box in W.
double BoxLowestZ(const OrientedBox& box_W);

// True when a box (in W) goes below the table top z = 0 by more than tolerance_m.
bool BoxBelowTable(const OrientedBox& box_W, double tolerance_m);

}  // namespace graspscore
