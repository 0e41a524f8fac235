// Speed of the MuJoCo validator on the built-in hammer: rollouts per second per core for each
// test, steps per test, the validator's step rate against a bare mj_step loop on the same
// model, the 2-thread speed-up of the batch runner and the CPU time to validate one grasp fully
// (lift + hold + 8 slides). Prints a Markdown table (validator/README.md, "Benchmarks").
//
// Usage: bench_validator [grasps (default 16)] [repeats (default 2)]
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <thread>

#include "analyzer/object_io.h"
#include "analyzer/proposer.h"
#include "mjcf/scene.h"
#include "validator/batch.h"

namespace graspscore {
namespace {

double CpuSeconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
double ThreadCpu() { return CpuSeconds(CLOCK_THREAD_CPUTIME_ID); }
double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct TestStats {
  int rollouts = 0;
  double cpu_s = 0;        // approach + close + settle + test, per rollout summed
  double test_steps = 0;   // summed
  double pre_steps = 0;    // summed
};

// The validator's step rate against a bare mj_step loop on one grasp.
struct StepRate {
  std::string grasp_id;
  double validator = 0, bare = 0;  // [steps/s]
};

// CPU times of repeated runs: summed, at most, and how many.
struct CpuTally {
  double total_s = 0, worst_s = 0;
  int count = 0;

