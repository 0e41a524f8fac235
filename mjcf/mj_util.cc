#include "mjcf/mj_util.h"

#include <atomic>
#include <cstring>
#include <mutex>
#include <vector>

namespace graspscore {
namespace {

std::atomic<std::uint64_t> g_warning_count{0};
thread_local std::string t_last_warning;

// MuJoCo calls this where it would otherwise print, wait for Enter and exit. The engine does
// not expect it to return, so it throws; the libraries that call into MuJoCo catch it at
// their boundary.
void ThrowingErrorHandler(const char* msg) { throw MujocoError(std::string("MuJoCo: ") + msg); }

void CountingWarningHandler(const char* msg) {
  g_warning_count.fetch_add(1, std::memory_order_relaxed);
  t_last_warning = msg;
}

// The mjVFS struct holds 2000 file names of 1000 chars: keep it on the heap.
struct Vfs {
  Vfs() : vfs(std::make_unique<mjVFS>()) { mj_defaultVFS(vfs.get()); }
  ~Vfs() { mj_deleteVFS(vfs.get()); }
  Vfs(const Vfs&) = delete;
  Vfs& operator=(const Vfs&) = delete;
  std::unique_ptr<mjVFS> vfs;
};

const char* kWarningNames[mjNWARNING] = {"near-singular inertia", "contact list full",
                                         "constraint list full",  "visual geom list full",
                                         "bad qpos",              "bad qvel",
                                         "bad qacc",              "bad ctrl"};

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = ThrowingErrorHandler;
    mju_user_warning = CountingWarningHandler;
  });
}

std::uint64_t MujocoWarningCount() { return g_warning_count.load(std::memory_order_relaxed); }

std::string LastMujocoWarning() { return t_last_warning; }

ModelPtr CompileMjcf(const std::map<std::string, std::string>& files, const std::string& main,
                     const std::string& what) {
  InstallMujocoHandlers();
  Vfs vfs;
  for (const auto& [name, text] : files) {
    if (name.size() >= mjMAXVFSNAME)
      throw MujocoError(what + ": file name too long for MuJoCo's VFS: " + name);
    const int rc = mj_makeEmptyFileVFS(vfs.vfs.get(), name.c_str(), static_cast<int>(text.size()));
    if (rc != 0)
      throw MujocoError(what + ": cannot add " + name + " to MuJoCo's VFS (code " +
                        std::to_string(rc) + ")");
    const int id = mj_findFileVFS(vfs.vfs.get(), name.c_str());
    std::memcpy(vfs.vfs->filedata[id], text.data(), text.size());
  }
  std::vector<char> error(4096, '\0');
  mjModel* m = mj_loadXML(main.c_str(), vfs.vfs.get(), error.data(), static_cast<int>(error.size()));
  if (m == nullptr) throw MujocoError(what + ": MuJoCo: " + std::string(error.data()));
  return ModelPtr(m);
}

DataPtr MakeData(const mjModel* m) {
  InstallMujocoHandlers();
  mjData* d = mj_makeData(m);
  if (d == nullptr) throw MujocoError("MuJoCo: could not allocate mjData");
  return DataPtr(d);
}

int DataWarningCount(const mjData* d) {
  int n = 0;
  for (int i = 0; i < mjNWARNING; ++i) n += d->warning[i].number;
  return n;
}

std::string DataWarningText(const mjData* d) {
  std::string s;
  for (int i = 0; i < mjNWARNING; ++i) {
    if (d->warning[i].number == 0) continue;
    if (!s.empty()) s += ", ";
    s += std::string(kWarningNames[i]) + " (x" + std::to_string(d->warning[i].number) + ")";
  }
  return s;
}

}  // namespace graspscore
