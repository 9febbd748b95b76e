#include "cli/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>
#include <vector>

#include "cli/atomic_file.h"
#include "cli/cli_common.h"
#include "cli/gnuplot.h"
#include "cli/trajectory_io.h"
#include "tstune/io/config.h"
#include "tstune/io/history_file.h"
#include "tstune/io/json_file.h"
#include "tstune/sim/simulator.h"

namespace tstune::cli {
namespace {

// One colour per joint, baseline dashed and tuned solid, the legend by joint name (taken
// literally: a URDF's underscores are not subscripts).
std::string LinePlot(const std::string& png, const std::string& title, const std::string& ylabel, bool log_scale,
                     const std::vector<std::string>& joints, const std::string& baseline, const std::string& tuned) {
  std::ostringstream gp;
  const bool many = joints.size() > 3;  // six joints: a taller plot, the legend below it
  gp << "set terminal pngcairo size " << (many ? "1100,640" : "900,520") << " font ',10'\nset output '" << png
     << ".tmp'\n"
     << "set title '" << title << "'\nset xlabel 't [s]'\nset ylabel '" << ylabel << "'\nset grid\n"
     << (many ? "set key below horizontal maxcols 4 samplen 3\n" : "set key outside right\n");
  if (log_scale) gp << "set logscale y\nset format y '10^{%L}'\n";
  gp << "plot ";
  for (size_t i = 0; i < joints.size(); ++i) {
    const std::string label = JointLabel(joints[i]);
    gp << (i ? ", " : "") << "'" << baseline << "' using 1:" << i + 2 << " with lines lc " << i + 1
       << " dt 2 lw 1.5 title " << GnuplotQuoted("baseline " + label) << " noenhanced, '" << tuned
       << "' using 1:" << i + 2 << " with lines lc " << i + 1 << " lw 1.5 title " << GnuplotQuoted("tuned " + label)
       << " noenhanced";
  }
  gp << "\n";
  return gp.str();
}

}  // namespace

namespace {

// The baseline and the tuned gains on one scenario, simulated for the plots.
struct Runs {
  Trajectory before, after;
  Metrics mb, ma;
  std::vector<std::string> joints;  // names, root to tip
};

void WriteData(const std::string& dir, const std::string& name, const std::string& content) {
  WriteFileAtomically(dir + "/" + name, content);
}

// |e_i| on a log scale (the paper's Figure 4), e_i / max |e_i| around the arrival, torques.
void AddTrajectoryPlots(const std::string& dir, const Scenario& scenario, const Runs& runs, Plots* plots) {
  const std::vector<std::string>& n = runs.joints;
  WriteData(dir, "error_baseline.dat", Columns(runs.before, runs.before.e, true, false));
  WriteData(dir, "error_tuned.dat", Columns(runs.after, runs.after.e, true, false));
  WriteData(dir, "error_normalised_baseline.dat", Columns(runs.before, runs.before.e, false, true));
  WriteData(dir, "error_normalised_tuned.dat", Columns(runs.after, runs.after.e, false, true));
  WriteData(dir, "torque_baseline.dat", Columns(runs.before, runs.before.tau, false, false));
  WriteData(dir, "torque_tuned.dat", Columns(runs.after, runs.after.tau, false, false));
  plots->push_back({"errors_log.png", LinePlot("errors_log.png", "|e_i| (log scale), " + scenario.name, "|e_i| [rad]",
                                               true, n, "error_baseline.dat", "error_tuned.dat")});
  // The arrival itself: up to 1.5 times the latest convergence time of either gain set.
  double latest = 0.0;
  for (const Metrics* m : {&runs.mb, &runs.ma}) {
    for (Eigen::Index i = 0; i < m->convergence_time.size(); ++i) {
      if (std::isfinite(m->convergence_time[i])) latest = std::max(latest, m->convergence_time[i]);
    }
  }
  std::string normalised =
      LinePlot("errors_normalised.png", "e_i / max|e_i|: joints arriving together", "e_i / max|e_i|", false, n,
               "error_normalised_baseline.dat", "error_normalised_tuned.dat");
  if (latest > 0.0) {
    normalised.insert(normalised.find("plot "), "set xrange [0:" + FormatNumber(1.5 * latest) + "]\n");
  }
  plots->push_back({"errors_normalised.png", normalised});
  plots->push_back({"torques.png", LinePlot("torques.png", "commanded torque", "tau_i [N m]", false, n,
                                            "torque_baseline.dat", "torque_tuned.dat")});
}

// Per-joint IAE bars (the paper's Figure 5).
void AddIaeBars(const std::string& dir, const Runs& runs, Plots* plots) {
  std::ostringstream bars;
  // gnuplot data files quote strings with double quotes.
  for (int i = 0; i < runs.before.dof(); ++i) {
    std::string label = JointLabel(runs.joints[i]);
    std::replace(label.begin(), label.end(), '"', '\'');
    bars << '"' << label << "\" " << runs.mb.iae[i] << ' ' << runs.ma.iae[i] << '\n';
  }
  WriteData(dir, "iae.dat", bars.str());
  plots->push_back({"iae_bars.png",
                    "set terminal pngcairo size 700,450 font ',10'\nset output 'iae_bars.png.tmp'\n"
                    "set title 'IAE per joint'\nset ylabel 'IAE [rad s]'\nset style data histograms\n"
                    "set xtics noenhanced rotate by -30\n"
                    "set style histogram clustered gap 1\nset style fill solid 0.8 border -1\nset grid ytics\n"
                    "set yrange [0:*]\nplot 'iae.dat' using 2:xtic(1) title 'baseline', '' using 3 title 'tuned'\n"});
}

// The best cost so far against evaluations, per stage, from the history's lines (a torn
// line is skipped: the report draws what is on record).
std::map<std::string, std::vector<double>> BestCostCurves(const std::string& run_dir) {
  std::ifstream in(run_dir + "/history.jsonl");
  std::string line;
  std::vector<std::pair<EvaluationKey, double>> records;
  while (std::getline(in, line)) {
    try {
      const EvaluationRecord r = RecordFromJson(nlohmann::json::parse(line));
      records.push_back({r.key, r.fields.Number("cost")});
    } catch (const std::exception&) {
    }
  }
  std::sort(records.begin(), records.end(), [](const auto& a, const auto& b) {
    // Islands interleave in time: order by index, then island.
    return std::tie(a.first.stage, a.first.index, a.first.island) <
           std::tie(b.first.stage, b.first.index, b.first.island);
  });
  std::map<std::string, std::vector<double>> costs;
  for (const auto& [key, cost] : records) {
    std::vector<double>& c = costs[StageName(key.stage)];
    c.push_back(c.empty() ? cost : std::min(c.back(), cost));
  }
  return costs;
}

// The screening stage's curve is the stand-in's cost, each of its evaluations at its
// cost ratio on the axis (summary.json "screen"); the other stages follow it.
void AddConvergencePlot(const std::string& dir, const std::string& run_dir, const nlohmann::json& summary,
                        Plots* plots) {
  std::map<std::string, std::vector<double>> costs = BestCostCurves(run_dir);
  std::ostringstream gp;
  gp << "set terminal pngcairo size 800,450 font ',10'\nset output 'convergence.png.tmp'\n"
     << "set title 'best cost against evaluations'\nset xlabel 'evaluation'\nset ylabel 'best cost'\n"
     << "set logscale y\nset grid\nplot ";
  bool first = true;
  double offset = 0.0;  // each stage continues where the one before it ended
  const double screen_ratio = summary.contains("screen") ? summary.at("screen").value("cost_ratio", 1.0) : 1.0;
  for (const std::string stage : {"screen", "global", "polish", "local"}) {
    if (!costs.count(stage)) continue;
    const double step = stage == "screen" ? screen_ratio : 1.0;
    std::ostringstream d;
    for (size_t k = 0; k < costs[stage].size(); ++k) d << offset + step * (k + 1) << ' ' << costs[stage][k] << '\n';
    offset += step * costs[stage].size();
    WriteData(dir, "cost_" + stage + ".dat", d.str());
    const std::string title = stage == "screen" ? "screening stage (the stand-in cost)" : stage + " stage";
    gp << (first ? "" : ", ") << "'cost_" << stage << ".dat' using 1:2 with steps lw 2 title '" << title << "'";
    first = false;
  }
  gp << "\n";
  if (!first) plots->push_back({"convergence.png", gp.str()});
}

std::string ReportMarkdown(const Config& config, const Config& tuned, const nlohmann::json& summary, const Runs& runs,
                           const std::string& dir, const Plots& plots, const std::vector<std::string>& rendered,
                           bool gnuplot) {
  const Scenario& scenario = config.scenarios.front();
  std::ostringstream md;
  md << "# Tuning report: " << config.name << "\n\n"
     << "tstune " << TSTUNE_VERSION << ", seed " << summary.value("seed", 0) << ", " << config.scenarios.size()
     << " scenario(s), " << SimulationModeToString(scenario.mode) << " mode.\n\n";
  md << "| stage | evaluations | best cost | wall time [s] | termination |\n|---|---|---|---|---|\n";
  for (const std::string stage : {"screen", "screen_full", "global", "polish", "local"}) {
    if (!summary.contains(stage)) continue;  // runs made before the polish or screening stage existed
    const nlohmann::json& s = summary.at(stage);
    md << "| " << stage << " | " << s.value("evaluations", 0) << " | "
       << (s.at("best_cost").is_null() ? "-" : FormatNumber(s.at("best_cost").get<double>())) << " | "
       << FormatNumber(s.value("wall_time", 0.0), 3) << " | " << s.value("termination", "") << " |\n";
  }
  md << "\nCost: baseline " << FormatNumber(summary.at("baseline").at("cost").get<double>()) << ", tuned "
     << FormatNumber(summary.at("result").at("cost").get<double>()) << ".\n\n";
  md << "## Baseline against tuned, scenario " << scenario.name << "\n\n| metric | baseline | tuned |\n|---|---|---|\n";
  for (const Headline& h : Headlines()) {
    md << "| " << MarkdownCell(h.label) << " | " << FormatNumber(h.value(runs.mb)) << " | "
       << FormatNumber(h.value(runs.ma)) << " |\n";
  }
  md << "\n## Gains\n\n| gain | baseline | tuned |\n|---|---|---|\n";
  const Gains& baseline_gains = config.controller.gains;
  for (int i = 0; i < baseline_gains.size(); ++i) {
    md << "| " << baseline_gains.name(i) << " | " << FormatNumber(baseline_gains.value(i), 6) << " | "
       << FormatNumber(tuned.controller.gains[baseline_gains.name(i)], 6) << " |\n";
  }
  md << "\n## Plots\n\n";
  for (const auto& [png, script] : plots) {
    if (std::find(rendered.begin(), rendered.end(), png) != rendered.end()) {
      md << "![" << png << "](report/" << png << ")\n\n";
    }
  }
  if (rendered.size() < plots.size()) {
    md << "Some plots were not rendered" << (gnuplot ? "" : " (gnuplot not found)") << ". Render them with `cd " << dir
       << " && for f in *.gp; do gnuplot \"$f\"; done` "
       << "(Debian: `apt-get install gnuplot-nox`), then rename each `*.png.tmp` to `*.png`.\n";
  }
  return md.str();
}

}  // namespace

std::string WriteReport(const std::string& run_dir) {
  const nlohmann::json config_doc = LoadJsonFile(run_dir + "/config.json");
  const nlohmann::json gains_doc = LoadJsonFile(run_dir + "/gains.json");
  const nlohmann::json summary = LoadJsonFile(run_dir + "/summary.json");
  const Config config = ParseConfig(config_doc, run_dir);
  nlohmann::json tuned_doc = config_doc;
  ApplyGainsFile(&tuned_doc, gains_doc, run_dir + "/gains.json");
  const Config tuned = ParseConfig(tuned_doc, run_dir);

  const std::string dir = run_dir + "/report";
  RefuseSymlinksIn(run_dir);
  RefuseSymlink(dir);
  CreateDirectories(dir);
  RefuseSymlinksIn(dir);
  // Plots are of the first scenario; the tables cover all of them.
  const Scenario& scenario = config.scenarios.front();
  Runs runs{Simulate(config.arm, config.controller, scenario),
            Simulate(tuned.arm, tuned.controller, scenario),
            {},
            {},
            JointNames(*config.arm)};
  const MetricOptions metric_options = config.metrics.ForScenario(scenario);
  runs.mb = Evaluate(runs.before, metric_options);
  runs.ma = Evaluate(runs.after, metric_options);

  Plots plots;
  AddTrajectoryPlots(dir, scenario, runs, &plots);
  AddIaeBars(dir, runs, &plots);
  AddConvergencePlot(dir, run_dir, summary, &plots);
  bool gnuplot = false;
  const std::vector<std::string> rendered = RenderPlots(dir, plots, &gnuplot);
  const std::string path = run_dir + "/report.md";
  WriteFileAtomically(path, ReportMarkdown(config, tuned, summary, runs, dir, plots, rendered, gnuplot));
  return path;
}

}  // namespace tstune::cli
