#include "cli/cli_common.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <system_error>
#include <thread>
#include <utility>

#include <CLI/CLI.hpp>

#include "cli/build_info.h"
#include "cli/progress.h"
#include "cli/trajectory_io.h"
#include "tstune/io/json_file.h"
#include "tstune/parallel/mpi_world.h"
#include "tstune/sim/simulator.h"

namespace tstune::cli {

int ExitCodeOf(const std::function<int()>& body, std::string* error) {
  try {
    return body();
  } catch (const ConfigError& e) {
    *error = e.what();
    return kExitBadInput;
  } catch (const nlohmann::json::exception& e) {
    // A file of ours (gains.json, summary.json) that parses but lacks what it should hold.
    *error = std::string("unexpected JSON content: ") + e.what();
    return kExitBadInput;
  } catch (const IoError& e) {
    *error = e.what();
    return kExitIo;
  } catch (const ResourceError& e) {
    *error = e.what();
    return kExitResource;
  } catch (const std::bad_alloc&) {
    *error = "out of memory: ask for less (fewer threads, a shorter or coarser scenario) or give the process more";
    return kExitResource;
  } catch (const std::system_error& e) {
    // A thread the tuner's islands could not start (std::thread throws it).
    if (e.code() == std::errc::resource_unavailable_try_again) {
      *error = std::string("cannot start a thread (") + e.code().message() + "): ask for fewer threads";
      return kExitResource;
    }
    *error = std::string("internal error: ") + e.what();
    return kExitInternal;
  } catch (const std::exception& e) {
    *error = std::string("internal error: ") + e.what();
    return kExitInternal;
  }
}

void PrintError(int code, const std::string& error) {
  // "tstune: internal error: ..." for a bug, "tstune: error: ..." for the user's to fix.
  std::cerr << "tstune: " << (code == kExitInternal ? "" : "error: ") << error << "\n";
}

int Guarded(const std::function<int()>& body) {
  std::string error;
  const int code = ExitCodeOf(body, &error);
  if (!error.empty()) PrintError(code, error);
  return code;
}

int ResolveThreads(int requested) {
  if (requested > 0) return requested;
  // Under MPI the ranks on a host share its cores.
  const MpiWorld* world = CurrentWorld();
  const int sharing = world ? world->local_size() : 1;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / sharing);
}

std::vector<SimulationCase> ScenarioCases(const std::vector<Config>& configs) {
  std::vector<SimulationCase> cases;
  for (const Config& config : configs) {
    for (SimulationCase& c :
         MakeCases(config.arm, config.controller, config.scenarios, config.metrics, config.engine)) {
      cases.push_back(std::move(c));
    }
  }
  return cases;
}

std::vector<std::vector<Metrics>> RunScenarios(const std::vector<Config>& configs, const JobDispatcher& dispatcher) {
  std::vector<SimulationJob> jobs;  // (config, scenario): one flat batch
  for (const Config& config : configs) {
    for (std::size_t s = 0; s < config.scenarios.size(); ++s) {
      jobs.push_back({static_cast<int>(jobs.size()), config.controller.gains});
    }
  }
  // Many scenarios take a while: progress on stderr, as tune shows it.
  ProgressLine progress(stderr);
  const auto start = std::chrono::steady_clock::now();
  const long count = static_cast<long>(jobs.size());
  const std::vector<Metrics> flat = dispatcher.Run(jobs, ScenarioCases(configs), [&](long finished) {
    if (count < 2) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.Update(ProgressCount{"simulate", finished, count, std::nan(""), elapsed});
  });
  progress.Finish();
  std::vector<std::vector<Metrics>> out;
  std::size_t next = 0;
  for (const Config& config : configs) {
    out.emplace_back(flat.begin() + next, flat.begin() + next + config.scenarios.size());
    next += config.scenarios.size();
  }
  return out;
}

void AddOverridesOption(CLI::App* command, std::vector<std::string>* overrides) {
  command->add_option("--set", *overrides, "Override a config value: dotted.path=value (repeatable)");
}

