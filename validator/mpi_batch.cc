#include "validator/mpi_batch.h"

#include <mpi.h>

#include <condition_variable>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "analyzer/json_util.h"

namespace graspscore {
namespace {

bool g_mpi = false;
int g_rank = 0, g_size = 1;

bool StartedByMpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (const char* s = std::getenv(v); s != nullptr && *s != '\0') return true;
  return false;
}

// Sends a string to rank 0.
void SendText(const std::string& text) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, 0, MPI_COMM_WORLD);
}

// Receives the next string from `source`.
std::string ReceiveText(int source) {
  MPI_Status status;
  MPI_Probe(source, 0, MPI_COMM_WORLD, &status);
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::string text(static_cast<size_t>(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, source, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return text;
}

// Rank 0's RecordKeys of the file, on every rank.
std::set<std::string> SharedDoneKeys(const std::string& path, bool resume, const nlohmann::json& header) {
  std::string joined;
  if (g_rank == 0 && resume && std::filesystem::exists(path))
    for (const std::string& k : ResumeKeys(path, header)) joined += k + '\n';
  long long n = static_cast<long long>(joined.size());
  MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  joined.resize(static_cast<size_t>(n));
  MPI_Bcast(joined.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
  std::set<std::string> keys;
  std::istringstream in(joined);
  for (std::string k; std::getline(in, k);) keys.insert(k);
  return keys;
}

// The items of this rank: i ≡ rank (mod size), in order.
template <typename T>
std::vector<T> Mine(const std::vector<T>& all) {
  std::vector<T> mine;
  for (size_t i = static_cast<size_t>(g_rank); i < all.size(); i += static_cast<size_t>(g_size)) mine.push_back(all[i]);
  return mine;
}

// Every rank runs its share of n items with run_mine(emit), which emits one text per item in
// order; rank 0 runs its share on a thread and calls take(text) on the calling thread for every
// item in index order, receiving the others' from their ranks.
using Emit = std::function<void(std::string)>;
void RunOnRanks(size_t n, const std::function<void(const Emit&)>& run_mine, const std::function<void(const std::string&)>& take) {
  if (g_rank != 0) {
    run_mine([](std::string s) { SendText(s); });
    return;
  }
  std::vector<std::string> local;
  std::mutex mutex;
  std::condition_variable cv;
  std::exception_ptr error;
  bool finished = false;
  std::thread worker([&] {
    try {
      run_mine([&](std::string s) {
        std::lock_guard<std::mutex> lock(mutex);
        local.push_back(std::move(s));
        cv.notify_all();
      });
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex);
    finished = true;
    cv.notify_all();
  });
  try {
    for (size_t i = 0; i < n; ++i) {
      const int owner = static_cast<int>(i % static_cast<size_t>(g_size));
      if (owner != 0) {
        take(ReceiveText(owner));
        continue;
      }
      std::string text;
      {
        std::unique_lock<std::mutex> lock(mutex);
        const size_t k = i / static_cast<size_t>(g_size);
        cv.wait(lock, [&] { return local.size() > k || finished; });
        if (local.size() <= k) break;  // the worker failed
        text = local[k];
      }
      take(text);
    }
  } catch (...) {
    worker.join();
    throw;
  }
  worker.join();
  if (error) std::rethrow_exception(error);
}

// Runs `grasps` with RunBatch and emits each grasp's records (JSON lines, joined) in order.
BatchSummary RunMine(const Scene& scene, const ValidatorParams& params, const std::vector<Grasp>& grasps,
                     BatchOptions options, const Emit& emit) {
  const RecordContext context{scene.object.name, PadModelName(scene.options.pad.model), options.seed};
  std::string lines;
  options.progress = [&](const BatchProgress&) { emit(std::exchange(lines, std::string())); };
  return RunBatch(scene, params, grasps, options,
                  [&](const RolloutResult& r) { lines += RolloutToJson(r, context).dump() + '\n'; });
}

}  // namespace

MpiSession::MpiSession(int* argc, char*** argv) {
  if (!StartedByMpirun()) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  g_mpi = true;
}

MpiSession::~MpiSession() {
  if (g_mpi) MPI_Finalize();
  g_mpi = false;
}

int MpiSession::Rank() { return g_rank; }
int MpiSession::Size() { return g_size; }

void MpiSession::AbortAll(int code) {
  if (g_mpi && g_size > 1) MPI_Abort(MPI_COMM_WORLD, code);
}

BatchSummary RunBatchToFileOnRanks(const Scene& scene, const ValidatorParams& params,
                                   const std::vector<Grasp>& grasps, BatchOptions options,
                                   const std::string& path, bool resume,
                                   const std::function<void(const nlohmann::json&)>& also) {
  if (g_size == 1) {
    const RecordContext context{scene.object.name, PadModelName(scene.options.pad.model), options.seed};
    return RunBatchToFile(scene, params, grasps, options, path, resume, [&](const RolloutResult& r) {
      if (also) also(RolloutToJson(r, context));
    });
  }
  const nlohmann::json header = RolloutsHeader(scene, params, options.seed);
  options.skip = SharedDoneKeys(path, resume, header);
  options.progress = nullptr;
  BatchSummary summary;
  const auto run_mine = [&](const Emit& emit) { summary = RunMine(scene, params, Mine(grasps), options, emit); };
  if (g_rank != 0) {
    RunOnRanks(grasps.size(), run_mine, {});
    return summary;
  }
  const bool append = resume && std::filesystem::exists(path);
  JsonLinesWriter writer(path, append);
  if (!append || std::filesystem::file_size(path) == 0) writer.Write(header);
  std::int64_t written = 0;
  RunOnRanks(grasps.size(), run_mine, [&](const std::string& lines) {
    std::istringstream in(lines);
    for (std::string line; std::getline(in, line);) {
      const nlohmann::json j = nlohmann::json::parse(line);
      writer.Write(j);
      ++written;
      if (also) also(j);
    }
  });
  // Rank 0 reports for all: every test of every grasp was either written now or skipped.
  summary.skipped = static_cast<std::int64_t>(grasps.size() * options.tests.size()) - written;
  summary.rollouts = written;
  return summary;
}

void ProbeGraspsOnRanks(const Scene& scene, const ValidatorParams& validator, const ProbeParams& params,
                        const std::vector<Grasp>& grasps, int threads, std::uint64_t seed,
                        const std::function<void(const GraspProbe&)>& sink) {
  if (g_size == 1) return ProbeGrasps(scene, validator, params, grasps, threads, seed, {}, sink);
  RunOnRanks(
      grasps.size(),
      [&](const Emit& emit) {
        ProbeGrasps(scene, validator, params, Mine(grasps), threads, seed, {},
                    [&](const GraspProbe& p) { emit(GraspProbeToJson(p).dump()); });
      },
      [&](const std::string& text) { sink(GraspProbeFromJson(nlohmann::json::parse(text), "rank message")); });
}

}  // namespace graspscore
