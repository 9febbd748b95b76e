#include "cli/laws_report.h"

#include <algorithm>
#include <sstream>
#include <utility>

#include "cli/atomic_file.h"
#include "cli/cli_common.h"
#include "cli/gnuplot.h"
#include "cli/trajectory_io.h"
#include "tstune/io/config.h"
#include "tstune/io/json_file.h"
#include "tstune/io/tuning_config.h"
#include "tstune/sim/simulator.h"

namespace tstune::cli {
namespace {

// One law's tuned run on the first scenario, and its run's gains.json.
struct LawRun {
  std::string name;
  nlohmann::json gains;
  Trajectory trajectory;
  Metrics metrics;
};

LawRun SimulateTuned(const std::string& dir, ControlLaw law, std::vector<std::string>* joints, long* budget) {
  LawRun run;
  run.name = ControlLawToString(law);
  const std::string run_dir = dir + "/" + run.name;
  nlohmann::json document = LoadJsonFile(run_dir + "/config.json");
  run.gains = LoadJsonFile(run_dir + "/gains.json");
  ApplyGainsFile(&document, run.gains, run_dir + "/gains.json");
  const Config tuned = ParseConfig(document, run_dir);
  const Scenario& scenario = tuned.scenarios.front();
  run.trajectory = Simulate(tuned.arm, tuned.controller, scenario);
  run.metrics = Evaluate(run.trajectory, tuned.metrics.ForScenario(scenario));
  *joints = JointNames(*tuned.arm);
  *budget = ParseTuningSettings(tuned).tuner.evaluations;
  return run;
}

std::string Joints(const nlohmann::json& values) {
  std::string text;
  for (const nlohmann::json& v : values) {
    text += (text.empty() ? "" : " / ") + (v.is_number() ? FormatNumber(v.get<double>(), 3) : std::string("-"));
  }
  return text;
}

std::string Number(const nlohmann::json& v) { return v.is_number() ? FormatNumber(v.get<double>(), 4) : "-"; }

// The largest error after any fault, per joint.
std::string PostFault(const nlohmann::json& m) {
  nlohmann::json worst = nlohmann::json::array();
  for (const nlohmann::json& p : m.at("post_fault")) {
    const nlohmann::json& e = p.at("max_error");
    if (worst.empty()) worst = e;
    for (std::size_t i = 0; i < e.size(); ++i) {
      if (e[i].is_number() && (!worst[i].is_number() || e[i].get<double>() > worst[i].get<double>())) worst[i] = e[i];
    }
  }
  return worst.empty() ? "-" : Joints(worst);
}

std::string Table(const std::vector<LawRun>& runs) {
  std::ostringstream md;
  md << "| law | gains | cost | IAE [rad s] | convergence time [s] | post-fault max \\|e\\| [rad] | sync spread [s] "
        "| peak \\|tau\\| [N m] | torque variation [N m] | effort [N^2 m^2 s] |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const LawRun& run : runs) {
    const nlohmann::json& scenario = run.gains.at("scenarios").at(0);
    for (const char* which : {"baseline", "tuned"}) {
      const nlohmann::json& m = scenario.at(which);
      md << "| " << run.name << " | " << (std::string(which) == "baseline" ? "untuned" : "tuned") << " | "
         << Number(run.gains.at("cost").at(which)) << " | " << Joints(m.at("iae")) << " | "
         << Joints(m.at("convergence_time")) << " | " << PostFault(m) << " | " << Number(m.at("sync_spread")) << " | "
         << Joints(m.at("torque_peak")) << " | " << Joints(m.at("torque_tv")) << " | " << Number(m.at("torque_effort"))
         << " |\n";
    }
  }
  return md.str();
}

std::string PlotHeader(const std::string& png, const std::string& title, const std::string& ylabel) {
  return "set terminal pngcairo size 900,520 font ',10'\nset output '" + png + ".tmp'\nset title " +
         GnuplotQuoted(title) + " noenhanced\nset xlabel 't [s]'\nset ylabel '" + ylabel +
         "'\nset grid\nset key outside right\n";
}

// Per joint: the reference and every law's q_i (Figures 2-3), every law's |e_i| (Figure 4).
void AddJointPlots(const std::string& out, const std::vector<LawRun>& runs, const std::vector<std::string>& joints,
                   Plots* plots) {
  WriteFileAtomically(out + "/reference.dat", Columns(runs[0].trajectory, runs[0].trajectory.q_ref, false, false));
  for (const LawRun& run : runs) {
    WriteFileAtomically(out + "/q_" + run.name + ".dat", Columns(run.trajectory, run.trajectory.q, false, false));
    WriteFileAtomically(out + "/error_" + run.name + ".dat", Columns(run.trajectory, run.trajectory.e, true, false));
  }
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const std::string column = std::to_string(i + 2);
    const std::string label = JointLabel(joints[i]);
    const std::string tracking = "tracking_joint" + std::to_string(i + 1) + ".png";
    std::string gp = PlotHeader(tracking, "tracking of " + label + " (tuned laws)", "q [rad]") +
                     "plot 'reference.dat' using 1:" + column +
                     " with lines lc rgb 'black' lw 2 dt 2 title 'reference'";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      gp += ", 'q_" + runs[k].name + ".dat' using 1:" + column + " with lines lc " + std::to_string(k + 1) +
            " lw 1.5 title " + GnuplotQuoted(runs[k].name) + " noenhanced";
    }
    plots->push_back({tracking, gp + "\n"});
    const std::string errors = "errors_log_joint" + std::to_string(i + 1) + ".png";
    gp = PlotHeader(errors, "|e| of " + label + " (log scale, tuned laws)", "|e| [rad]") +
         "set logscale y\nset format y '10^{%L}'\nplot ";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      gp += std::string(k ? ", " : "") + "'error_" + runs[k].name + ".dat' using 1:" + column + " with lines lc " +
            std::to_string(k + 1) + " lw 1.5 title " + GnuplotQuoted(runs[k].name) + " noenhanced";
    }
    plots->push_back({errors, gp + "\n"});
  }
}

