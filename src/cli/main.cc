// tstune: gain tuning for time-synchronized fault-tolerant control of manipulators.
#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>
#include <glog/logging.h>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "tstune/build_info.h"

int main(int argc, char** argv) {
  using namespace tstune::cli;
  google::InitGoogleLogging(argv[0]);  // Ceres logs through glog
  FLAGS_minloglevel = 2;
  CLI::App app{"tstune: simulate and tune time-synchronized sliding-mode control of manipulators"};
  app.set_version_flag("--version", std::string("tstune ") + TSTUNE_VERSION + " (build " + tstune::BuildRevision() + ")");
  app.require_subcommand(1);
  std::vector<std::function<int()>> commands = {
      AddSimulateCommand(&app), AddTuneCommand(&app), AddCheckCommand(&app),
      AddCompareCommand(&app), AddReportCommand(&app), AddModelCommand(&app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "tstune: error: " << e.what() << " (see tstune --help)\n";
    return kExitBadInput;
  }
  for (auto& command : commands) {
    const int code = command();
    if (code >= 0) return code;
  }
  return kExitBadInput;
}
