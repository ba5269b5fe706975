// DesignRanks with MPI (built when CMake finds MPI; docs/design.md, "Scale-out"). The jobs are
// handed out by a counter in rank 0's memory that every rank increments with MPI_Fetch_and_op
// (MPI-3 one-sided atomics): a rank takes the next job as soon as it is free, so objects of very
// different costs spread over the ranks. A second counter counts the maps done, for the progress.
// The results travel to rank 0 with MPI_Gatherv. MPI runs at MPI_THREAD_SERIALIZED: the map
// builder's threads never call MPI; rank 0 has one helper thread that drives MPI's progress while
// its main thread computes a map, the two calling MPI one at a time.
#include <mpi.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "design_ranks.hpp"
#include "graspmap/error.hpp"
#include "graspmap/file_hash.hpp"

namespace graspmap::cli {

namespace {

/// Started by mpirun (or another MPI launcher): OpenMPI, MPICH/Hydra and PMIx set these.
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

void check(int code, const char* call) {
  if (code != MPI_SUCCESS) throw Error(std::string("MPI: ") + call + " failed");
}

/// Two counters in rank 0's memory: [0] the next job to hand out, [1] the jobs done.
class SharedCounters {
 public:
  SharedCounters() {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    const MPI_Aint bytes = rank == 0 ? MPI_Aint(2 * sizeof(std::int64_t)) : 0;
    check(MPI_Win_allocate(bytes, sizeof(std::int64_t), MPI_INFO_NULL, MPI_COMM_WORLD, &base_, &window_),
          "MPI_Win_allocate");
    if (rank == 0) {  // local stores inside an exclusive epoch of this window
      MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, window_);
      base_[0] = base_[1] = 0;
      MPI_Win_unlock(0, window_);
    }
    MPI_Barrier(MPI_COMM_WORLD);
    MPI_Win_lock_all(MPI_MODE_NOCHECK, window_);
    int level = 0;
    MPI_Query_thread(&level);
    if (rank == 0 && level >= MPI_THREAD_SERIALIZED) progress_ = std::thread([this] { drive_progress(); });
  }
  ~SharedCounters() {  // collective: every rank gets here, also after a failure
    {
      const std::lock_guard<std::mutex> lock(mpi_);
      stop_ = true;
    }
    wake_.notify_all();
    if (progress_.joinable()) progress_.join();
    MPI_Win_unlock_all(window_);
    MPI_Win_free(&window_);
  }
  SharedCounters(const SharedCounters&) = delete;
  SharedCounters& operator=(const SharedCounters&) = delete;

  /// Adds `amount` to counter `which` and returns its value before.
  std::int64_t fetch_add(int which, std::int64_t amount = 1) {
    const std::lock_guard<std::mutex> lock(mpi_);
    std::int64_t before = 0;
    check(MPI_Fetch_and_op(&amount, &before, MPI_INT64_T, 0, which, MPI_SUM, window_), "MPI_Fetch_and_op");
    check(MPI_Win_flush(0, window_), "MPI_Win_flush");
    return before;
  }

 private:
  /// Rank 0, while it computes a map: where the window's one-sided operations need the target's
  /// help (OpenMPI's osc pt2pt, across hosts over TCP), the other ranks' increments wait until
  /// the target calls MPI; a call every 2 ms answers them within milliseconds rather than at the
  /// end of rank 0's map. (Shared memory and RDMA networks need no help; this costs nothing there.)
  void drive_progress() {
    std::unique_lock<std::mutex> lock(mpi_);
    while (!stop_) {
      int flag = 0;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
      wake_.wait_for(lock, std::chrono::milliseconds(2));
    }
  }

  std::int64_t* base_ = nullptr;
  MPI_Win window_ = MPI_WIN_NULL;
  std::mutex mpi_;  ///< one MPI call at a time (MPI_THREAD_SERIALIZED)
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread progress_;
};

// One job's result as bytes, for the trip to rank 0 (the ranks run one binary, so MapMetrics,
// plain numbers, travels as it lies in memory).
static_assert(std::is_trivially_copyable_v<MapMetrics>, "MapMetrics is sent to rank 0 as raw bytes");

template <class T>
void put(std::vector<char>& out, const T& v) {
  const auto* p = reinterpret_cast<const char*>(&v);
  out.insert(out.end(), p, p + sizeof(T));
}

template <class T>
T take(const std::vector<char>& in, std::size_t& at) {
  if (at + sizeof(T) > in.size()) throw Error("MPI: a rank's results are truncated");
  T v;
  std::memcpy(&v, in.data() + at, sizeof(T));
  at += sizeof(T);
  return v;
}

std::vector<char> encode(const std::vector<DesignJobResult>& results,
                         const std::map<std::pair<std::size_t, std::size_t>, std::uint64_t>& index) {
  std::vector<char> out;
  for (const DesignJobResult& r : results) {
    put(out, index.at({r.job.design, r.job.object}));
    put(out, std::int32_t(r.status));
    put(out, r.seconds);
    put(out, r.metrics);
    put(out, std::uint64_t(r.error.size()));
    out.insert(out.end(), r.error.begin(), r.error.end());
  }
  return out;
}

/// Every rank's results in design_jobs order (each job exactly once) with the counts.
DesignRun decode(const std::vector<char>& in, const std::vector<DesignJob>& jobs) {
  std::vector<std::optional<DesignJobResult>> slots(jobs.size());
  std::size_t at = 0;
  while (at < in.size()) {
    const auto i = take<std::uint64_t>(in, at);
    if (i >= jobs.size() || slots[i])
      throw Error("MPI: job " + std::to_string(i) + " came back twice or unknown");
    DesignJobResult r;
    r.job = jobs[i];
    r.status = DesignJobResult::Status(take<std::int32_t>(in, at));
    r.seconds = take<double>(in, at);
    r.metrics = take<MapMetrics>(in, at);
    const auto n = take<std::uint64_t>(in, at);
    if (at + n > in.size()) throw Error("MPI: a rank's results are truncated");
    r.error.assign(in.data() + at, n);
    at += n;
    slots[i] = std::move(r);
  }
  DesignRun run;
  for (std::size_t i = 0; i < slots.size(); ++i) {
    if (!slots[i]) throw Error("MPI: no rank ran job " + std::to_string(i));
    run.computed += slots[i]->status == DesignJobResult::Status::Computed;
    run.reused += slots[i]->status == DesignJobResult::Status::Reused;
    run.failed += slots[i]->status == DesignJobResult::Status::Failed;
    run.jobs.push_back(std::move(*slots[i]));
  }
  return run;
}

/// Rank 0 receives every rank's bytes, in rank order, and how many came from each rank.
std::pair<std::vector<char>, std::vector<int>> gather_bytes(const std::vector<char>& mine, int rank,
                                                            int size) {
  const int count = int(mine.size());
  std::vector<int> counts(rank == 0 ? std::size_t(size) : 0), offsets(counts.size());
  check(MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
  std::int64_t total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    offsets[r] = int(total);
    total += counts[r];
  }
  std::vector<char> all(static_cast<std::size_t>(total));
  check(MPI_Gatherv(mine.data(), count, MPI_CHAR, all.data(), counts.data(), offsets.data(), MPI_CHAR, 0,
                    MPI_COMM_WORLD),
        "MPI_Gatherv");
  return {std::move(all), std::move(counts)};
}

}  // namespace

