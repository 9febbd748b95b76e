#include "tstune/parallel/job_dispatcher.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "tstune/errors.h"

namespace tstune {

ThreadDispatcher::ThreadDispatcher(int threads) : threads_(threads < 1 ? 1 : threads) {
  EnsureThreadsCanStart(threads_);
}

void EnsureThreadsCanStart(int count) {
  // Once per count: a dispatcher made for every batch (the API's default) costs nothing.
  static std::atomic<int> verified{1};
  if (count <= verified.load()) return;
  // Every thread stays until all have started, as OpenMP's pool does: threads that ended
  // would not count against the limits.
  std::mutex mutex;
  std::condition_variable all_started;
  bool release = false;
  std::vector<std::thread> started;
  started.reserve(static_cast<std::size_t>(count - 1));
  const auto hold = [&] {
    std::unique_lock<std::mutex> lock(mutex);
    all_started.wait(lock, [&] { return release; });
  };
  const auto join_all = [&] {
    {
      std::lock_guard<std::mutex> lock(mutex);
      release = true;
    }
    all_started.notify_all();
    for (std::thread& t : started) t.join();
  };
  try {
    for (int k = 1; k < count; ++k) started.emplace_back(hold);
  } catch (const std::system_error& e) {
    const std::size_t running = started.size() + 1;
    join_all();
    throw ResourceError("cannot start " + std::to_string(count) + " threads (" + e.code().message() + ", after " +
                        std::to_string(running) + "): ask for fewer, or raise the process's limits");
  }
  join_all();
  int known = verified.load();
  while (count > known && !verified.compare_exchange_weak(known, count)) {
  }
}

std::vector<Metrics> ThreadDispatcher::Run(const std::vector<SimulationJob>& jobs,
                                           const std::vector<SimulationCase>& cases,
                                           const JobProgress& progress) const {
  const std::vector<JobGroup> groups = GroupJobs(jobs, cases, threads_);  // checks the case indices
  std::vector<Metrics> out(jobs.size());
  long finished = 0;
  const long count = static_cast<long>(groups.size());
#pragma omp parallel for schedule(dynamic) num_threads(threads_)
  for (long g = 0; g < count; ++g) {
    const JobGroup& group = groups[g];
    std::vector<Gains> gains;
    gains.reserve(group.jobs.size());
    for (long j : group.jobs) gains.push_back(jobs[j].gains);
    std::vector<Metrics> metrics = RunCaseGroup(cases[group.case_index], gains);
    for (std::size_t k = 0; k < group.jobs.size(); ++k) out[group.jobs[k]] = std::move(metrics[k]);
    if (progress) {
#pragma omp critical(tstune_job_progress)
      progress(finished += static_cast<long>(group.jobs.size()));
    }
  }
  return out;
}

}  // namespace tstune
