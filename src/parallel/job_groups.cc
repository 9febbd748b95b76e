#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>

#include "tstune/parallel/job_dispatcher.h"

namespace tstune {

std::vector<JobGroup> GroupJobs(const std::vector<SimulationJob>& jobs, const std::vector<SimulationCase>& cases,
                                int workers) {
  std::vector<int> order;                    // cases, by their first job
  std::map<int, std::vector<long>> of_case;  // the jobs of each case, in order
  std::map<int, long> capacity;              // GroupCapacity of each case
  long grouped = 0;                          // jobs of cases whose groups hold more than one
  for (long j = 0; j < static_cast<long>(jobs.size()); ++j) {
    const int c = jobs[j].case_index;
    if (c < 0 || c >= static_cast<int>(cases.size())) {
      throw std::out_of_range("GroupJobs: a job names case " + std::to_string(c) + " of " +
                              std::to_string(cases.size()));
    }
    std::vector<long>& list = of_case[c];
    if (list.empty()) order.push_back(c);
    list.push_back(j);
  }
  for (int c : order) {
    capacity[c] = GroupCapacity(cases[c]);
    if (capacity[c] > 1) grouped += static_cast<long>(of_case[c].size());
  }
  // Lanes per group for every worker to have one: the batch's grouped jobs shared out.
  const long share = std::max(1L, (grouped + std::max(1, workers) - 1) / std::max(1, workers));
  std::vector<JobGroup> groups;
  for (int c : order) {
    const std::vector<long>& list = of_case[c];
    const long n = static_cast<long>(list.size());
    const long size = std::min(capacity[c], share);
    const long count = (n + size - 1) / size;
    for (long g = 0, at = 0; g < count; ++g) {
      const long end = at + (n - at) / (count - g);  // evenly: the rest shared by the groups left
      groups.push_back({c, std::vector<long>(list.begin() + at, list.begin() + end)});
      at = end;
    }
  }
  return groups;
}

}  // namespace tstune
