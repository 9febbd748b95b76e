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