void AddEngineOption(CLI::App* command, std::vector<std::string>* overrides) {
  // Its callback runs after --set has filled the list (CLI11 processes options in the order
  // they were added), so the flag comes last and wins.
  command->add_option_function<std::string>(
      "--engine", [overrides](const std::string& engine) { overrides->push_back("engine=" + engine); },
      "Which code simulates: scalar (the reference) or batched (SIMD lanes; docs/reference.md#engine)");
}

void AddThreadsOption(CLI::App* command, int* threads) {
  command->add_option("--threads", *threads, "Simulations at once (default: all cores)")
      ->check(CLI::Range(0, kMaxThreads));
}

nlohmann::json BuildStamp() {
  return {
      {"tstune_version", TSTUNE_VERSION}, {"tstune_build", BuildRevision()}, {"tstune_arithmetic", ArithmeticClass()}};
}

nlohmann::json RunMetadata(const nlohmann::json& resolved_config) {
  nlohmann::json metadata = BuildStamp();
  metadata["config"] = resolved_config;
  return metadata;
}

nlohmann::json GainFactsToJson(const Gains& gains, double initial_observer_error) {
  const double observer = ObserverSettlingTime(gains.observer(), initial_observer_error);
  if (!HasSurfaceGains(gains.law())) return {{"settling_bound", {{"observer", observer}}}};
  const SwitchingCoefficients k = ComputeSwitchingCoefficients(gains.surface());
  const SettlingBounds b = ComputeSettlingBounds(gains.surface());
  return {{"k1", k.k1},
          {"k2", k.k2},
          {"settling_bound",
           {{"reaching", b.reaching}, {"sliding", b.sliding}, {"total", b.total()}, {"observer", observer}}}};
}

std::string MarkdownCell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string FormatNumber(double value, int precision) {
  if (std::isnan(value)) return "-";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
  return buffer;
}

namespace {

// One row of a per-joint table, each column `width` wide.
void Row(std::ostringstream& out, const std::string& label, const Eigen::VectorXd& values, int width) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "  %-30s", label.c_str());
  out << buffer;
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    std::snprintf(buffer, sizeof buffer, " %*s", width, FormatNumber(values[i]).c_str());
    out << buffer;
  }
  out << "\n";
}

void Line(std::ostringstream& out, const std::string& label, const std::string& value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "  %-30s", label.c_str());
  out << buffer << " " << value << "\n";
}

}  // namespace

std::string FormatMetricsTable(const Metrics& m, const Gains& gains, const std::vector<std::string>& joints) {
  std::ostringstream out;
  // Columns as wide as the longest joint name (a URDF's), at least 12.
  int width = 12;
  for (const std::string& name : joints) width = std::max(width, static_cast<int>(JointLabel(name).size()));
  width = std::min(width, 40);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "  %-30s", "per joint");
  out << buffer;
  for (const std::string& name : joints)
    out << ' ' << std::string(width - std::min<int>(width, JointLabel(name).size()), ' ')
        << JointLabel(name).substr(0, width);
  out << "\n";
  Row(out, "IAE [rad s]", m.iae, width);
  Row(out, "ISE [rad^2 s]", m.ise, width);
  Row(out, "ITAE [rad s^2]", m.itae, width);
  Row(out, "convergence time [s]", m.convergence_time, width);
  Row(out, "peak |tau| [N m]", m.torque_peak, width);
  Row(out, "torque variation [N m]", m.torque_tv, width);
  for (const PostFaultError& p : m.post_fault) {
    Row(out, "max |e| after " + FormatNumber(p.time) + " s [rad]", p.max_error, width);
  }
  out << "\n";
  Line(out, "status",
       std::string(SimulationStatusToString(m.status)) +
           (std::isnan(m.failure_time) ? "" : " at t = " + FormatNumber(m.failure_time) + " s"));
  Line(out, "IAE total [rad s]", FormatNumber(m.TotalIae()));
  Line(out, "sync spread [s]", FormatNumber(m.sync_spread) + "  (window 0.." + FormatNumber(m.window_end) + " s)");
  Line(out, "direction drift [rad]",
       FormatNumber(m.direction_drift) + "  (surface reached at " + FormatNumber(m.sliding_time) + " s)");
  Line(out, "torque effort [N^2 m^2 s]", FormatNumber(m.torque_effort));
  Line(out, "post-fault max |e| [rad]", FormatNumber(m.post_fault_max_error));
  if (HasSurfaceGains(gains.law())) {
    const SwitchingCoefficients k = ComputeSwitchingCoefficients(gains.surface());
    const SettlingBounds b = ComputeSettlingBounds(gains.surface());
    Line(out, "k1, k2", FormatNumber(k.k1) + ", " + FormatNumber(k.k2));
    Line(out, "fixed-time bound T1 + T2 [s]",
         FormatNumber(b.reaching) + " + " + FormatNumber(b.sliding) + " = " + FormatNumber(b.total()));
  }
  return out.str();
}

