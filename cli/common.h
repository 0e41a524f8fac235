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

}  // namespace graspscore::cli
