#include "cli/common.h"

#include <filesystem>

#include "analyzer/error.h"
#include "analyzer/object_io.h"
#ifdef GRASPSCORE_HAVE_MJCF
#include "mjcf/urdf.h"
#endif

namespace graspscore::cli {

ObjectModel LoadObjectArg(const std::string& spec, std::optional<double> mass_kg) {
  if (mass_kg && !(*mass_kg > 0))
    ThrowInput("--mass", "", "must be > 0 kg, got " + std::to_string(*mass_kg));
  const std::string ext = std::filesystem::path(spec).extension().string();
  if (ext == ".urdf" || ext == ".URDF") {
#ifdef GRASPSCORE_HAVE_MJCF
    return LoadUrdfObject(spec, mass_kg);
#else
    ThrowInput(spec, "", "URDF objects need the mjcf library, which this build lacks");
#endif
  }
  return LoadObject(spec, mass_kg);
}

GripperSpec LoadGripperArg(const std::string& gripper_path, const std::string& limits_path) {
  GripperSpec spec = gripper_path.empty() ? DefaultGripperSpec() : ReadGripperSpec(gripper_path);
  if (!limits_path.empty()) ApplyLimits(limits_path, spec);
  return spec;
}

std::optional<TorqueModel> ParseModelArg(const std::string& name) {
  if (name.empty()) return std::nullopt;
  const auto m = ParseTorqueModel(name);
  if (!m) ThrowInput("--model", "", "expected thesis, table or contact, got \"" + name + "\"");
  return m;
}

void CheckNotSameFile(const std::string& out, const std::string& input, const std::string& flag) {
  std::error_code ec;
  const bool same = std::filesystem::equivalent(out, input, ec);
  if ((!ec && same) || std::filesystem::weakly_canonical(out, ec) == std::filesystem::weakly_canonical(input, ec))
    ThrowInput(flag, "", "\"" + out + "\" is an input of this command (" + input + "); choose another output");
}

std::string ModelHelp() {
  return "torque model: thesis (constant limits, friction at the CoM's projection), table (the "
         "thesis' limits, slides on the support with jamming) or contact (limits from the contacts, "
         "slides as table); default: the gripper spec's (" +
         std::string(TorqueModelName(DefaultGripperSpec().model)) + ")";
}

std::string ObjectHelp() {
  std::string names;
  for (const auto& n : BuiltinObjectNames()) names += (names.empty() ? "" : ", ") + n;
  return "object: a built-in name (" + names +
         "), a graspscore.object/1 JSON file, a mesh file (OBJ, STL, PLY, glTF; needs --mass) "
         "or a URDF";
}

}  // namespace graspscore::cli