const std::vector<Headline>& Headlines() {
  static const std::vector<Headline> rows = {
      {"IAE total [rad s]", [](const Metrics& m) { return m.TotalIae(); }},
      {"post-fault max |e| [rad]", [](const Metrics& m) { return m.post_fault_max_error; }},
      {"sync spread [s]", [](const Metrics& m) { return m.sync_spread; }},
      {"peak |tau| [N m]", [](const Metrics& m) { return m.torque_peak.maxCoeff(); }},
      {"torque effort [N^2 m^2 s]", [](const Metrics& m) { return m.torque_effort; }},
      {"torque variation [N m]", [](const Metrics& m) { return m.torque_tv.sum(); }},
  };
  return rows;
}

namespace {

std::string Change(double before, double after) {
  if (!std::isfinite(before) || !std::isfinite(after) || before == 0.0) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%+.1f %%", 100.0 * (after - before) / std::abs(before));
  return buffer;
}

void BeforeAfterBlock(std::ostringstream& out, const std::string& title, const std::vector<double>& before,
                      const std::vector<double>& after) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "  %-30s %12s %12s %10s\n", title.c_str(), "baseline", "tuned", "change");
  out << buffer;
  for (size_t r = 0; r < Headlines().size(); ++r) {
    std::snprintf(buffer, sizeof buffer, "  %-30s %12s %12s %10s\n", Headlines()[r].label,
                  FormatNumber(before[r]).c_str(), FormatNumber(after[r]).c_str(), Change(before[r], after[r]).c_str());
    out << buffer;
  }
}

}  // namespace

std::string FormatBeforeAfter(const std::vector<Scenario>& scenarios, const std::vector<Metrics>& baseline,
                              const std::vector<Metrics>& tuned) {
  std::ostringstream out;
  const size_t rows = Headlines().size();
  if (scenarios.size() <= 3) {
    for (size_t s = 0; s < scenarios.size(); ++s) {
      std::vector<double> before(rows), after(rows);
      for (size_t r = 0; r < rows; ++r) {
        before[r] = Headlines()[r].value(baseline[s]);
        after[r] = Headlines()[r].value(tuned[s]);
      }
      BeforeAfterBlock(out, "scenario " + scenarios[s].name, before, after);
      if (s + 1 < scenarios.size()) out << "\n";
    }
    return out.str();
  }
  for (const bool worst : {false, true}) {
    std::vector<double> before(rows, worst ? -INFINITY : 0.0), after = before;
    for (size_t s = 0; s < scenarios.size(); ++s) {
      for (size_t r = 0; r < rows; ++r) {
        const double b = Headlines()[r].value(baseline[s]), a = Headlines()[r].value(tuned[s]);
        if (worst) {
          before[r] = std::max(before[r], b);
          after[r] = std::max(after[r], a);
        } else {
          before[r] += b / scenarios.size();
          after[r] += a / scenarios.size();
        }
      }
    }
    BeforeAfterBlock(out,
                     std::string(worst ? "worst" : "mean") + " of " + std::to_string(scenarios.size()) + " scenarios",
                     before, after);
    if (!worst) out << "\n";
  }
  return out.str();
}

}  // namespace tstune::cli
