// Argument helpers shared by the subcommands.
#pragma once

#include <optional>
#include <string>

#include "analyzer/gripper.h"
#include "analyzer/object.h"

namespace graspscore::cli {

// Loads --object: a built-in name, object JSON, mesh file (with --mass) or URDF.
ObjectModel LoadObjectArg(const std::string& spec, std::optional<double> mass_kg);

// Loads --gripper (default: the shipped Fetch spec) and applies --limits when given.
GripperSpec LoadGripperArg(const std::string& gripper_path, const std::string& limits_path);

// Help text listing the built-in objects.
std::string ObjectHelp();

// --model: "thesis", "table" or "contact"; nullopt for "" (the gripper spec's model).
std::optional<TorqueModel> ParseModelArg(const std::string& name);

// Throws InputError (naming `flag`) when `out` is the same file as `input`.
void CheckNotSameFile(const std::string& out, const std::string& input, const std::string& flag);

// The help text of --model.
std::string ModelHelp();

}  // namespace graspscore::cli
