// Filmstrips of thesis-table trials: the trial replayed (it is deterministic) with its key
// moments kept, then rendered from one camera that frames every moment and the clutter.
#pragma once

#include <string>
#include <vector>

#include "experiments/thesis_table/trial.h"
#include "renders/image.h"
#include "renders/render_context.h"

namespace graspscore {

struct TrialFilm {
  TrialResult result;
  std::vector<std::string> labels;   // one per frame: "start", "grasped", ...
  std::vector<Image> frames;
};

// Replays trial `trial` of a method on a scene and renders its moments.
TrialFilm FilmTrial(RenderContext& context, const ClutterScene& scene, PickMethod method, int trial,
                    const TrialSetup& setup);

}  // namespace graspscore
