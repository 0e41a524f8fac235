// Writes small ACRONYM-format HDF5 files for the tests (the analyzer's and the command line's).
#pragma once

#include <hdf5.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/analyzer/test_util.h"

namespace graspscore::testing {

inline void WriteDoubles(hid_t file, const std::string& name, const std::vector<hsize_t>& dims, const std::vector<double>& v) {
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hid_t d = H5Dcreate2(file, name.c_str(), H5T_NATIVE_DOUBLE, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  H5Pclose(lcpl);
  H5Sclose(space);
}

inline void WriteString(hid_t file, const std::string& name, const std::string& text) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, text.size() + 1);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hid_t d = H5Dcreate2(file, name.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str());
  H5Dclose(d);
  H5Pclose(lcpl);
  H5Sclose(space);
  H5Tclose(type);
}

// A 4 cm cube mesh under meshes/Box/, and an ACRONYM file with two Panda grasps from above
// whose grasp centres (0.1034 m along the Panda's z) are 15 mm above the cube's centre and 5 mm beside that,
// labelled success and failure.
inline std::string WriteAcronymFile(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir / "meshes" / "Box");
  testing::WriteText(dir / "meshes" / "Box" / "cube.obj",
                     "v -0.02 -0.02 -0.02\nv 0.02 -0.02 -0.02\nv 0.02 0.02 -0.02\nv -0.02 0.02 -0.02\n"
                     "v -0.02 -0.02 0.02\nv 0.02 -0.02 0.02\nv 0.02 0.02 0.02\nv -0.02 0.02 0.02\n"
                     "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n");
  const std::string path = (dir / "Box_cube_0.2.h5").string();
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  // Panda z (approach) straight down, x (closing) along the world's x.
  std::vector<double> T = {1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0.1034 + 0.015, 0, 0, 0, 1,
                           1, 0, 0, 0.005, 0, -1, 0, 0, 0, 0, -1, 0.1034 + 0.015, 0, 0, 0, 1};
  WriteDoubles(f, "grasps/transforms", {2, 4, 4}, T);
  WriteDoubles(f, "grasps/qualities/flex/object_in_gripper", {2}, {1, 0});
  WriteString(f, "object/file", "meshes/Box/cube.obj");
  WriteDoubles(f, "object/scale", {1}, {1.0});
  WriteDoubles(f, "object/mass", {1}, {0.2});
  WriteDoubles(f, "object/com", {3}, {0.004, 0, 0});
  WriteDoubles(f, "object/friction", {1}, {0.7});
  H5Fclose(f);
  return path;
}

}  // namespace graspscore::testing