  void Add(double s) {
    total_s += s;
    worst_s = std::max(worst_s, s);
    ++count;
  }
};

// Full validations of one grasp (lift + hold + 8 slides from one approach).
struct FullValidation {
  CpuTally cpu;
  long steps = 0;  // summed
};

// The critical loads of one grasp from one approach.
struct CriticalCost {
  CpuTally weight_couples;  // weight + six couples, approach included
  double friction_s = 0;    // the 8 friction ramps, summed
};

// A lift or hold test.
TestSpec Single(TestKind kind) { return {kind, -1, 0, 0, std::nullopt}; }

// The hammer's proposed grasps, where it came to rest (as the pipeline does).
std::vector<Grasp> ProposeOnHammer(ObjectModel hammer, const Scene& scene,
                                   const ValidatorParams& params, int n_grasps) {
  hammer.X_WO = scene.X_WO_settled;
  ProposerParams pp;
  pp.count = n_grasps;
  pp.approach = params.Approach();
  return ProposalGrasps(ProposeGrasps(hammer, scene.gripper, pp));
}

// The grasps that the runner finds feasible.
std::vector<Grasp> Feasible(RolloutRunner& runner, const std::vector<Grasp>& grasps) {
  std::vector<Grasp> feasible;
  for (const Grasp& g : grasps)
    if (runner.Prepare(g, 0).feasible) feasible.push_back(g);
  return feasible;
}

// 1. Rollouts per second per core, one test kind at a time (lift, hold, slide); each rollout
//    pays its own approach, close and settle.
std::array<TestStats, 3> MeasureRollouts(RolloutRunner& runner,
                                         const std::vector<Grasp>& feasible, int repeats) {
  const TestSpec lift = Single(TestKind::kLift), hold = Single(TestKind::kHold);
  const std::vector<TestSpec> slides = MakeTests(false, false, true, 8);
  std::array<TestStats, 3> stats;
  for (int rep = 0; rep < repeats; ++rep) {
    for (size_t i = 0; i < feasible.size(); ++i) {
      for (int t = 0; t < 3; ++t) {
        const TestSpec& spec_t = t == 0 ? lift : t == 1 ? hold : slides[i % slides.size()];
        const double c0 = ThreadCpu();
        const PreparedGrasp p = runner.Prepare(feasible[i], 0);
        const RolloutResult r = runner.Run(p, spec_t);
        stats[t].cpu_s += ThreadCpu() - c0;
        stats[t].rollouts += 1;
        stats[t].test_steps += r.steps;
        stats[t].pre_steps += r.pre_steps;
        benchmark::DoNotOptimize(r.rotation_rad);
      }
    }
  }
  return stats;
}

void PrintRollouts(const std::array<TestStats, 3>& stats) {
  std::printf("| test | rollouts/s per core | CPU ms per rollout | "
              "steps per rollout (approach+close+settle / test) |\n");
  std::printf("|---|---|---|---|\n");
  const char* names[3] = {"lift", "hold", "slide"};
  for (int t = 0; t < 3; ++t) {
    const TestStats& s = stats[t];
    std::printf("| %s | %.1f | %.1f | %.0f / %.0f |\n", names[t], s.rollouts / s.cpu_s,
                1e3 * s.cpu_s / s.rollouts, s.pre_steps / s.rollouts, s.test_steps / s.rollouts);
  }
}

// 2. The validator's step rate against a bare mj_step loop from the same grasped state: a full
//    5 s hold (no early stop) on the first grasp whose hold is stable (none without one).
std::optional<StepRate> MeasureStepRate(const Scene& scene, const ValidatorParams& params,
                                        const std::vector<Grasp>& feasible, int repeats) {
  const TestSpec hold = Single(TestKind::kHold);
  ValidatorParams full = params;
  full.stop_when_decided = false;
  RolloutRunner full_runner(scene, full);
  const auto steady = std::find_if(feasible.begin(), feasible.end(), [&](const Grasp& g) {
    const PreparedGrasp p = full_runner.Prepare(g, 0);
    return full_runner.Run(p, hold).outcome == Outcome::kStable;
  });
  if (steady == feasible.end()) return std::nullopt;
  const mjModel* m = scene.model.get();
  DataPtr bare = MakeData(m);
  const PreparedGrasp p = full_runner.Prepare(*steady, 0);
  double validator_cpu = 0, bare_cpu = 0;
  long validator_steps = 0, bare_steps = 0;
  for (int rep = 0; rep < 4 * repeats; ++rep) {
    double c0 = ThreadCpu();
    const RolloutResult r = full_runner.Run(p, hold);
    validator_cpu += ThreadCpu() - c0;
    validator_steps += r.steps;
    // The same start state and table move, then nothing but mj_step.
    full_runner.Prepare(*steady, 0);
    mj_copyData(bare.get(), m, full_runner.data());
    bare->mocap_pos[3 * scene.ids.table_mocap + 2] -= params.table_away_m;
    c0 = ThreadCpu();
    for (int i = 0; i < r.steps; ++i) mj_step(m, bare.get());
    bare_cpu += ThreadCpu() - c0;
    bare_steps += r.steps;
  }
  return StepRate{steady->id, static_cast<double>(validator_steps) / validator_cpu,
                  static_cast<double>(bare_steps) / bare_cpu};
}

void PrintStepRate(const StepRate& s) {
  const double v = s.validator, b = s.bare;
  std::printf("\nstep rate on a held hammer (5 s hold, grasp %s): validator %.0f steps/s, "
              "bare mj_step %.0f steps/s, ratio %.3f (overhead %.1f %%)\n",
              s.grasp_id.c_str(), v, b, v / b, 100.0 * (b / v - 1.0));
}

// 3. CPU time to validate one grasp fully: the tests `all` from one approach.
FullValidation MeasureFullValidation(RolloutRunner& runner, const std::vector<Grasp>& feasible,
                                     const std::vector<TestSpec>& all, int repeats) {
  FullValidation f;
  for (int rep = 0; rep < repeats; ++rep) {
    for (const Grasp& g : feasible) {
      const double c0 = ThreadCpu();
      const PreparedGrasp p = runner.Prepare(g, 0);
      f.steps += p.pre_steps;
      for (const TestSpec& t : all) f.steps += runner.Run(p, t).steps;
      f.cpu.Add(ThreadCpu() - c0);
    }
  }
  return f;
}

void PrintFullValidation(const FullValidation& f) {
  const int n = f.cpu.count;
  std::printf("\nfull validation of one grasp (lift + hold + 8 slides): %.3f s CPU on average, "
              "%.3f s at most, %.0f steps on average (%d grasp validations)\n",
              f.cpu.total_s / n, f.cpu.worst_s, static_cast<double>(f.steps) / n, n);
}

// 4. The critical loads of one grasp from one approach: (i) the weight ramp and (ii) the six
//    couples (target ≤ 2.5 s CPU), and (iii) the 8 friction ramps.
CriticalCost MeasureCritical(RolloutRunner& runner, const std::vector<Grasp>& feasible,
                             int repeats) {
  std::vector<TestSpec> weight_couples, frictions;
  for (const TestSpec& t : MakeTests(TestSelection{false, false, false, true, false, 8}))
    (t.critical->load == CriticalLoadKind::kFriction ? frictions : weight_couples).push_back(t);
  CriticalCost cost;
  for (int rep = 0; rep < repeats; ++rep)
    for (const Grasp& g : feasible) {
      double c0 = ThreadCpu();
      const PreparedGrasp p = runner.Prepare(g, 0);
      for (const TestSpec& t : weight_couples) benchmark::DoNotOptimize(runner.Run(p, t).steps);
      cost.weight_couples.Add(ThreadCpu() - c0);
      c0 = ThreadCpu();
      for (const TestSpec& t : frictions) benchmark::DoNotOptimize(runner.Run(p, t).steps);
      cost.friction_s += ThreadCpu() - c0;
    }
  return cost;
}

void PrintCritical(const CriticalCost& c) {
  const CpuTally& wc = c.weight_couples;
  const int m = wc.count;
  std::printf("\ncritical loads of one grasp: weight + 6 couples %.3f s CPU on average "
              "(%.3f s at most; target <= 2.5 s), 8 friction ramps %.3f s (%d grasps)\n",
              wc.total_s / m, wc.worst_s, c.friction_s / m, m);
}

// 5. The batch runner on 1 and 2 threads: wall time [s] of `repeats` batches (same records).
std::array<double, 2> MeasureBatch(const Scene& scene, const ValidatorParams& params,
                                   const std::vector<Grasp>& grasps,
                                   const std::vector<TestSpec>& all, int repeats) {
  BatchOptions options;
  options.tests = all;
  std::array<double, 2> wall{0, 0};
  for (int threads = 1; threads <= 2; ++threads) {
    options.threads = threads;
    const double w0 = WallSeconds();
    for (int rep = 0; rep < repeats; ++rep)
      RunBatch(scene, params, grasps, options,
               [](const RolloutResult& r) { benchmark::DoNotOptimize(r.steps); });
    wall[threads - 1] = WallSeconds() - w0;
  }
  return wall;
}

void PrintBatch(size_t n_grasps, const std::array<double, 2>& wall, int repeats) {
  std::printf("\nbatch of %zu grasps x 10 tests: 1 thread %.2f s, 2 threads %.2f s wall, "
              "speed-up %.2fx\n",
              n_grasps, wall[0] / repeats, wall[1] / repeats, wall[0] / wall[1]);
}

}  // namespace
}  // namespace graspscore

