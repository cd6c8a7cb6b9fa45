#pragma once
/// \file dsgd_model_file.hpp
/// The DSGD model file's container (docs/dsgd.md): a magic line, a one-line JSON header with the configuration,
/// the weights' byte count and FNV-1a checksum, then the weights as a libtorch pickle. Reading and writing the
/// container need no libtorch; DsgdModel::load() decodes the pickle readDsgdModelFile() returns and
/// DsgdModel::save() makes the one it writes.

#include <string>
#include <vector>

#include "graspbench/detector/dsgd.hpp"

namespace graspbench {

/// First line of every model file.
inline constexpr const char* kDsgdModelMagic = "GRASPBENCH-DSGD";
/// The header's format_version this build reads and writes.
inline constexpr int kDsgdModelFormatVersion = 1;

/// A model file's contents before the weights are decoded.
struct DsgdModelFile {
  DsgdConfig config;          ///< validated configuration
  std::vector<char> weights;  ///< the pickled name -> tensor dictionary, size and checksum verified
};

/// Reads and checks the container at `path`: magic line, header JSON and its keys, format version,
/// configuration, weight byte count and checksum. Throws std::runtime_error naming the file and the problem.
DsgdModelFile readDsgdModelFile(const std::string& path);

/// The header line (without its newline) for `config` and pickled `weights`.
std::string dsgdModelFileHeader(const DsgdConfig& config, const std::vector<char>& weights);

/// Writes the container at `path` (replacing any file there): magic line, dsgdModelFileHeader(config, weights),
/// then `weights`, the pickled name -> tensor dictionary. Throws std::runtime_error naming the file if it
/// cannot be opened or written.
void writeDsgdModelFile(const std::string& path, const DsgdConfig& config, const std::vector<char>& weights);

}  // namespace graspbench
