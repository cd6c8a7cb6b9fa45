// graspbench: the command-line program. One file per subcommand beside this one (commands.hpp lists them).
#include <cstdio>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "graspbench/common/build_info.hpp"

int main(int argc, char** argv) {
  CLI::App app{"graspbench: physics-simulated benchmark for robotic grasp detection"};
  // The commit is the one this binary was built from (fixed at build time), "-dirty" when tracked files differed.
  app.set_version_flag(
      "--version", std::string("graspbench ") + GRASPBENCH_VERSION + " commit " + graspbench::buildGitDescription());
  app.require_subcommand(1);
  graspbench::cli::addSceneCommand(app);
  graspbench::cli::addPickCommand(app);
  graspbench::cli::addRenderCommand(app);
  graspbench::cli::addDetectCommand(app);
  graspbench::cli::addModelCommand(app);
  graspbench::cli::addTrialsCommand(app);
  graspbench::cli::addDatagenCommand(app);
  graspbench::cli::addTrainCommand(app);
  graspbench::cli::addEvalCommand(app);
  graspbench::cli::addMergeCommand(app);
  graspbench::cli::addCompareCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 uses exit code 0 for --help; any real parse problem is a usage error (2).
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const graspbench::cli::UsageError& e) {
    std::cerr << "graspbench: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "graspbench: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
