#include "cli/ranks.h"

#include <cmath>
#include <cstdlib>
#include <memory>
#include <numeric>
#include <string>

#include "cli/build_info.h"
#include "cli/cli_common.h"
#include "tstune/io/file_digest.h"
#include "tstune/parallel/mpi_world.h"
#include "tstune/sim/simulation_engine.h"

namespace tstune::cli {
namespace {

// TSTUNE_MPI_DEADLINE: how long a worker holding jobs may send nothing [s]
// (MpiDispatcher); unset or empty: scaled from the jobs' own times.
double SilenceDeadline() {
  const char* text = std::getenv("TSTUNE_MPI_DEADLINE");
  if (!text || !*text) return 0.0;
  char* end = nullptr;
  const double seconds = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(seconds) || seconds <= 0.0) {
    throw ConfigError(std::string("TSTUNE_MPI_DEADLINE = ") + text + ": must be a number of seconds > 0");
  }
  return seconds;
}

}  // namespace

std::string RankFingerprint(const std::vector<nlohmann::json>& resolved_configs, std::size_t case_count) {
  std::string configs;
  for (const nlohmann::json& c : resolved_configs) configs += c.dump() + "\n";
  return std::string("tstune ") + TSTUNE_VERSION + " build " + BuildRevision() + ", arithmetic " + ArithmeticClass() +
         ", " + std::to_string(case_count) + " cases, config digest " + DigestOf(configs);
}

int RunOnRanks(int threads, const std::function<RankWork()>& prepare,
               const std::function<int(const RankContext&)>& lead) {
  const int resolved = ResolveThreads(threads);
  const MpiWorld* world = CurrentWorld();
  if (!world) {
    prepare();
    const ThreadDispatcher dispatcher(resolved);
    return lead({dispatcher, resolved, 1});
  }
  RankWork work;
  double deadline = 0.0;
  MpiWorld::Setup mine;
  mine.threads = resolved;
  mine.exit_code = ExitCodeOf(
      [&] {
        deadline = SilenceDeadline();
        // This rank's simulation threads and the one that talks MPI, tried before any is
        // needed: a rank that cannot start them stops every rank, exit 5 (ResourceError).
        EnsureThreadsCanStart(resolved + 1);
        work = prepare();
        return kExitOk;
      },
      &mine.error);
  if (mine.exit_code == kExitOk) mine.fingerprint = work.fingerprint;
  const MpiWorld::Agreement agreement = world->Agree(mine);
  if (agreement.exit_code != kExitOk) {
    // Rank 0's own error first; else the first other rank's, or the disagreement.
    if (world->is_lead())
      PrintError(mine.exit_code != kExitOk ? mine.exit_code : agreement.exit_code,
                 mine.exit_code != kExitOk ? mine.error : agreement.message);
    return agreement.exit_code;
  }
  if (!world->is_lead()) {
    ServeJobs(*world, work.cases, resolved);
    return kExitOk;
  }
  const MpiDispatcher dispatcher(*world, resolved, agreement.threads, static_cast<int>(work.cases.size()), deadline);
  const int total = std::accumulate(agreement.threads.begin(), agreement.threads.end(), 0);
  return lead({dispatcher, total, world->size()});
}

}  // namespace tstune::cli
