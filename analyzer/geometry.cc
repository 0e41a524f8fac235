#include "analyzer/geometry.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

namespace graspscore {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

// Index of the interval of `cumulative` (running sums, last = total) that u·total falls in.
size_t PickByWeight(const std::vector<double>& cumulative, double u) {
  const double x = u * cumulative.back();
  const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), x);
  return std::min<size_t>(static_cast<size_t>(it - cumulative.begin()), cumulative.size() - 1);
}

Eigen::Vector3d UnitSphere(double u, double v) {
  const double z = 1.0 - 2.0 * u;
  const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
  const double phi = 2.0 * kPi * v;
  return {s * std::cos(phi), s * std::sin(phi), z};
}

// +1 when a mesh's faces wind counter-clockwise seen from outside (positive signed
// volume), −1 when they wind the other way.
double MeshOrientation(const TriangleMesh& mesh) {
  double six_volume = 0.0;
  for (const Eigen::Vector3i& f : mesh.faces)
    six_volume += mesh.vertices[f[0]].dot(mesh.vertices[f[1]].cross(mesh.vertices[f[2]]));
  return six_volume < 0 ? -1.0 : 1.0;
}

Eigen::Vector3d FaceCross(const TriangleMesh& mesh, const Eigen::Vector3i& f) {
  const Eigen::Vector3d& a = mesh.vertices[f[0]];
  return (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a);
}

// What sampling a mesh part needs: running sums of its triangle areas, its winding.
struct MeshSampling {
  std::vector<double> cumulative_area;
  double orientation = 1.0;
};

MeshSampling PrepareMeshSampling(const TriangleMesh& mesh) {
  MeshSampling m;
  m.cumulative_area.resize(mesh.faces.size());
  double total = 0.0;
  for (size_t i = 0; i < mesh.faces.size(); ++i) {
    total += 0.5 * FaceCross(mesh, mesh.faces[i]).norm();
    m.cumulative_area[i] = total;
  }
  m.orientation = MeshOrientation(mesh);
  return m;
}

// A point and outward normal on a part's surface, in P.
void SamplePart(const Part& part, const MeshSampling& ms, std::mt19937_64& rng,
                Eigen::Vector3d& p, Eigen::Vector3d& n) {
  const Eigen::Vector3d& s = part.size_m;
  switch (part.shape) {
    case Shape::kBox: {
      const std::vector<double> cum{4 * s.y() * s.z(), 8 * s.y() * s.z(),
                                    8 * s.y() * s.z() + 4 * s.x() * s.z(),
                                    8 * s.y() * s.z() + 8 * s.x() * s.z(),
                                    8 * s.y() * s.z() + 8 * s.x() * s.z() + 4 * s.x() * s.y(),
                                    8 * s.y() * s.z() + 8 * s.x() * s.z() + 8 * s.x() * s.y()};
      const size_t face = PickByWeight(cum, Uniform01(rng));
      const int axis = static_cast<int>(face / 2);
      const double sign = face % 2 == 0 ? 1.0 : -1.0;
      const double u = Uniform01(rng), v = Uniform01(rng);
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      p[axis] = sign * s[axis];
      p[a1] = (2 * u - 1) * s[a1];
      p[a2] = (2 * v - 1) * s[a2];
      n = Eigen::Vector3d::Zero();
      n[axis] = sign;
      return;
    }
    case Shape::kSphere: {
      const double u = Uniform01(rng), v = Uniform01(rng);
      n = UnitSphere(u, v);
      p = s.x() * n;
      return;
    }
    case Shape::kCylinder: {
      const double r = s.x(), h = s.y();
      const double side = 4 * kPi * r * h, cap = kPi * r * r;
      const size_t which = PickByWeight({side, side + cap, side + 2 * cap}, Uniform01(rng));
      const double u = Uniform01(rng), v = Uniform01(rng);
      const double phi = 2 * kPi * v;
      if (which == 0) {
        n = {std::cos(phi), std::sin(phi), 0.0};
        p = {r * n.x(), r * n.y(), (2 * u - 1) * h};
      } else {
        const double sign = which == 1 ? 1.0 : -1.0;
        const double rho = r * std::sqrt(u);
        n = {0.0, 0.0, sign};
        p = {rho * std::cos(phi), rho * std::sin(phi), sign * h};
      }
      return;
    }
    case Shape::kCapsule: {
      const double r = s.x(), h = s.y();
      const double side = 4 * kPi * r * h, ends = 4 * kPi * r * r;
      const size_t which = PickByWeight({side, side + ends}, Uniform01(rng));
      const double u = Uniform01(rng), v = Uniform01(rng);
      if (which == 0) {
        const double phi = 2 * kPi * v;
        n = {std::cos(phi), std::sin(phi), 0.0};
        p = {r * n.x(), r * n.y(), (2 * u - 1) * h};
      } else {
        n = UnitSphere(u, v);
        p = r * n;
        p.z() += n.z() >= 0 ? h : -h;
      }
      return;
    }
    case Shape::kMesh: {
      const TriangleMesh& mesh = part.mesh;
      const Eigen::Vector3i& f = mesh.faces[PickByWeight(ms.cumulative_area, Uniform01(rng))];
      const double r1 = std::sqrt(Uniform01(rng)), r2 = Uniform01(rng);
      p = (1 - r1) * mesh.vertices[f[0]] + r1 * (1 - r2) * mesh.vertices[f[1]] +
          r1 * r2 * mesh.vertices[f[2]];
      n = ms.orientation * FaceCross(mesh, f).normalized();
      return;
    }
  }
}

