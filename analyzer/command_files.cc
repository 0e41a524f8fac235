#include "analyzer/command_files.h"

#include <sys/stat.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <utility>

#include "analyzer/error.h"

namespace graspscore {
namespace {
namespace fs = std::filesystem;

using FileId = std::pair<dev_t, ino_t>;

// One command's record; the rollout threads may read files too, hence the lock.
struct Record {
  std::mutex mutex;
  int depth = 0;
  std::map<FileId, std::string> inputs;  // identity -> the name it was read under
  std::set<FileId> output_ids;           // outputs that existed when claimed
  std::set<fs::path> output_paths;       // every output, canonical
};

Record& TheRecord() {
  static Record record;
  return record;
}

// The identity of an existing file (following symlinks); false when there is none.
bool IdOf(const std::string& path, FileId& id) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  id = {st.st_dev, st.st_ino};
  return true;
}

fs::path Canonical(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(path, ec);
  return ec ? fs::absolute(path, ec).lexically_normal() : p;
}

}  // namespace

CommandFiles::CommandFiles() {
  Record& r = TheRecord();
  const std::lock_guard<std::mutex> lock(r.mutex);
  if (r.depth++ > 0) return;
  r.inputs.clear();
  r.output_ids.clear();
  r.output_paths.clear();
}

CommandFiles::~CommandFiles() {
  Record& r = TheRecord();
  const std::lock_guard<std::mutex> lock(r.mutex);
  --r.depth;
}

void RecordInput(const std::string& path) {
  Record& r = TheRecord();
  const std::lock_guard<std::mutex> lock(r.mutex);
  FileId id;
  if (r.depth == 0 || !IdOf(path, id)) return;
  if (r.output_ids.count(id) || r.output_paths.count(Canonical(path))) return;
  r.inputs.emplace(id, path);
}

void ClaimOutput(const std::string& path, const std::string& flag) {
  Record& r = TheRecord();
  const std::lock_guard<std::mutex> lock(r.mutex);
  if (r.depth == 0) return;
  FileId id;
  const bool exists = IdOf(path, id);
  if (exists) {
    const auto it = r.inputs.find(id);
    if (it != r.inputs.end())
      ThrowInput(flag, "", "\"" + path + "\" is an input of this command (the same file as \"" + it->second +
                               "\", which it reads); choose another output");
    r.output_ids.insert(id);
  }
  r.output_paths.insert(Canonical(path));
}

std::vector<std::string> RecordedInputs() {
  Record& r = TheRecord();
  const std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> out;
  for (const auto& [id, name] : r.inputs) out.push_back(name);
  return out;
}

}  // namespace graspscore
