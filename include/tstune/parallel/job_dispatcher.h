// Where a batch of simulations runs. A job is one case (tstune/sim/simulation_case.h)
// with one gain set; a batch is every job the optimizer needs before it can go on (a
// population, a Jacobian's probes). A dispatcher returns each job's Metrics in the order
// given, whichever thread or MPI rank ran it, so results never depend on where they ran.
#pragma once

#include <functional>
#include <vector>

#include "tstune/control/gains.h"
#include "tstune/sim/metrics.h"
#include "tstune/sim/simulation_case.h"

namespace tstune {

struct SimulationJob {
  int case_index = 0;  // into the cases the batch is run with
  Gains gains;
};

// Jobs of one case that run together (RunCaseGroup), by their indices in the batch.
struct JobGroup {
  int case_index = 0;
  std::vector<long> jobs;
};

// A batch's jobs in groups, for `workers` simulation threads: each case's jobs in order,
// in groups of at most GroupCapacity(case) of them, evenly sized, and small enough that
// every worker has a group where the batch allows. Where a job runs never changes its
// result (RunCaseGroup), so the grouping is free to follow the workers.
std::vector<JobGroup> GroupJobs(const std::vector<SimulationJob>& jobs, const std::vector<SimulationCase>& cases,
                                int workers);

// Called as jobs finish with the number finished so far (from one thread at a time).
using JobProgress = std::function<void(long finished)>;

class JobDispatcher {
 public:
  virtual ~JobDispatcher() = default;
  // The metrics of every job, in order. Every process that runs jobs holds the same
  // cases (checked when an MPI run starts).
  virtual std::vector<Metrics> Run(const std::vector<SimulationJob>& jobs, const std::vector<SimulationCase>& cases,
                                   const JobProgress& progress = nullptr) const = 0;
};

// In this process: the jobs spread over `threads` threads (OpenMP, dynamic schedule: a
// run that diverges ends early, scenarios differ in length).
// Starts and joins count - 1 threads (the caller is one); throws ResourceError, naming the
// count and the system's reason, when the machine cannot run them.
void EnsureThreadsCanStart(int count);

class ThreadDispatcher final : public JobDispatcher {
 public:
  // Starts (and stops) that many threads once, so that a machine that cannot run them
  // says so here, as a ResourceError, not inside OpenMP (which would end the process).
  explicit ThreadDispatcher(int threads);
  std::vector<Metrics> Run(const std::vector<SimulationJob>& jobs, const std::vector<SimulationCase>& cases,
                           const JobProgress& progress = nullptr) const override;

 private:
  int threads_;
};

}  // namespace tstune