// An interval of the line parameter with the outward normals at its ends.
struct Interval {
  double t0 = -kInf, t1 = kInf;
  Eigen::Vector3d n0 = Eigen::Vector3d::Zero(), n1 = Eigen::Vector3d::Zero();
  bool empty = false;
};

// Intersects the interval with the slab |o + t·d| ≤ h along one axis.
void ClipSlab(const Eigen::Vector3d& o, const Eigen::Vector3d& d, int axis, double h,
              Interval& in) {
  if (std::abs(d[axis]) < 1e-300) {
    if (std::abs(o[axis]) > h) in.empty = true;
    return;
  }
  double ta = (-h - o[axis]) / d[axis], tb = (h - o[axis]) / d[axis];
  Eigen::Vector3d na = -Eigen::Vector3d::Unit(axis), nb = Eigen::Vector3d::Unit(axis);
  if (ta > tb) {
    std::swap(ta, tb);
    std::swap(na, nb);
  }
  if (ta > in.t0) {
    in.t0 = ta;
    in.n0 = na;
  }
  if (tb < in.t1) {
    in.t1 = tb;
    in.n1 = nb;
  }
}

// Intersects the interval with the infinite cylinder x² + y² ≤ r².
void ClipCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, Interval& in) {
  const double a = d.x() * d.x() + d.y() * d.y();
  const double c = o.x() * o.x() + o.y() * o.y() - r * r;
  if (a < 1e-24) {
    if (c > 0) in.empty = true;
    return;
  }
  const double b = o.x() * d.x() + o.y() * d.y();
  const double disc = b * b - a * c;
  if (disc < 0) {
    in.empty = true;
    return;
  }
  const double sq = std::sqrt(disc);
  const double ta = (-b - sq) / a, tb = (-b + sq) / a;
  auto radial = [&](double t) {
    const Eigen::Vector3d q = o + t * d;
    return Eigen::Vector3d(q.x(), q.y(), 0.0).normalized();
  };
  if (ta > in.t0) {
    in.t0 = ta;
    in.n0 = radial(ta);
  }
  if (tb < in.t1) {
    in.t1 = tb;
    in.n1 = radial(tb);
  }
}

// The line's interval inside the sphere |x − c| ≤ r.
Interval SphereInterval(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                        const Eigen::Vector3d& c, double r) {
  Interval in;
  const Eigen::Vector3d oc = o - c;
  const double a = d.squaredNorm();
  const double b = oc.dot(d);
  const double disc = b * b - a * (oc.squaredNorm() - r * r);
  if (disc < 0 || a <= 0) {
    in.empty = true;
    return in;
  }
  const double sq = std::sqrt(disc);
  in.t0 = (-b - sq) / a;
  in.t1 = (-b + sq) / a;
  in.n0 = (oc + in.t0 * d).normalized();
  in.n1 = (oc + in.t1 * d).normalized();
  return in;
}

