#pragma once
/// \file params.hpp
/// The one reader of DetectorConfig::params (text key/value pairs from `--param k=v` or a scene) into a
/// detector's typed options: every key must be known, every value must parse and lie in its documented range,
/// and errors name the detector, the key and the value, e.g.
/// "detector 'dsgd': params.pgn_threshold: expected a value in [0, 1], got 'high'".

#include <charconv>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

namespace graspbench {

class ParamReader {
 public:
  ParamReader(std::string detector, const std::map<std::string, std::string>& params)
      : detector_(std::move(detector)), params_(params) {}

  /// Overwrites `value` when `key` is present; throws std::invalid_argument naming key and value otherwise.
  void number(const std::string& key, double& value, double min, double max) {
    const std::string* text = find(key);
    if (!text) return;
    double v = 0.0;
    const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), v);
    if (ec != std::errc() || end != text->data() + text->size()) fail(key, *text, "expected a number");
    if (!(v >= min && v <= max)) {
      std::ostringstream range;
      range << "expected a value in [" << min << ", " << max << "]";
      fail(key, *text, range.str());
    }
    value = v;
  }

  void integer(const std::string& key, int& value, int min, int max) {
    const std::string* text = find(key);
    if (!text) return;
    int v = 0;
    const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), v);
    if (ec != std::errc() || end != text->data() + text->size()) fail(key, *text, "expected an integer");
    if (v < min || v > max)
      fail(key, *text, "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    value = v;
  }

  /// Sets an optional number (unset by default: the detector decides) when `key` is present.
  void number(const std::string& key, std::optional<double>& value, double min, double max) {
    const bool present = params_.count(key) != 0;
    double v = 0.0;
    number(key, v, min, max);
    if (present) value = v;
  }

  void integer(const std::string& key, std::optional<int>& value, int min, int max) {
    const bool present = params_.count(key) != 0;
    int v = 0;
    integer(key, v, min, max);
    if (present) value = v;
  }

  /// Overwrites `value` when `key` is present; the text must be one of `allowed`.
  void choice(const std::string& key, std::string& value, std::initializer_list<const char*> allowed) {
    const std::string* text = find(key);
    if (!text) return;
    std::string list;
    for (const char* a : allowed) {
      if (*text == a) {
        value = *text;
        return;
      }
      list += (list.empty() ? "" : ", ") + std::string(a);
    }
    fail(key, *text, "expected one of " + list);
  }

  /// Overwrites `value` with the text when `key` is present (any text; the caller checks its meaning).
  void text(const std::string& key, std::string& value) {
    if (const std::string* t = find(key)) value = *t;
  }

  void boolean(const std::string& key, bool& value) {
    const std::string* text = find(key);
    if (!text) return;
    if (*text == "true" || *text == "1")
      value = true;
    else if (*text == "false" || *text == "0")
      value = false;
    else
      fail(key, *text, "expected true or false");
  }

  /// Throws when `params` holds a key that no reader call asked for (catches typos).
  void finish() const {
    for (const auto& [key, value] : params_)
      if (!used_.count(key)) {
        std::string known;
        for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
        throw std::invalid_argument("detector '" + detector_ + "': params." + key + ": unknown option (value '" +
                                    value + "'); known options: " + known);
      }
  }

 private:
  const std::string* find(const std::string& key) {
    used_.insert(key);
    auto it = params_.find(key);
    return it == params_.end() ? nullptr : &it->second;
  }
  [[noreturn]] void fail(const std::string& key, const std::string& text, const std::string& what) const {
    throw std::invalid_argument("detector '" + detector_ + "': params." + key + ": " + what + ", got '" + text + "'");
  }

  std::string detector_;
  const std::map<std::string, std::string>& params_;
  std::set<std::string> used_;
};

}  // namespace graspbench