int main(int argc, char** argv) {
  using namespace graspscore;
  const int n_grasps = argc > 1 ? std::atoi(argv[1]) : 16;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 2;
  InstallMujocoHandlers();

  const ObjectModel hammer = LoadObject("hammer", std::nullopt);
  const Scene scene = BuildScene(hammer, DefaultGripperSpec(), SceneOptions{});
  const ValidatorParams params;
  const std::vector<Grasp> grasps = ProposeOnHammer(hammer, scene, params, n_grasps);
  std::printf("hammer (%.2f kg), %zu proposed grasps, pad model %s, time step %.4f s, "
              "%u hardware threads\n\n",
              hammer.props_O.mass_kg, grasps.size(), PadModelName(scene.options.pad.model),
              scene.model->opt.timestep, std::thread::hardware_concurrency());

  RolloutRunner runner(scene, params);  // infeasible grasps are left out of sections 1, 3 and 4
  const std::vector<Grasp> feasible = Feasible(runner, grasps);
  PrintRollouts(MeasureRollouts(runner, feasible, repeats));
  if (const std::optional<StepRate> rate = MeasureStepRate(scene, params, feasible, repeats))
    PrintStepRate(*rate);
  const std::vector<TestSpec> all = MakeTests(true, true, true, 8);
  PrintFullValidation(MeasureFullValidation(runner, feasible, all, repeats));
  PrintCritical(MeasureCritical(runner, feasible, repeats));
  PrintBatch(grasps.size(), MeasureBatch(scene, params, grasps, all, repeats), repeats);
  return 0;
}