// Union of intervals that are known to overlap (pieces of one convex shape).
void Unite(const Interval& piece, Interval& out, bool& any) {
  if (piece.empty || piece.t0 > piece.t1) return;
  if (!any || piece.t0 < out.t0) {
    out.t0 = piece.t0;
    out.n0 = piece.n0;
  }
  if (!any || piece.t1 > out.t1) {
    out.t1 = piece.t1;
    out.n1 = piece.n1;
  }
  any = true;
}

// The line's span inside a convex mesh: first and last crossing of its triangles.
Interval MeshInterval(const TriangleMesh& mesh, const Eigen::Vector3d& o,
                      const Eigen::Vector3d& d) {
  Interval in;
  in.t0 = kInf;
  in.t1 = -kInf;
  constexpr double kEdge = 1e-12;  // inclusive barycentric bounds: edge hits count
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    const Eigen::Vector3d e1 = mesh.vertices[f[1]] - a, e2 = mesh.vertices[f[2]] - a;
    const Eigen::Vector3d pv = d.cross(e2);
    const double det = e1.dot(pv);
    if (std::abs(det) < 1e-300) continue;
    const double inv = 1.0 / det;
    const Eigen::Vector3d tv = o - a;
    const double u = tv.dot(pv) * inv;
    if (u < -kEdge || u > 1 + kEdge) continue;
    const Eigen::Vector3d qv = tv.cross(e1);
    const double v = d.dot(qv) * inv;
    if (v < -kEdge || u + v > 1 + kEdge) continue;
    const double t = e2.dot(qv) * inv;
    Eigen::Vector3d n = e1.cross(e2).normalized();
    if (t < in.t0) {
      in.t0 = t;
      in.n0 = n.dot(d) > 0 ? -n : n;
    }
    if (t > in.t1) {
      in.t1 = t;
      in.n1 = n.dot(d) < 0 ? -n : n;
    }
  }
  if (!(in.t1 > in.t0)) in.empty = true;
  return in;
}

// The line's interval inside a part, in the part frame P.
Interval PartInterval(const Part& part, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Vector3d& s = part.size_m;
  Interval in;
  switch (part.shape) {
    case Shape::kBox:
      for (int i = 0; i < 3 && !in.empty; ++i) ClipSlab(o, d, i, s[i], in);
      break;
    case Shape::kSphere:
      in = SphereInterval(o, d, Eigen::Vector3d::Zero(), s.x());
      break;
    case Shape::kCylinder:
      ClipCylinder(o, d, s.x(), in);
      if (!in.empty) ClipSlab(o, d, 2, s.y(), in);
      break;
    case Shape::kCapsule: {
      Interval body;
      ClipCylinder(o, d, s.x(), body);
      if (!body.empty) ClipSlab(o, d, 2, s.y(), body);
      bool any = false;
      Unite(body, in, any);
      Unite(SphereInterval(o, d, Eigen::Vector3d(0, 0, s.y()), s.x()), in, any);
      Unite(SphereInterval(o, d, Eigen::Vector3d(0, 0, -s.y()), s.x()), in, any);
      in.empty = !any;
      break;
    }
    case Shape::kMesh:
      in = MeshInterval(part.mesh, o, d);
      break;
  }
  if (!in.empty && in.t0 > in.t1) in.empty = true;
  return in;
}

// ---- GJK ----

