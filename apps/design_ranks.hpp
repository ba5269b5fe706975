#pragma once
// The processes that share one `graspmap design` batch (docs/design.md, "Scale-out"). Under
// `mpirun -np N` (graspmap built with MPI) they are MPI's ranks: they take the jobs from a counter
// that MPI shares between them, and rank 0 gathers every rank's results and writes the summary.
// Otherwise (no MPI, or one rank) this process alone, exactly as before.
#include <exception>
#include <functional>
#include <string>

#include "graspmap/design.hpp"

namespace graspmap::cli {

class DesignRanks {
 public:
  DesignRanks();  ///< joins MPI when this process was started by mpirun
  ~DesignRanks();
  DesignRanks(const DesignRanks&) = delete;
  DesignRanks& operator=(const DesignRanks&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }

  /// Runs `step` on every rank, then checks that every rank got through. With one rank an
  /// exception simply propagates. With several, when any rank threw, rank 0 throws
  /// graspmap::Error with its own message or else the first failed rank's ("rank 2: ..."), and the
  /// other ranks return false (their process exits 1 without printing); true when all got through.
  bool together(const std::function<void()>& step);

  /// Runs this process's share of the batch into `result` (run_design with `options`; with
  /// several ranks the jobs come from the shared counter, the progress counts every rank's maps
  /// and warnings are prefixed "rank R: "). On rank 0 `result` holds every rank's results in
  /// design_jobs order, as one process would have them; on the others, their own. Call it on every
  /// rank; a failure on any rank is handled as by together (and returns false).
  bool run(const DesignStudy& study, const std::string& out_dir, DesignRunOptions options, DesignRun& result);

 private:
  /// Every rank says whether it got through (`error`: the exception it caught, null if none).
  bool agree(const std::exception_ptr& error);

  int rank_ = 0, size_ = 1;
  bool joined_ = false;  ///< MPI_Init was called here
};

}  // namespace graspmap::cli
