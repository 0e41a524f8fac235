// MuJoCo at graspscore's boundary: owning pointers, process-wide error and warning handlers,
// and compiling MJCF text held in memory (MuJoCo's virtual file system).
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

namespace graspscore {

// An error reported by MuJoCo (compiler or engine); what() carries MuJoCo's message.
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Installs graspscore's MuJoCo handlers once per process (thread-safe; later calls do
// nothing): errors throw MujocoError instead of waiting on stdin and exiting; warnings are
// counted and remembered instead of printed. Every function here calls it.
void InstallMujocoHandlers();

// Number of MuJoCo warnings raised so far in this process (all threads).
std::uint64_t MujocoWarningCount();

// The last MuJoCo warning raised on the calling thread ("" if none).
std::string LastMujocoWarning();

// Compiles the MJCF file `main` from in-memory files (name → contents; names as the MJCF
// refers to them). Throws MujocoError with MuJoCo's message (prefixed by `what`) on failure.
ModelPtr CompileMjcf(const std::map<std::string, std::string>& files, const std::string& main,
                     const std::string& what);

// A fresh mjData for a model; throws MujocoError if MuJoCo cannot allocate it.
DataPtr MakeData(const mjModel* m);

// Sum of mjData's warning counters (bad qacc, contact list full, ...).
int DataWarningCount(const mjData* d);

// Names the warnings counted in d, e.g. "bad qacc (x3)"; "" when none.
std::string DataWarningText(const mjData* d);

}  // namespace graspscore
