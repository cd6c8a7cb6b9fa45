// The DSGD model file's container, torch-free so that it can be checked (and fuzzed) without libtorch.
#include "graspbench/detector/dsgd_model_file.hpp"

#include <cstdint>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string_view>

#include <nlohmann/json.hpp>

#include "graspbench/common/fnv1a.hpp"

namespace graspbench {

std::string dsgdModelFileHeader(const DsgdConfig& config, const std::vector<char>& weights) {
  const nlohmann::json header = {{"format_version", kDsgdModelFormatVersion},
                                 {"config", nlohmann::json::parse(config.toJson())},
                                 {"weights_bytes", weights.size()},
                                 {"weights_fnv1a64", hex64(fnv1a64(std::string_view(weights.data(), weights.size())))}};
  return header.dump();
}

void writeDsgdModelFile(const std::string& path, const DsgdConfig& config, const std::vector<char>& weights) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << kDsgdModelMagic << '\n' << dsgdModelFileHeader(config, weights) << '\n';
  out.write(weights.data(), std::streamsize(weights.size()));
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

DsgdModelFile readDsgdModelFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open DSGD model file");
  std::string magic, header_line;
  std::getline(in, magic);
  if (magic != kDsgdModelMagic)
    throw std::runtime_error(path + ": not a DSGD model file (expected first line '" + kDsgdModelMagic + "', got '" +
                             magic.substr(0, 40) + "')");
  if (!std::getline(in, header_line)) throw std::runtime_error(path + ": truncated: header line missing");
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(header_line);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": header: invalid JSON (" + e.what() + ")");
  }
  if (!header.is_object()) throw std::runtime_error(path + ": header: expected a JSON object");
  for (const char* key : {"format_version", "config", "weights_bytes", "weights_fnv1a64"})
    if (!header.contains(key)) throw std::runtime_error(path + ": header: " + key + ": missing");
  if (!header["format_version"].is_number_integer() || header["format_version"] != kDsgdModelFormatVersion)
    throw std::runtime_error(path + ": header: format_version: expected " + std::to_string(kDsgdModelFormatVersion) +
                             ", got " + header["format_version"].dump());
  DsgdModelFile file;
  try {
    file.config = DsgdConfig::fromJson(header["config"].dump(), path + ": config");
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  if (!header["weights_bytes"].is_number_unsigned() || !header["weights_fnv1a64"].is_string())
    throw std::runtime_error(path + ": header: weights_bytes/weights_fnv1a64: wrong type");
  const auto expected = header["weights_bytes"].get<std::uint64_t>();
  file.weights.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (file.weights.size() < expected)
    throw std::runtime_error(path + ": truncated: expected " + std::to_string(expected) + " weight bytes, found " +
                             std::to_string(file.weights.size()));
  if (file.weights.size() > expected)
    throw std::runtime_error(path + ": " + std::to_string(file.weights.size() - expected) +
                             " unexpected bytes after the weights");
  const std::string hash = hex64(fnv1a64(std::string_view(file.weights.data(), file.weights.size())));
  if (hash != header["weights_fnv1a64"].get<std::string>())
    throw std::runtime_error(path + ": corrupt: weights checksum mismatch (header says " +
                             header["weights_fnv1a64"].get<std::string>() + ", data hashes to " + hash + ")");
  return file;
}

}  // namespace graspbench
