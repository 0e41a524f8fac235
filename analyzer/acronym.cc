#include "analyzer/acronym.h"

#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "analyzer/error.h"
#include "analyzer/json_util.h"
#include "analyzer/mass_properties.h"
#include "analyzer/object_io.h"
#include "analyzer/ranges.h"

namespace graspscore {
namespace {

// An open HDF5 file (errors printed by the library are silenced; every failure is an InputError).
class H5File {
 public:
  explicit H5File(const std::string& path) : path_(path) {
    CheckRegularFile(path);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    id_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id_ < 0) ThrowInput(path, "", "not an HDF5 file");
  }
  ~H5File() {
    if (id_ >= 0) H5Fclose(id_);
  }
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;

  // A numeric dataset as doubles, with its dimensions.
  std::vector<double> Doubles(const std::string& name, std::vector<hsize_t>* dims) const {
    const hid_t d = Open(name);
    const hid_t space = H5Dget_space(d);
    const int rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> shape(static_cast<size_t>(std::max(rank, 0)));
    if (rank > 0) H5Sget_simple_extent_dims(space, shape.data(), nullptr);
    hsize_t n = 1;
    for (hsize_t s : shape) n *= s;
    std::vector<double> out(static_cast<size_t>(n));
    const herr_t ok = H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
    H5Sclose(space);
    H5Dclose(d);
    if (ok < 0) ThrowInput(path_, name, "is not numeric");
    if (dims) *dims = shape;
    for (size_t i = 0; i < out.size(); ++i)
      if (!std::isfinite(out[i])) ThrowInput(path_, name + "[" + std::to_string(i) + "]", "is not finite");
    return out;
  }

  double Scalar(const std::string& name) const {
    const std::vector<double> v = Doubles(name, nullptr);
    if (v.size() != 1) ThrowInput(path_, name, "expected one number, got " + std::to_string(v.size()));
    return v[0];
  }

  // A string dataset (fixed or variable length).
  std::string String(const std::string& name) const {
    const hid_t d = Open(name);
    const hid_t type = H5Dget_type(d);
    std::string out;
    bool ok = H5Tget_class(type) == H5T_STRING;
    if (ok && H5Tis_variable_str(type) > 0) {
      char* s = nullptr;
      const hid_t mem = H5Tcopy(H5T_C_S1);
      H5Tset_size(mem, H5T_VARIABLE);
      ok = H5Dread(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, &s) >= 0 && s != nullptr;
      if (ok) out = s;
      if (s) H5free_memory(s);
      H5Tclose(mem);
    } else if (ok) {
      std::string buf(H5Tget_size(type), '\0');
      ok = H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) >= 0;
      out = buf.substr(0, buf.find('\0'));
    }
    H5Tclose(type);
    H5Dclose(d);
    if (!ok) ThrowInput(path_, name, "expected a string");
    return out;
  }

 private:
  hid_t Open(const std::string& name) const {
    if (H5Lexists(id_, name.substr(0, name.find('/')).c_str(), H5P_DEFAULT) <= 0 ||
        H5Lexists(id_, name.c_str(), H5P_DEFAULT) <= 0)
      ThrowInput(path_, name, "missing");
    const hid_t d = H5Dopen2(id_, name.c_str(), H5P_DEFAULT);
    if (d < 0) ThrowInput(path_, name, "is not a dataset");
    return d;
  }

  std::string path_;
  hid_t id_ = -1;
};

}  // namespace

Pose PandaToG() {
  Pose X = Pose::Identity();
  X.linear().col(0) = Eigen::Vector3d(0, 0, 1);  // G's x (approach) = the Panda's z
  X.linear().col(1) = Eigen::Vector3d(1, 0, 0);  // G's y (closing) = the Panda's x
  X.linear().col(2) = Eigen::Vector3d(0, 1, 0);  // G's z = the Panda's y
  X.translation() = Eigen::Vector3d(0, 0, 0.1034);
  return X;
}

bool IsAcronymFile(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".h5" || ext == ".hdf5";
}

std::vector<Grasp> ReadAcronymGrasps(const std::string& path) {
  const H5File f(path);
  std::vector<hsize_t> dims;
  const std::vector<double> T = f.Doubles("grasps/transforms", &dims);
  if (dims.size() != 3 || dims[1] != 4 || dims[2] != 4)
    ThrowInput(path, "grasps/transforms", "expected an N × 4 × 4 array");
  std::vector<hsize_t> ldims;
  const std::vector<double> labels = f.Doubles("grasps/qualities/flex/object_in_gripper", &ldims);
  if (labels.size() != dims[0])
    ThrowInput(path, "grasps/qualities/flex/object_in_gripper",
               "expected " + std::to_string(dims[0]) + " labels, got " + std::to_string(labels.size()));
  std::vector<Grasp> grasps(static_cast<size_t>(dims[0]));
  const Pose X_PG = PandaToG();
  for (size_t i = 0; i < grasps.size(); ++i) {
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) M(r, c) = T[16 * i + 4 * static_cast<size_t>(r) + static_cast<size_t>(c)];
    const Pose X_OP = CheckedPose(M, path, "grasps/transforms[" + std::to_string(i) + "]");
    const std::string n = std::to_string(i + 1);
    grasps[i].id = "a" + std::string(n.size() < 5 ? 5 - n.size() : 0, '0') + n;
    grasps[i].X_OG = X_OP * X_PG;
    grasps[i].label = labels[i] != 0.0;
  }
  return grasps;
}

ObjectModel ReadAcronymObject(const std::string& path, const std::string& mesh_root) {
  const H5File f(path);
  const std::string file = f.String("object/file");
  const double scale = CheckRange(f.Scalar("object/scale"), ranges::kSizeM, path, "object/scale");
  const double mass = CheckRange(f.Scalar("object/mass"), ranges::kMassKg, path, "object/mass");
  std::vector<hsize_t> dims;
  const std::vector<double> com = f.Doubles("object/com", &dims);
  if (com.size() != 3) ThrowInput(path, "object/com", "expected 3 numbers");
  const double friction = CheckRange(f.Scalar("object/friction"), ranges::kFriction, path, "object/friction");
  const std::filesystem::path mesh = std::filesystem::path(mesh_root) / file;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(mesh, ec))
    ThrowInput(path, "object/file", "no mesh file " + mesh.string() + " (from \"" + file + "\" under --mesh-root " + mesh_root + ")");
  ObjectModel o;
  o.name = std::filesystem::path(file).stem().string();
  o.source = path;
  o.friction = friction;
  for (TriangleMesh& m : ReadMeshFile(mesh.string())) {
    Part p;
    p.name = "mesh" + std::to_string(o.parts.size());
    p.shape = Shape::kMesh;
    for (Eigen::Vector3d& v : m.vertices) v *= scale;
    p.mesh = std::move(m);
    p.density_kgm3 = 1000.0;
    o.parts.push_back(std::move(p));
  }
  FinishObject(o, mass, path);  // the geometry's mass properties first
  // ACRONYM's CoM, with the geometry's inertia moved to it (parallel axis).
  GivenMassProperties g;
  g.source = MassSource::kObjectFile;
  g.field = "object";
  g.props_O = o.props_O;
  g.props_O.com_m = Eigen::Vector3d(com[0], com[1], com[2]);
  const Eigen::Vector3d d = o.props_O.com_m - g.props_O.com_m;
  g.props_O.inertia_kgm2 += mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  o.given = g;
  FinishObject(o, mass, path);
  return o;
}

}  // namespace graspscore