// IAE per joint and law, grouped by joint (Figure 5, as bars rather than in 3-D).
void AddIaeBars(const std::string& out, const std::vector<LawRun>& runs, const std::vector<std::string>& joints,
                Plots* plots) {
  std::ostringstream data;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    std::string label = JointLabel(joints[i]);
    std::replace(label.begin(), label.end(), '"', '\'');
    data << '"' << label << '"';
    for (const LawRun& run : runs) data << ' ' << run.metrics.iae[static_cast<Eigen::Index>(i)];
    data << '\n';
  }
  WriteFileAtomically(out + "/iae.dat", data.str());
  std::string gp =
      "set terminal pngcairo size 900,480 font ',10'\nset output 'iae_bars.png.tmp'\n"
      "set title 'IAE per joint and law (tuned)'\nset ylabel 'IAE [rad s]'\nset style data histograms\n"
      "set style histogram clustered gap 1\nset style fill solid 0.8 border -1\nset grid ytics\n"
      "set xtics noenhanced\nset key outside right noenhanced\nset yrange [0:*]\nplot ";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    gp += std::string(k ? ", " : "") + "'iae.dat' using " + std::to_string(k + 2) + (k ? "" : ":xtic(1)") + " title " +
          GnuplotQuoted(runs[k].name);
  }
  plots->push_back({"iae_bars.png", gp + "\n"});
}

}  // namespace

std::string WriteLawsReport(const std::string& dir, const std::vector<ControlLaw>& laws, const std::string& title) {
  std::vector<LawRun> runs;
  std::vector<std::string> joints;
  long budget = 0;
  for (ControlLaw law : laws) runs.push_back(SimulateTuned(dir, law, &joints, &budget));

  const std::string out = dir + "/report";
  RefuseSymlinksIn(dir);
  RefuseSymlink(out);
  CreateDirectories(out);
  RefuseSymlinksIn(out);
  Plots plots;
  AddJointPlots(out, runs, joints, &plots);
  AddIaeBars(out, runs, joints, &plots);
  bool gnuplot = false;
  const std::vector<std::string> rendered = RenderPlots(out, plots, &gnuplot);

  std::ostringstream md;
  md << "# Control laws compared: " << title << "\n\n"
     << "Every law tuned with the same budget (" << budget
     << " evaluations), the same scenarios, one cost (every law's terms normalised by the time-synchronized "
        "baseline's metrics) and one absolute torque limit; each run is an ordinary run directory here, with its own "
        "report.md. Per-joint values are joint 1 / joint 2 / ...; metrics and figures on the config's first scenario; "
        "the cost is over all of them.\n\n"
     << Table(runs)
     << "\nA convergence time of - is a joint that never stayed in its band; its sync spread is then infinite (-).\n";
  md << "\n## Figures (tuned laws)\n\n";
  for (const auto& [png, script] : plots) {
    if (std::find(rendered.begin(), rendered.end(), png) != rendered.end())
      md << "![" << png << "](report/" << png << ")\n\n";
  }
  if (rendered.size() < plots.size()) {
    md << "Some plots were not rendered" << (gnuplot ? "" : " (gnuplot not found)")
       << ": their data and .gp scripts are in " << out << " (each script writes NAME.png.tmp).\n";
  }
  const std::string path = dir + "/report.md";
  WriteFileAtomically(path, md.str());
  return path;
}

}  // namespace tstune::cli
