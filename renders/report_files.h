// The report from files (`graspscore report` and the Python module): an analysis file with
// optional rollouts and limits files, the object drawn from its built-in name or a given file.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "renders/report.h"

namespace graspscore {

struct ReportFilesOptions {
  std::string analysis;               // graspscore.analysis/1 file (required)
  std::string rollouts;               // graspscore.rollout/1 file ("": none)
  std::string limits;                 // graspscore.limits/1 file ("": none)
  std::string object;                 // the object drawn ("": the analysis' built-in object)
  std::optional<double> mass_kg;      // the object's mass (mesh files)
  std::string gripper;                // --gripper for the geometry ("": the analysis' built-in gripper, else the Fetch)
  bool strict_inertia = false;        // a URDF gripper's invalid inertia refused (--strict-inertia)
  std::string params;                 // validator parameters JSON ("": defaults)
  std::string scene;                  // scene options JSON ("": defaults, the analysis' table friction)
  std::string pad_model;              // "dome", "box", "grid" ("": the scene's)
  std::uint64_t seed = 0;             // pose-noise seed of the rollouts (filmstrips)
  ReportOptions report;               // images, sizes, glyphs, filmstrips
  std::string out_dir;
  std::function<void(const std::string&)> warn;  // a warning a user should read (optional)
};

// Reads the files, builds the object's scene (with the analysis' limits on the gripper's
// geometry) when images are wanted, and writes the report. InputError for bad input, naming
// the file and the field.
ReportSummary WriteReportFromFiles(const ReportFilesOptions& o);

}  // namespace graspscore
