// A command on every rank of an MPI job, or alone without one (tstune/parallel/mpi_world.h).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tstune/parallel/job_dispatcher.h"
#include "tstune/sim/simulation_case.h"

namespace tstune::cli {

// What a command's jobs run on, as read from its files on this rank.
struct RankWork {
  std::vector<SimulationCase> cases;
  std::string fingerprint;  // RankFingerprint of what was read
};

// Where the command's simulations run, for the lead (rank 0, or the only process).
struct RankContext {
  const JobDispatcher& dispatcher;
  int threads;  // simulations at once over all ranks
  int ranks;    // 1 without MPI
};

// The build, the case count and a digest of the resolved configs: equal on every rank, or
// the ranks do not run the same jobs.
std::string RankFingerprint(const std::vector<nlohmann::json>& resolved_configs, std::size_t case_count);

// Without MPI: prepare, then lead with `threads` threads (ResolveThreads). Under MPI every
// rank runs prepare; if it failed anywhere, or the fingerprints differ, every rank exits
// with that code and rank 0 prints why; else rank 0 runs lead while the others serve its
// jobs, and all return lead's code on rank 0 (the workers 0). Exceptions from lead
// propagate (the workers are stopped first).
int RunOnRanks(int threads, const std::function<RankWork()>& prepare,
               const std::function<int(const RankContext&)>& lead);

}  // namespace tstune::cli
