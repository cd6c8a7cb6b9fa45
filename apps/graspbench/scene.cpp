// graspbench scene validate FILE...: every problem of each file, exit 2 if any.
// graspbench scene decompose FILE...: ships the convex decompositions of the scenes' objects beside their meshes.
#include <iostream>
#include <set>

#include "commands.hpp"
#include "graspbench/sim/object_asset.hpp"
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

  auto* decompose = scene->add_subcommand(
      "decompose",
      "Write <mesh>.hulls beside the mesh of every convex_decomposition object the scenes load, so that "
      "no later load runs HACD (docs/objects.md)");
  auto decompose_files = std::make_shared<std::vector<std::string>>();
  decompose->add_option("files", *decompose_files, "Scene YAML files")->required();
  decompose->callback([decompose_files] {
    std::set<std::string> written;
    for (const auto& file : *decompose_files) {
      const sim::Scene scene = sim::Scene::load(file);
      for (const auto& asset : scene.objects)
        if (!written.count(asset->spec.mesh_path) && sim::writeShippedDecomposition(*asset)) {
          written.insert(asset->spec.mesh_path);
          std::cout << sim::shippedDecompositionPath(asset->spec) << ": " << asset->collision_pieces.size()
                    << " pieces\n";
        }
    }
    std::cout << written.size() << " decomposition(s) written\n";
  });
}

}  // namespace graspbench::cli
