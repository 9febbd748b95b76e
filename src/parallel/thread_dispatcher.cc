#include "tstune/parallel/job_dispatcher.h"

#include <stdexcept>
#include <string>

namespace tstune {

std::vector<Metrics> ThreadDispatcher::Run(const std::vector<SimulationJob>& jobs,
                                           const std::vector<SimulationCase>& cases,
                                           const JobProgress& progress) const {
  for (const SimulationJob& job : jobs) {
    if (job.case_index < 0 || job.case_index >= static_cast<int>(cases.size())) {
      throw std::out_of_range("ThreadDispatcher: a job names case " + std::to_string(job.case_index) + " of " +
                              std::to_string(cases.size()));
    }
  }
  std::vector<Metrics> out(jobs.size());
  long finished = 0;
  const long count = static_cast<long>(jobs.size());
#pragma omp parallel for schedule(dynamic) num_threads(threads_)
  for (long j = 0; j < count; ++j) {
    out[j] = RunCase(cases[jobs[j].case_index], jobs[j].gains);
    if (progress) {
#pragma omp critical(tstune_job_progress)
      progress(++finished);
    }
  }
  return out;
}

}  // namespace tstune
