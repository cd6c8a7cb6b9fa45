// DsgdModel::save and DsgdModel::load: the networks' parameters and buffers as a pickled name -> tensor
// dictionary inside the torch-free container of dsgd_model_file.cpp, checked name by name on loading.
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <torch/script.h>

#include "dsgd/model_impl.hpp"
#include "graspbench/detector/dsgd.hpp"
#include "graspbench/detector/dsgd_model_file.hpp"

namespace graspbench {

namespace {

std::string shapeString(const torch::Tensor& t) {
  std::ostringstream s;
  s << t.sizes();
  return s.str();
}

}  // namespace

void DsgdModel::save(const std::string& path) const {
  c10::Dict<std::string, at::Tensor> weights;
  for (const auto& p : impl_->net->named_parameters(true)) weights.insert(p.key(), p.value().detach().cpu());
  for (const auto& b : impl_->net->named_buffers(true)) weights.insert(b.key(), b.value().detach().cpu());
  const std::vector<char> bytes = torch::pickle_save(c10::IValue(weights));
  writeDsgdModelFile(path, impl_->config, bytes);
}

DsgdModel DsgdModel::load(const std::string& path) {
  DsgdModelFile file = readDsgdModelFile(path);
  const DsgdConfig& config = file.config;
  const std::vector<char>& bytes = file.weights;
  c10::IValue value;
  try {
    value = torch::pickle_load(bytes);
  } catch (const c10::Error& e) {
    const std::string what = e.what();
    throw std::runtime_error(path + ": weights: cannot decode (" + what.substr(0, what.find('\n')) + ")");
  }
  if (!value.isGenericDict()) throw std::runtime_error(path + ": weights: expected a name -> tensor dictionary");
  std::map<std::string, at::Tensor> stored;
  for (const auto& e : value.toGenericDict()) {
    if (!e.key().isString() || !e.value().isTensor())
      throw std::runtime_error(path + ": weights: expected a name -> tensor dictionary");
    stored[e.key().toStringRef()] = e.value().toTensor();
  }
  DsgdModel model(std::make_unique<Impl>(config));
  torch::NoGradGuard guard;
  size_t used = 0;
  auto assign = [&](const std::string& name, torch::Tensor& dst) {
    auto it = stored.find(name);
    if (it == stored.end())
      throw std::runtime_error(path + ": weights: '" + name + "' missing (configuration '" + config.name +
                               "' needs it)");
    if (it->second.sizes() != dst.sizes())
      throw std::runtime_error(path + ": weights: '" + name + "': expected shape " + shapeString(dst) +
                               " for configuration '" + config.name + "', got " + shapeString(it->second));
    if (it->second.scalar_type() != dst.scalar_type())
      throw std::runtime_error(path + ": weights: '" + name + "': expected dtype " +
                               std::string(c10::toString(dst.scalar_type())) + ", got " +
                               c10::toString(it->second.scalar_type()));
    dst.copy_(it->second);
    ++used;
  };
  for (auto& p : model.impl_->net->named_parameters(true)) assign(p.key(), p.value());
  for (auto& b : model.impl_->net->named_buffers(true)) assign(b.key(), b.value());
  if (used != stored.size()) {
    std::string extra;
    auto params = model.impl_->net->named_parameters(true);
    auto buffers = model.impl_->net->named_buffers(true);
    for (const auto& [name, t] : stored)
      if (!params.contains(name) && !buffers.contains(name)) {
        extra = name;
        break;
      }
    throw std::runtime_error(path + ": weights: '" + extra + "' is not part of configuration '" + config.name + "'");
  }
  return model;
}

}  // namespace graspbench