DesignRanks::DesignRanks() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised && !launched_by_mpi()) return;  // a plain run: no MPI at all
  if (!initialised) {
    int provided = 0;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided), "MPI_Init_thread");
    joined_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

DesignRanks::~DesignRanks() {
  if (joined_) MPI_Finalize();
}

bool DesignRanks::agree(const std::exception_ptr& error) {
  std::string message;
  if (error) try {
      std::rethrow_exception(error);
    } catch (const std::exception& e) {
      message = e.what();
    }
  const int ok = error ? 0 : 1;
  int all_ok = 0;
  check(MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD), "MPI_Allreduce");
  if (all_ok) return true;
  const auto [all, lengths] = gather_bytes(std::vector<char>(message.begin(), message.end()), rank_, size_);
  if (!root()) return false;
  if (error) std::rethrow_exception(error);
  std::size_t at = 0;
  for (std::size_t r = 0; r < lengths.size(); ++r) {
    const auto n = std::size_t(lengths[r]);
    if (n > 0) throw Error("rank " + std::to_string(r) + ": " + std::string(all.data() + at, n));
    at += n;
  }
  throw Error("MPI: a rank failed without a message");
}

bool DesignRanks::together(const std::function<void()>& step) {
  if (size_ == 1) {
    step();
    return true;
  }
  std::exception_ptr error;
  try {
    step();
  } catch (...) {
    error = std::current_exception();
  }
  return agree(error);
}

bool DesignRanks::run(const DesignStudy& study, const std::string& out_dir, DesignRunOptions options,
                      DesignRun& result) {
  if (size_ == 1) {
    result = run_design(study, out_dir, options);
    return true;
  }
  const std::vector<DesignJob> jobs = design_jobs(study);
  std::map<std::pair<std::size_t, std::size_t>, std::uint64_t> index;
  std::string keys;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    index[{jobs[i].design, jobs[i].object}] = i;
    keys += jobs[i].key;
  }
  // Every rank must see the same jobs: the same design file and objects (on a cluster, the same
  // files at the same paths).
  if (!together([&] {
        const std::uint64_t mine = fnv1a64(keys);
        const std::uint64_t both[2] = {mine, ~mine};
        std::uint64_t largest[2] = {0, 0};
        check(MPI_Allreduce(both, largest, 2, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce");
        if (largest[0] != both[0] || largest[1] != both[1])
          throw Error(study.source +
                      ": the ranks see different jobs (the design file or its objects differ "
                      "between hosts? they must be the same files at the same paths)");
      }))
    return false;

  std::vector<char> mine;
  std::exception_ptr error;
  const ProgressFn progress = std::move(options.progress);
  {
    SharedCounters counters;
    try {
      options.next_job = [&]() -> std::optional<std::size_t> {
        const auto i = std::size_t(counters.fetch_add(0));
        if (i >= jobs.size()) return std::nullopt;
        return i;
      };
      options.progress = [&, progress](ProgressStage stage, std::int64_t done, std::int64_t total) {
        const std::int64_t all_done = done == 0 ? 0 : counters.fetch_add(1) + 1;  // one call per map done
        return !progress || !root() || progress(stage, all_done, total);
      };
      const WarningFn warning = std::move(options.warning);
      options.warning = [&, warning](const std::string& w) {
        if (warning) warning("rank " + std::to_string(rank_) + ": " + w);
      };
      mine = encode(run_design(study, out_dir, options).jobs, index);
    } catch (...) {
      error = std::current_exception();
      try {  // the other ranks take no further job
        counters.fetch_add(0, std::int64_t(jobs.size()));
      } catch (const Error&) {
      }
    }
  }  // every rank frees the counters, also one that failed
  if (!agree(error)) return false;
  result = DesignRun{};
  const std::vector<char> all = gather_bytes(mine, rank_, size_).first;
  if (!root()) return true;
  result = decode(all, jobs);
  const auto total = std::int64_t(jobs.size());  // the bar's last line: every rank's maps are done
  if (progress) progress(ProgressStage::Batch, total, total);
  return true;
}

}  // namespace graspmap::cli
