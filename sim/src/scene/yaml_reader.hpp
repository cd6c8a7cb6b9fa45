#pragma once
// Reads typed values out of a YAML tree while collecting every problem with its key path and line.
// Unknown keys are errors (a misspelt option must never be silently ignored).

#include <cmath>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "graspbench/sim/diagnostics.hpp"

namespace graspbench::sim::detail {

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  const std::string& file() const { return file_; }
  std::vector<Diagnostic>& diagnostics() { return diagnostics_; }
  bool ok() const { return diagnostics_.empty(); }

  void error(const std::string& key, const YAML::Node& node, const std::string& message) {
    int line = 0;
    if (node.IsDefined() && node.Mark().line >= 0) line = node.Mark().line + 1;
    diagnostics_.push_back({file_, key, line, message});
  }
  void error(const std::string& key, const std::string& message) { diagnostics_.push_back({file_, key, 0, message}); }

  static std::string join(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
  }

  /// Reports keys of `map` that are not in `allowed`.
  void checkKeys(const YAML::Node& map, const std::string& path, const std::set<std::string>& allowed) {
    if (!map.IsMap()) return;
    for (const auto& kv : map) {
      // YAML allows any node as a key ("? [a, b]: 1"); only plain names can be known keys.
      if (!kv.first.IsScalar()) {
        error(path.empty() ? "(key)" : path + ".(key)", kv.first, "expected a key name, got a list or mapping");
        continue;
      }
      const std::string key = kv.first.as<std::string>();
      if (!allowed.count(key)) {
        std::string known;
        for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + a;
        error(join(path, key), kv.first, "unknown key (expected one of: " + known + ")");
      }
    }
  }

  /// A map node (or an absent one when optional). Reports a wrong type.
  YAML::Node map(const YAML::Node& parent, const std::string& path, const std::string& key, bool required) {
    YAML::Node node = parent.IsMap() ? parent[key] : YAML::Node();
    const std::string full = join(path, key);
    if (!node.IsDefined() || node.IsNull()) {
      if (required) error(full, parent, "missing required section");
      return YAML::Node();
    }
    if (!node.IsMap()) {
      error(full, node, "expected a mapping");
      return YAML::Node();
    }
    return node;
  }

  template <typename T>
  std::optional<T> scalar(const YAML::Node& parent, const std::string& path, const std::string& key, bool required,
                          const char* expected) {
    YAML::Node node = parent.IsMap() ? parent[key] : YAML::Node();
    const std::string full = join(path, key);
    if (!node.IsDefined() || node.IsNull()) {
      if (required) error(full, parent, std::string("missing required key (expected ") + expected + ")");
      return std::nullopt;
    }
    if (!node.IsScalar()) {
      error(full, node, std::string("expected ") + expected);
      return std::nullopt;
    }
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      error(full, node, std::string("expected ") + expected + ", got '" + node.Scalar() + "'");
      return std::nullopt;
    }
  }

  /// A finite number with optional bounds; `lo_open`/`hi_open` make the bound strict.
  double number(const YAML::Node& parent, const std::string& path, const std::string& key, double fallback,
                bool required = false, std::optional<double> lo = std::nullopt, bool lo_open = false,
                std::optional<double> hi = std::nullopt, bool hi_open = false) {
    auto v = scalar<double>(parent, path, key, required, "a number");
    if (!v) return fallback;
    const YAML::Node node = parent[key];
    const std::string full = join(path, key);
    if (!std::isfinite(*v)) {
      error(full, node, "expected a finite number, got " + node.Scalar());
      return fallback;
    }
    if (lo && (lo_open ? !(*v > *lo) : !(*v >= *lo))) {
      error(full, node, std::string("expected ") + (lo_open ? "> " : ">= ") + fmt(*lo) + ", got " + fmt(*v));
      return fallback;
    }
    if (hi && (hi_open ? !(*v < *hi) : !(*v <= *hi))) {
      error(full, node, std::string("expected ") + (hi_open ? "< " : "<= ") + fmt(*hi) + ", got " + fmt(*v));
      return fallback;
    }
    return *v;
  }

  int integer(const YAML::Node& parent, const std::string& path, const std::string& key, int fallback, bool required,
              int lo, int hi) {
    auto v = scalar<long long>(parent, path, key, required, "an integer");
    if (!v) return fallback;
    if (*v < lo || *v > hi) {
      error(
          join(path, key), parent[key],
          "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(*v));
      return fallback;
    }
    return static_cast<int>(*v);
  }

  /// A fixed-size list of finite numbers.
  template <int N>
  Eigen::Matrix<double, N, 1> vector(const YAML::Node& parent, const std::string& path, const std::string& key,
                                     const Eigen::Matrix<double, N, 1>& fallback, bool required = false) {
    YAML::Node node = parent.IsMap() ? parent[key] : YAML::Node();
    const std::string full = join(path, key);
    if (!node.IsDefined() || node.IsNull()) {
      if (required) error(full, parent, "missing required key (expected a list of " + std::to_string(N) + " numbers)");
      return fallback;
    }
    auto values = numberList(node, full);
    if (!values) return fallback;
    if (static_cast<int>(values->size()) != N) {
      error(full, node, "expected a list of " + std::to_string(N) + " numbers, got " + std::to_string(values->size()));
      return fallback;
    }
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i) out[i] = (*values)[i];
    return out;
  }

  /// A list of finite numbers of any length.
  std::optional<std::vector<double>> numberList(const YAML::Node& node, const std::string& full) {
    if (!node.IsSequence()) {
      error(full, node, "expected a list of numbers");
      return std::nullopt;
    }
    std::vector<double> out;
    for (size_t i = 0; i < node.size(); ++i) {
      try {
        const double v = node[i].as<double>();
        if (!std::isfinite(v)) throw YAML::Exception(node[i].Mark(), "non-finite");
        out.push_back(v);
      } catch (const YAML::Exception&) {
        error(full + "[" + std::to_string(i) + "]", node[i],
              "expected a finite number, got '" +
                  (node[i].IsScalar() ? node[i].Scalar() : std::string("a collection")) + "'");
        return std::nullopt;
      }
    }
    return out;
  }

  static std::string fmt(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

 private:
  std::string file_;
  std::vector<Diagnostic> diagnostics_;
};

/// Whether `path` names something, or a folder. A path the system cannot look up (a name longer than NAME_MAX,
/// a component that is a file) counts as absent: the caller reports "not found" with the path, where the
/// throwing std::filesystem overloads would escape the loader as filesystem_error.
inline bool pathExists(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}
inline bool isDirectory(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::is_directory(path, ec);
}

/// Parses a YAML file; a syntax error becomes a diagnostic with its line.
inline std::optional<YAML::Node> parseYamlFile(const std::string& path, std::vector<Diagnostic>& diagnostics) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    diagnostics.push_back({path, "", 0, "cannot open file"});
  } catch (const YAML::ParserException& e) {
    diagnostics.push_back({path, "", e.mark.line + 1, "malformed YAML: " + e.msg});
  }
  return std::nullopt;
}

/// A yaml-cpp conversion error that a reader did not turn into a diagnostic itself, as one (so that loaders
/// throw only InputError, naming the file and line).
inline Diagnostic diagnosticOf(const std::string& path, const YAML::Exception& e) {
  return {path, "", e.mark.line >= 0 ? e.mark.line + 1 : 0, "unexpected YAML value: " + e.msg};
}

}  // namespace graspbench::sim::detail