// A simplex of up to four points of the Minkowski difference A − B.
struct Simplex {
  std::array<Eigen::Vector3d, 4> w{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                   Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  int n = 0;
};

// Closest point to the origin on segment w[0]w[1]; keeps the vertices that support it.
Eigen::Vector3d ClosestOnSegment(Simplex& s) {
  const Eigen::Vector3d a = s.w[0], b = s.w[1];
  const Eigen::Vector3d ab = b - a;
  const double denom = ab.squaredNorm();
  const double t = denom > 0 ? -a.dot(ab) / denom : 0.0;
  if (t <= 0) {
    s.n = 1;
    return a;
  }
  if (t >= 1) {
    s.w[0] = b;
    s.n = 1;
    return b;
  }
  return a + t * ab;
}

// Closest point to the origin on triangle w[0]w[1]w[2] (Ericson, Real-Time Collision
// Detection 5.1.5); keeps the vertices that support it.
Eigen::Vector3d ClosestOnTriangle(Simplex& s) {
  const Eigen::Vector3d a = s.w[0], b = s.w[1], c = s.w[2];
  const Eigen::Vector3d ab = b - a, ac = c - a;
  const double d1 = -ab.dot(a), d2 = -ac.dot(a);
  if (d1 <= 0 && d2 <= 0) {
    s.n = 1;
    return a;
  }
  const double d3 = -ab.dot(b), d4 = -ac.dot(b);
  if (d3 >= 0 && d4 <= d3) {
    s.w[0] = b;
    s.n = 1;
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double t = d1 / (d1 - d3);
    s.n = 2;  // a, b
    return a + t * ab;
  }
  const double d5 = -ab.dot(c), d6 = -ac.dot(c);
  if (d6 >= 0 && d5 <= d6) {
    s.w[0] = c;
    s.n = 1;
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double t = d2 / (d2 - d6);
    s.w[1] = c;
    s.n = 2;  // a, c
    return a + t * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    s.w[0] = b;
    s.w[1] = c;
    s.n = 2;  // b, c
    return b + t * (c - b);
  }
  const double sum = va + vb + vc;
  if (!(sum > 1e-14 * ab.squaredNorm() * ac.squaredNorm())) {
    // Degenerate (nearly collinear) triangle: the best of its edges.
    Eigen::Vector3d best = a;
    Simplex best_s;
    double best_d = kInf;
    const std::array<std::array<int, 2>, 3> edges{{{0, 1}, {0, 2}, {1, 2}}};
    const std::array<Eigen::Vector3d, 3> v{a, b, c};
    for (const auto& e : edges) {
      Simplex t;
      t.w[0] = v[e[0]];
      t.w[1] = v[e[1]];
      t.n = 2;
      const Eigen::Vector3d p = ClosestOnSegment(t);
      if (p.squaredNorm() < best_d) {
        best_d = p.squaredNorm();
        best = p;
        best_s = t;
      }
    }
    s = best_s;
    return best;
  }
  const double v = vb / sum, w = vc / sum;
  return a + v * ab + w * ac;
}

// Closest point to the origin on tetrahedron w[0..3]; false (simplex unchanged) when the
// origin is inside it.
bool ClosestOnTetrahedron(Simplex& s, Eigen::Vector3d& closest) {
  const std::array<std::array<int, 4>, 4> faces{{{0, 1, 2, 3}, {0, 2, 3, 1}, {0, 3, 1, 2},
                                                 {1, 3, 2, 0}}};
  double best = kInf;
  Simplex best_s;
  bool outside_any = false;
  for (const auto& f : faces) {
    const Eigen::Vector3d& a = s.w[f[0]];
    const Eigen::Vector3d n = (s.w[f[1]] - a).cross(s.w[f[2]] - a);
    const double side_origin = -a.dot(n);
    const double side_other = (s.w[f[3]] - a).dot(n);
    const double scale = n.norm() * (s.w[f[3]] - a).norm();
    const bool degenerate = std::abs(side_other) <= 1e-12 * scale;
    if (!degenerate && side_origin * side_other >= 0) continue;  // origin on the inner side
    outside_any = true;
    Simplex t;
    t.w[0] = s.w[f[0]];
    t.w[1] = s.w[f[1]];
    t.w[2] = s.w[f[2]];
    t.n = 3;
    const Eigen::Vector3d p = ClosestOnTriangle(t);
    if (p.squaredNorm() < best) {
      best = p.squaredNorm();
      best_s = t;
      closest = p;
    }
  }
  if (!outside_any) return false;
  s = best_s;
  return true;
}

// Replaces the simplex by the smallest sub-simplex supporting its point closest to the
// origin and returns that point in `v`; false when the origin is inside the simplex.
bool ReduceSimplex(Simplex& s, Eigen::Vector3d& v) {
  switch (s.n) {
    case 1:
      v = s.w[0];
      return true;
    case 2:
      v = ClosestOnSegment(s);
      return true;
    case 3:
      v = ClosestOnTriangle(s);
      return true;
    default:
      return ClosestOnTetrahedron(s, v);
  }
}

constexpr int kGjkMaxIterations = 128;
constexpr double kGjkTinySq = 1e-24;   // |v|² below this: touching [m²]
constexpr double kGjkRelative = 1e-9;  // stop when |v|² − v·w ≤ this · |v|²

Eigen::Vector3d MinkowskiSupport(const ConvexShape& a, const ConvexShape& b,
                                 const Eigen::Vector3d& d) {
  return a.Support(d) - b.Support(-d);
}

// Shared GJK loop. Returns the distance (0 when intersecting); with early_exit, returns a
// positive value as soon as a separating direction is found.
double Gjk(const ConvexShape& a, const ConvexShape& b, bool early_exit) {
  Eigen::Vector3d d0 = a.p_AP - b.p_AP;
  if (d0.squaredNorm() < 1e-24) d0 = Eigen::Vector3d::UnitX();
  Simplex s;
  s.w[0] = MinkowskiSupport(a, b, -d0);
  s.n = 1;
  Eigen::Vector3d v = s.w[0];
  for (int it = 0; it < kGjkMaxIterations; ++it) {
    const double vv = v.squaredNorm();
    if (vv <= kGjkTinySq) return 0.0;
    const Eigen::Vector3d w = MinkowskiSupport(a, b, -v);
    const double vw = v.dot(w);
    if (early_exit && vw > 0) return std::sqrt(vv);  // −v separates: a lower bound > 0
    if (vv - vw <= kGjkRelative * vv) return std::sqrt(vv);
    for (int i = 0; i < s.n; ++i)
      if ((s.w[i] - w).squaredNorm() <= kGjkTinySq) return std::sqrt(vv);
    s.w[s.n++] = w;
    Eigen::Vector3d next;
    if (!ReduceSimplex(s, next)) return 0.0;
    if (next.squaredNorm() >= vv) return std::sqrt(vv);  // no progress: converged
    v = next;
  }
  return v.norm();
}

// True when the line o + t·d (d unit) passes farther than the bound's radius from its
// centre (with a little slack for rounding).
bool LineMissesSphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const PartBound& b) {
  const Eigen::Vector3d oc = b.center_O - o;
  return (oc - oc.dot(d) * d).squaredNorm() > b.radius_m * b.radius_m * (1 + 1e-9) + 1e-18;
}

}  // namespace

double Uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

double PartSurfaceArea(const Part& part) {
  const Eigen::Vector3d& s = part.size_m;
  switch (part.shape) {
    case Shape::kBox:
      return 8 * (s.x() * s.y() + s.y() * s.z() + s.x() * s.z());
    case Shape::kSphere:
      return 4 * kPi * s.x() * s.x();
    case Shape::kCylinder:
      return 4 * kPi * s.x() * s.y() + 2 * kPi * s.x() * s.x();
    case Shape::kCapsule:
      return 4 * kPi * s.x() * s.y() + 4 * kPi * s.x() * s.x();
    case Shape::kMesh: {
      double area = 0.0;
      for (const Eigen::Vector3i& f : part.mesh.faces) area += 0.5 * FaceCross(part.mesh, f).norm();
      return area;
    }
  }
  return 0.0;
}

std::vector<SurfacePoint> SampleSurface(const ObjectModel& object, int count,
                                        std::mt19937_64& rng) {
  std::vector<SurfacePoint> points;
  if (count <= 0 || object.parts.empty()) return points;
  std::vector<double> cum(object.parts.size());
  std::vector<MeshSampling> mesh_sampling(object.parts.size());
  double total = 0.0;
  for (size_t i = 0; i < object.parts.size(); ++i) {
    total += PartSurfaceArea(object.parts[i]);
    cum[i] = total;
    if (object.parts[i].shape == Shape::kMesh)
      mesh_sampling[i] = PrepareMeshSampling(object.parts[i].mesh);
  }
  if (!(total > 0)) return points;
  points.reserve(count);
  for (int k = 0; k < count; ++k) {
    const size_t i = PickByWeight(cum, Uniform01(rng));
    const Part& part = object.parts[i];
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::UnitZ();
    SamplePart(part, mesh_sampling[i], rng, p, n);
    SurfacePoint sp;
    sp.p_O = part.X_OP * p;
    sp.n_O = part.X_OP.linear() * n;
    sp.part = static_cast<int>(i);
    points.push_back(sp);
  }
  return points;
}

