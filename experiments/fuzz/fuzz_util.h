// The skeleton shared by the libFuzzer harnesses. graspscore's readers take paths, so each
// input is written to a file in a per-process scratch folder and the reader is called on
// it. An InputError naming that file is the expected answer to bad input; anything else (an
// InputError that does not name the file, another exception, a crash, a leak, UB, an object
// accepted with mass properties out of range) is a finding.
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

#include "analyzer/error.h"
#include "analyzer/object.h"

namespace graspscore::fuzz {

// A closed cube (edge 0.02 m, outward faces) as an ASCII STL, for inputs that reference a mesh
// file. STL, not OBJ: assimp's OBJ importer fills a 16 MiB buffer for every file it reads.
inline std::string CubeStl() {
  // Vertex i at 0.02 m · (i & 1, i >> 1 & 1, i >> 2 & 1).
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  const auto coord = [](int i, int bit) { return (i >> bit & 1) ? " 0.02" : " 0"; };
  std::string s = "solid cube\n";
  for (const auto& f : faces) {
    s += "facet normal 0 0 0\nouter loop\n";
    for (int i : f) s += std::string("vertex") + coord(i, 0) + coord(i, 1) + coord(i, 2) + "\n";
    s += "endloop\nendfacet\n";
  }
  return s + "endsolid cube\n";
}

// The scratch folder of this process: /dev/shm/graspscore-fuzz-<pid> (the temp folder when
// /dev/shm cannot be used), made on first use and removed at exit.
class Scratch {
 public:
  static const std::filesystem::path& Dir() {
    static const Scratch scratch;
    return scratch.dir_;
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

 private:
  Scratch() {
    const std::string name = "graspscore-fuzz-" + std::to_string(getpid());
    std::error_code ec;
    dir_ = std::filesystem::path("/dev/shm") / name;
    std::filesystem::create_directories(dir_, ec);
    if (ec) {
      dir_ = std::filesystem::temp_directory_path() / name;
      std::filesystem::create_directories(dir_);
    }
  }
  std::filesystem::path dir_;
};

// Writes `size` bytes to the scratch file `name` and returns its path.
inline std::string WriteFile(const std::string& name, const void* data, size_t size) {
  const std::string path = (Scratch::Dir() / name).string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0)
    std::abort();  // the harness' own failure, not the reader's
  return path;
}

// WriteFile of a text.
inline std::string WriteFile(const std::string& name, std::string_view text) {
  return WriteFile(name, text.data(), text.size());
}

// Runs read(); true if it accepted the input, false on an InputError naming the scratch
// folder. An InputError that does not name it aborts; other exceptions escape.
template <class Read>
bool Accepts(Read&& read) {
  try {
    read();
    return true;
  } catch (const InputError& e) {
    if (std::string_view(e.what()).find(Scratch::Dir().string()) != std::string_view::npos)
      return false;
    std::fprintf(stderr, "InputError that names no input file: %s\n", e.what());
    std::abort();
  }
}

// Aborts unless an accepted object's mass is finite and > 0 and its centre of mass, inertia
// and resting pose are finite.
inline void CheckObject(const ObjectModel& object) {
  const MassProperties& mp = object.props_O;
  if (std::isfinite(mp.mass_kg) && mp.mass_kg > 0 && mp.com_m.allFinite() &&
      mp.inertia_kgm2.allFinite() && object.X_WO.matrix().allFinite())
    return;
  std::fprintf(stderr, "accepted an object with mass %g kg, CoM (%g, %g, %g), inertia[0][0] %g\n",
               mp.mass_kg, mp.com_m.x(), mp.com_m.y(), mp.com_m.z(), mp.inertia_kgm2(0, 0));
  std::abort();
}

}  // namespace graspscore::fuzz
