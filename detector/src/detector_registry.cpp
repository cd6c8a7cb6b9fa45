#include <sstream>
#include <stdexcept>

#include "graspbench/detector/detector.hpp"

namespace graspbench {

DetectorRegistry& DetectorRegistry::instance() {
  static DetectorRegistry registry;
  return registry;
}

void DetectorRegistry::add(const std::string& name, const std::string& description, DetectorFactory factory) {
  entries_[name] = {description, std::move(factory)};
}

bool DetectorRegistry::contains(const std::string& name) const { return entries_.count(name) > 0; }

std::unique_ptr<Detector> DetectorRegistry::create(const std::string& name, const DetectorConfig& config) const {
  auto it = entries_.find(name);
  if (it == entries_.end()) {
    std::ostringstream msg;
    msg << "unknown detector '" << name << "'; known detectors:";
    for (const auto& [known, entry] : entries_) msg << ' ' << known;
    throw std::invalid_argument(msg.str());
  }
  return it->second.second(config);
}

std::vector<std::pair<std::string, std::string>> DetectorRegistry::list() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [name, entry] : entries_) out.emplace_back(name, entry.first);
  return out;
}

}  // namespace graspbench
