// The files one command reads and writes, so that an output never overwrites an input.
//
// While a CommandFiles is alive (the CLI's whole command; each call into the Python module),
// every file read through the file layer (CheckRegularFile: ReadTextFile, ReadJsonFile, the mesh,
// URDF, HDF5, PLY and numpy readers) is recorded as an input of the command, and every output
// written through it (ResolveOutputFile: WriteFileAtomically, WriteJsonFile, JsonLinesWriter, the
// images) is refused when it is the same file as one of them: the same device and inode, so a
// symlink, a hard link, "./x" and "x" are all caught. A file claimed as an output before it is
// read (a resumed rollouts file, a run folder's files, a cache) is the command's own and stays an
// output when it is read back. Outside a CommandFiles nothing is recorded or checked.
#pragma once

#include <string>
#include <vector>

namespace graspscore {

// Opens the record of one command's files for as long as it lives; a nested one shares the
// outer one's record.
class CommandFiles {
 public:
  CommandFiles();
  ~CommandFiles();
  CommandFiles(const CommandFiles&) = delete;
  CommandFiles& operator=(const CommandFiles&) = delete;
};

// Records an existing file as an input of the running command (unless it is one of its outputs).
void RecordInput(const std::string& path);

// Records `path` as an output of the running command; InputError naming `flag`, the output and
// the input when it is the same file as an input.
void ClaimOutput(const std::string& path, const std::string& flag);

// The inputs recorded so far, as they were named when read.
std::vector<std::string> RecordedInputs();

}  // namespace graspscore
