// DesignRanks without MPI (graspmap built without it): this process alone runs the whole batch.
#include <cstdlib>
#include <string>

#include "design_ranks.hpp"
#include "graspmap/error.hpp"

namespace graspmap::cli {

DesignRanks::DesignRanks() {
  // Started as one of several ranks: each would run the whole batch and write the summary.
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* n = std::getenv(v); n && std::atoi(n) > 1)
      throw Error(std::string("graspmap design: started by an MPI launcher as one of ") + n +
                  " ranks, but this graspmap was built without MPI (install libopenmpi-dev and "
                  "openmpi-bin, then rebuild; docs/design.md, \"Scale-out\")");
}
DesignRanks::~DesignRanks() = default;

bool DesignRanks::agree(const std::exception_ptr& error) {
  if (error) std::rethrow_exception(error);
  return true;
}

bool DesignRanks::together(const std::function<void()>& step) {
  step();
  return true;
}

bool DesignRanks::run(const DesignStudy& study, const std::string& out_dir, DesignRunOptions options,
                      DesignRun& result) {
  result = run_design(study, out_dir, options);
  return true;
}

}  // namespace graspmap::cli