bool PointInsidePart(const Part& part, const Eigen::Vector3d& p_O, double depth_m) {
  const Eigen::Vector3d q = part.X_OP.inverse() * p_O;
  const Eigen::Vector3d& s = part.size_m;
  switch (part.shape) {
    case Shape::kBox:
      return (q.cwiseAbs() - s).maxCoeff() < -depth_m;
    case Shape::kSphere:
      return q.norm() < s.x() - depth_m;
    case Shape::kCylinder:
      return std::hypot(q.x(), q.y()) < s.x() - depth_m && std::abs(q.z()) < s.y() - depth_m;
    case Shape::kCapsule: {
      const Eigen::Vector3d axis_point(0, 0, std::clamp(q.z(), -s.y(), s.y()));
      return (q - axis_point).norm() < s.x() - depth_m;
    }
    case Shape::kMesh: {
      const TriangleMesh& mesh = part.mesh;
      if (mesh.faces.empty()) return false;
      const double orientation = MeshOrientation(mesh);
      for (const Eigen::Vector3i& f : mesh.faces) {
        const Eigen::Vector3d c = FaceCross(mesh, f);
        const double len = c.norm();
        if (len <= 0) continue;
        if (orientation * c.dot(q - mesh.vertices[f[0]]) / len >= -depth_m) return false;
      }
      return true;
    }
  }
  return false;
}

bool OnOuterSurface(const ObjectModel& object, const SurfacePoint& point, double depth_m,
                    const std::vector<PartBound>* bounds) {
  for (size_t i = 0; i < object.parts.size(); ++i) {
    if (static_cast<int>(i) == point.part) continue;
    if (bounds != nullptr &&
        ((*bounds)[i].center_O - point.p_O).norm() > (*bounds)[i].radius_m + 1e-12)
      continue;
    if (PointInsidePart(object.parts[i], point.p_O, depth_m)) return false;
  }
  return true;
}

std::optional<RaySpan> RaySpanOfPart(const Part& part, int part_index,
                                     const Eigen::Vector3d& o_O, const Eigen::Vector3d& d_O) {
  const Eigen::Matrix3d& R_OP = part.X_OP.linear();
  const Eigen::Vector3d o = R_OP.transpose() * (o_O - part.X_OP.translation());
  const Eigen::Vector3d d = R_OP.transpose() * d_O;
  const Interval in = PartInterval(part, o, d);
  if (in.empty) return std::nullopt;
  RaySpan span;
  span.t_in = in.t0;
  span.t_out = in.t1;
  span.n_in = R_OP * in.n0;
  span.n_out = R_OP * in.n1;
  span.part = part_index;
  return span;
}

std::optional<RayHit> RayCast(const ObjectModel& object, const Eigen::Vector3d& o_O,
                              const Eigen::Vector3d& d_O, double t_max_m,
                              const std::vector<PartBound>* bounds) {
  std::optional<RayHit> best;
  for (size_t i = 0; i < object.parts.size(); ++i) {
    if (bounds != nullptr && LineMissesSphere(o_O, d_O, (*bounds)[i])) continue;
    const auto span = RaySpanOfPart(object.parts[i], static_cast<int>(i), o_O, d_O);
    if (!span || span->t_out < 0 || span->t_in > t_max_m) continue;
    RayHit hit;
    hit.part = span->part;
    if (span->t_in < 0) {
      hit.t = 0.0;
      hit.p_O = o_O;
      hit.n_O = -d_O;
      hit.started_inside = true;
      return hit;
    }
    if (best && best->t <= span->t_in) continue;
    hit.t = span->t_in;
    hit.p_O = o_O + hit.t * d_O;
    hit.n_O = span->n_in;
    best = hit;
  }
  return best;
}

