// Rollouts and probes spread over the ranks of an MPI run (OpenMPI): `mpirun -n N graspscore
// validate …` (and `probe`).
// Grasp i runs on rank i mod N (each rank with its own threads); rank 0 writes the rollouts
// file, header and every record in the canonical order, the same records as one process
// (wall_ms aside). Outside mpirun everything runs in the one process.
#pragma once

#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "validator/batch.h"
#include "validator/probe.h"

namespace graspscore {

// MPI for the lifetime of a program: initialised only when the program was started by mpirun
// (or mpiexec, srun with PMI): OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK in the environment.
// Finalised when destroyed. One per process, in main.
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  static int Rank();   // 0 outside MPI
  static int Size();   // 1 outside MPI
  // Ends every rank with `code` (MPI_Abort) when running on several, else returns.
  static void AbortAll(int code);
};

// RunBatchToFile over the ranks (the plain one when there is one rank). Rank 0 writes `path`
// (a header when new, then the records in order as they arrive) and calls `also` with each
// record written; the other ranks run their grasps and send their records to rank 0. With
// `resume`, rank 0 reads the records already in the file (trimming a last line cut short by a
// killed run) and every rank skips those. Rank 0 returns the summary of the whole run (rollouts
// written, skipped), the others of what they ran.
BatchSummary RunBatchToFileOnRanks(const Scene& scene, const ValidatorParams& params,
                                   const std::vector<Grasp>& grasps, BatchOptions options,
                                   const std::string& path, bool resume,
                                   const std::function<void(const nlohmann::json&)>& also = {});

// ProbeGrasps over the ranks (the plain one when there is one rank): grasp i is probed on rank
// i mod N; rank 0's sink receives every probe in input order, the other ranks' none.
void ProbeGraspsOnRanks(const Scene& scene, const ValidatorParams& validator, const ProbeParams& params,
                        const std::vector<Grasp>& grasps, int threads, std::uint64_t seed,
                        const std::function<void(const GraspProbe&)>& sink);

}  // namespace graspscore
