// graspbench model create|info: DSGD model files without writing code.
#include <iostream>

#include "cli.hpp"

#ifdef GRASPBENCH_HAVE_TORCH
#include "graspbench/detector/dsgd.hpp"
#endif

namespace graspbench::cli {

void addModelCommand(CLI::App& app) {
#ifdef GRASPBENCH_HAVE_TORCH
  auto* model = app.add_subcommand("model", "DSGD model files");
  model->require_subcommand(1);
  struct Args {
    std::string config = "cpu-small", out, file;
    unsigned long long seed = 0;
  };
  auto args = std::make_shared<Args>();
  std::string names;
  for (const auto& n : DsgdConfig::names()) names += (names.empty() ? "" : ", ") + n;
  auto* create = model->add_subcommand("create", "Write a freshly initialised (untrained) model file");
  create->add_option("--config", args->config, "Configuration: " + names)->capture_default_str();
  create->add_option("--seed", args->seed, "Initialisation seed")->capture_default_str();
  create->add_option("--out", args->out, "Model file to write")->required();
  create->callback([args] {
    DsgdConfig config;
    try {
      config = DsgdConfig::named(args->config);
    } catch (const std::exception& e) {
      throw UsageError(e.what());
    }
    const DsgdModel m = DsgdModel::create(config, args->seed);
    try {
      m.save(args->out);
    } catch (const std::exception& e) {
      throw UsageError(e.what());
    }
    std::cout << "wrote " << args->out << ": configuration " << args->config << ", " << m.parameterCount() << " parameters\n";
  });
  auto* info = model->add_subcommand("info", "Print a model file's configuration and parameter counts");
  info->add_option("file", args->file, "Model file")->required();
  info->callback([args] {
    try {
      const DsgdModel m = DsgdModel::load(args->file);
      std::cout << args->file << ": configuration " << m.config().name << ", input " << m.config().input_size << " px, "
                << m.parameterCount() << " parameters\n"
                << "crop fraction " << m.config().crop_fraction << ", selection thresholds rgn " << m.config().rgn_threshold
                << " pgn " << m.config().pgn_threshold << "\n";
    } catch (const std::exception& e) {
      throw UsageError(e.what());
    }
  });
#else
  (void)app;
#endif
}

}  // namespace graspbench::cli