std::optional<RayHit> RayExit(const ObjectModel& object, const Eigen::Vector3d& p_O,
                              const Eigen::Vector3d& d_O, double join_m,
                              const std::vector<PartBound>* bounds) {
  std::vector<RaySpan> spans;
  for (size_t i = 0; i < object.parts.size(); ++i) {
    if (bounds != nullptr && LineMissesSphere(p_O, d_O, (*bounds)[i])) continue;
    if (auto span = RaySpanOfPart(object.parts[i], static_cast<int>(i), p_O, d_O))
      spans.push_back(*span);
  }
  std::sort(spans.begin(), spans.end(), [](const RaySpan& a, const RaySpan& b) {
    return a.t_in < b.t_in || (a.t_in == b.t_in && a.part < b.part);
  });
  bool entered = false;
  for (const RaySpan& s : spans) entered |= s.t_in <= join_m && s.t_out > join_m;
  if (!entered) return std::nullopt;
  double end = join_m;
  const RaySpan* last = nullptr;
  for (const RaySpan& s : spans) {
    if (s.t_in > end + join_m) break;
    if (s.t_out > end) {
      end = s.t_out;
      last = &s;
    }
  }
  assert(last != nullptr);
  RayHit hit;
  hit.t = end;
  hit.p_O = p_O + end * d_O;
  hit.n_O = last->n_out;
  hit.part = last->part;
  return hit;
}

Eigen::Vector3d ConvexShape::Support(const Eigen::Vector3d& d_A) const {
  const Eigen::Vector3d d = R_AP.transpose() * d_A;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  switch (shape) {
    case Shape::kBox:
      p = {d.x() >= 0 ? size_m.x() : -size_m.x(), d.y() >= 0 ? size_m.y() : -size_m.y(),
           d.z() >= 0 ? size_m.z() : -size_m.z()};
      break;
    case Shape::kSphere: {
      const double len = d.norm();
      p = len > 0 ? Eigen::Vector3d(size_m.x() / len * d) : Eigen::Vector3d(size_m.x(), 0, 0);
      break;
    }
    case Shape::kCylinder: {
      const double len = std::hypot(d.x(), d.y());
      p.z() = d.z() >= 0 ? size_m.y() : -size_m.y();
      if (len > 0) {
        p.x() = size_m.x() * d.x() / len;
        p.y() = size_m.x() * d.y() / len;
      } else {
        p.x() = p.y() = 0.0;
      }
      break;
    }
    case Shape::kCapsule: {
      const double len = d.norm();
      p = len > 0 ? Eigen::Vector3d(size_m.x() / len * d) : Eigen::Vector3d::Zero();
      p.z() += d.z() >= 0 ? size_m.y() : -size_m.y();
      break;
    }
    case Shape::kMesh: {
      p = Eigen::Vector3d::Zero();
      if (vertices != nullptr && !vertices->empty()) {
        double best = -kInf;
        for (const Eigen::Vector3d& v : *vertices) {
          const double x = v.dot(d);
          if (x > best) {
            best = x;
            p = v;
          }
        }
      }
      break;
    }
  }
  return R_AP * p + p_AP;
}

ConvexShape PartShape(const Part& part, const Pose& X_AO) {
  ConvexShape c;
  c.shape = part.shape;
  const Pose X_AP = X_AO * part.X_OP;
  c.R_AP = X_AP.linear();
  c.p_AP = X_AP.translation();
  c.size_m = part.size_m;
  if (part.shape == Shape::kMesh) c.vertices = &part.mesh.vertices;
  return c;
}

ConvexShape BoxShape(const OrientedBox& box_A) {
  ConvexShape c;
  c.shape = Shape::kBox;
  c.R_AP = box_A.X_AB.linear();
  c.p_AP = box_A.X_AB.translation();
  c.size_m = box_A.half_extents_m;
  return c;
}

double GjkDistance(const ConvexShape& a, const ConvexShape& b) { return Gjk(a, b, false); }

bool GjkIntersect(const ConvexShape& a, const ConvexShape& b) { return Gjk(a, b, true) == 0.0; }

bool BoxPenetratesPart(const OrientedBox& box_O, const Part& part, double tolerance_m) {
  OrientedBox shrunk = box_O;
  shrunk.half_extents_m = (box_O.half_extents_m.array() - tolerance_m).max(0.0);
  return GjkIntersect(BoxShape(shrunk), PartShape(part));
}

