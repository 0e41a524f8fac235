// The skeleton shared by the libFuzzer harnesses. graspscore's readers take paths, so each
// input is written to a file in a per-process scratch folder and the reader is called on
// it. An InputError naming that file is the expected answer to bad input; anything else (an
// InputError that does not name the file, another exception, a crash, a leak, UB) is a
// finding.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

#include "analyzer/error.h"

namespace graspscore::fuzz {

// A closed cube (0.02 m, outward faces) that inputs may reference as a mesh file.
inline constexpr std::string_view kCubeObj =
    "v 0 0 0\nv 0.02 0 0\nv 0.02 0.02 0\nv 0 0.02 0\n"
    "v 0 0 0.02\nv 0.02 0 0.02\nv 0.02 0.02 0.02\nv 0 0.02 0.02\n"
    "f 1 4 3\nf 1 3 2\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
    "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";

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

}  // namespace graspscore::fuzz
