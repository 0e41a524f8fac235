// The thesis-table experiment (`graspscore experiment thesis-table`, README "The thesis'
// experiment"): the twelve cluttered scenes of the thesis' chapter 4, five seeded trials per
// object and method (baseline: the proposer's best-scored reachable grasp; ours: the
// analyzer's stable lift grasp, after a slide when none is reachable), each a grasp, lift,
// table away and 5 s hold in MuJoCo, scored 1/ΔR (0 when the object is not held).
//
// Writes, under DIR:
//   scenes.json        the scenes: placement, boxes, how the blocking went
//   trials.jsonl       one line per finished trial
//   thesis_table.json  one row per object (means, drops, median ΔR, slides, the thesis' numbers)
//   thesis_table.md    the same as a Markdown table
//   index.html         the table and a filmstrip of trial 1 per object and method (film/*.png)
#pragma once

#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "experiments/thesis_table/trial.h"

namespace graspscore {

struct ThesisTableOptions {
  std::string out_dir;                 // DIR (created)
  std::vector<std::string> objects;    // built-ins of the thesis' table (default: all 12, in its order)
  int trials = 5;                      // per object and method [-]
  int threads = 2;                     // worker threads (results do not depend on it) [-]
  TrialSetup setup;                    // gripper, scene, validator, planner, tolerances, seed
  bool render = true;                  // filmstrips and index.html
  std::string command;                 // the command line, for the reports
  std::function<void(const std::string&)> log;  // one line per step (calling thread)
};

// The row of one object from its trials (both methods).
// `rotated_rad` is the validator's rotation threshold (the explanations use it).
nlohmann::json ThesisRowJson(const ClutterScene& scene, const std::vector<TrialResult>& trials, double rotated_rad);

// Runs the experiment; returns the thesis_table.json document. Throws InputError for bad input.
nlohmann::json RunThesisTable(const ThesisTableOptions& options);

}  // namespace graspscore