std::vector<PartBound> PartBounds(const ObjectModel& object) {
  std::vector<PartBound> bounds;
  bounds.reserve(object.parts.size());
  for (const Part& part : object.parts) {
    const Eigen::Vector3d& s = part.size_m;
    Eigen::Vector3d c_P = Eigen::Vector3d::Zero(), half = Eigen::Vector3d::Zero();
    double r = 0.0;
    switch (part.shape) {
      case Shape::kBox:
        half = s;
        r = s.norm();
        break;
      case Shape::kSphere:
        half = Eigen::Vector3d::Constant(s.x());
        r = s.x();
        break;
      case Shape::kCylinder:
        half = {s.x(), s.x(), s.y()};
        r = std::hypot(s.x(), s.y());
        break;
      case Shape::kCapsule:
        half = {s.x(), s.x(), s.x() + s.y()};
        r = s.x() + s.y();
        break;
      case Shape::kMesh: {
        if (part.mesh.vertices.empty()) break;
        Eigen::Vector3d lo = part.mesh.vertices[0], hi = lo;
        for (const Eigen::Vector3d& v : part.mesh.vertices) {
          lo = lo.cwiseMin(v);
          hi = hi.cwiseMax(v);
        }
        c_P = 0.5 * (lo + hi);
        half = 0.5 * (hi - lo);
        for (const Eigen::Vector3d& v : part.mesh.vertices) r = std::max(r, (v - c_P).norm());
        break;
      }
    }
    PartBound b;
    b.center_O = part.X_OP * c_P;
    b.radius_m = r;
    b.box_O.X_AB = part.X_OP;
    b.box_O.X_AB.translation() = b.center_O;
    b.box_O.half_extents_m = half;
    bounds.push_back(b);
  }
  return bounds;
}

bool BoxesOverlap(const OrientedBox& a, const OrientedBox& b) {
  const Eigen::Matrix3d& Ra = a.X_AB.linear();
  const Eigen::Matrix3d& Rb = b.X_AB.linear();
  const Eigen::Vector3d t = b.X_AB.translation() - a.X_AB.translation();
  auto separates = [&](const Eigen::Vector3d& axis) {
    const double len2 = axis.squaredNorm();
    if (len2 < 1e-18) return false;  // parallel edges: covered by the face axes
    double ra = 0, rb = 0;
    for (int i = 0; i < 3; ++i) {
      ra += a.half_extents_m[i] * std::abs(Ra.col(i).dot(axis));
      rb += b.half_extents_m[i] * std::abs(Rb.col(i).dot(axis));
    }
    return std::abs(t.dot(axis)) > (ra + rb) * (1 + 1e-12);
  };
  for (int i = 0; i < 3; ++i)
    if (separates(Ra.col(i)) || separates(Rb.col(i))) return false;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (separates(Ra.col(i).cross(Rb.col(j)))) return false;
  return true;
}

int BoxPenetratesObject(const OrientedBox& box_O, const ObjectModel& object,
                        const std::vector<PartBound>& bounds, double tolerance_m) {
  const double box_r = box_O.half_extents_m.norm();
  for (size_t i = 0; i < object.parts.size(); ++i) {
    if ((bounds[i].center_O - box_O.X_AB.translation()).norm() > box_r + bounds[i].radius_m)
      continue;
    if (!BoxesOverlap(box_O, bounds[i].box_O)) continue;
    if (BoxPenetratesPart(box_O, object.parts[i], tolerance_m)) return static_cast<int>(i);
  }
  return -1;
}

double BoxLowestZ(const OrientedBox& box_W) {
  const Eigen::Matrix3d& R = box_W.X_AB.linear();
  double reach = 0.0;
  for (int i = 0; i < 3; ++i) reach += std::abs(R(2, i)) * box_W.half_extents_m[i];
  return box_W.X_AB.translation().z() - reach;
}

bool BoxBelowTable(const OrientedBox& box_W, double tolerance_m) {
  return BoxLowestZ(box_W) < -tolerance_m;
}

}  // namespace graspscore
