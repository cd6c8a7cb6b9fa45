// graspbench scene validate FILE...: every problem of each file, exit 2 if any.
#include <iostream>

#include "cli.hpp"
#include "graspbench/sim/scene.hpp"

namespace graspbench::cli {

void addSceneCommand(CLI::App& app) {
  auto* scene = app.add_subcommand("scene", "Scene file tools");
  scene->require_subcommand(1);
  auto* validate = scene->add_subcommand("validate", "Check scene files and every file they refer to");
  auto files = std::make_shared<std::vector<std::string>>();
  validate->add_option("files", *files, "Scene YAML files")->required();
  validate->callback([files] {
    size_t problems = 0;
    for (const auto& file : *files) {
      const auto diagnostics = sim::Scene::validate(file);
      for (const auto& d : diagnostics) std::cerr << d.str() << "\n";
      if (diagnostics.empty()) std::cout << file << ": valid\n";
      problems += diagnostics.size();
    }
    if (problems) throw UsageError(std::to_string(problems) + " problem(s) found");
  });
}

}  // namespace graspbench::cli
