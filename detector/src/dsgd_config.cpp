// DSGD configurations (Table III of the paper plus the project's CPU model) and their JSON form.
// Torch-free: the model file's header and tools use it without libtorch.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "graspbench/detector/dsgd.hpp"

namespace graspbench {
namespace {

DenseNetSpec spec(int growth, int b1, int b2, int b3, int head) { return {growth, {b1, b2, b3}, head}; }

[[noreturn]] void bad(const std::string& where, const std::string& key, const std::string& expected,
                      const std::string& got) {
  throw std::invalid_argument(where + ": " + key + ": expected " + expected + ", got " + got);
}

void checkSpec(const DenseNetSpec& s, const std::string& where, const std::string& key) {
  if (s.growth < 1 || s.growth > 256) bad(where, key + ".growth", "1..256", std::to_string(s.growth));
  for (int i = 0; i < 3; ++i)
    if (s.base_blocks[i] < 1 || s.base_blocks[i] > 128)
      bad(where, key + ".base_blocks[" + std::to_string(i) + "]", "1..128", std::to_string(s.base_blocks[i]));
  if (s.head_block < 1 || s.head_block > 128) bad(where, key + ".head_block", "1..128", std::to_string(s.head_block));
}

nlohmann::json specJson(const DenseNetSpec& s) {
  return {{"growth", s.growth}, {"base_blocks", s.base_blocks}, {"head_block", s.head_block}};
}

template <typename T>
T get(const nlohmann::json& j, const std::string& key, const std::string& where) {
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(
        where + ": " + key + ": " +
        (j.contains(key) ? "wrong type (" + std::string(j.at(key).type_name()) + ")" : std::string("missing")));
  }
}

void rejectUnknown(const nlohmann::json& j, const std::vector<std::string>& known, const std::string& where) {
  if (!j.is_object()) throw std::invalid_argument(where + ": expected a JSON object, got " + j.type_name());
  for (const auto& [key, value] : j.items())
    if (std::find(known.begin(), known.end(), key) == known.end())
      throw std::invalid_argument(where + ": unknown key '" + key + "'");
}

DenseNetSpec specFromJson(const nlohmann::json& j, const std::string& where) {
  rejectUnknown(j, {"growth", "base_blocks", "head_block"}, where);
  DenseNetSpec s;
  s.growth = get<int>(j, "growth", where);
  s.base_blocks = get<std::array<int, 3>>(j, "base_blocks", where);
  s.head_block = get<int>(j, "head_block", where);
  return s;
}

}  // namespace

std::vector<std::string> DsgdConfig::names() { return {"dsgd-lite", "dsgd-a", "dsgd-b", "dsgd-c", "cpu-small"}; }

DsgdConfig DsgdConfig::named(const std::string& name) {
  DsgdConfig c;
  c.name = name;
  const DenseNetSpec lite = spec(32, 6, 12, 24, 16);  // DenseNet-121's blocks
  if (name == "dsgd-lite") {
    c.ggn = c.pgn = c.rgn = lite;
  } else if (name == "dsgd-a") {
    c.ggn = c.pgn = spec(32, 6, 12, 32, 32);
    c.rgn = lite;
  } else if (name == "dsgd-b") {
    c.ggn = c.pgn = spec(32, 6, 12, 48, 32);
    c.rgn = lite;
  } else if (name == "dsgd-c") {
    c.ggn = c.pgn = spec(48, 6, 12, 36, 24);
    c.rgn = lite;
  } else if (name == "cpu-small") {
    // Sized for <= 100 ms per frame on 2 CPU cores with all four networks (GGPN, GEN, PGN, RGN).
    c.input_size = 160;
    c.ggn = c.pgn = c.rgn = spec(12, 2, 3, 4, 2);
    c.srn_channels = 64;
    c.seg_channels = 32;
    c.pgn_up_channels = {64, 48, 32, 32};
  } else {
    std::string known;
    for (const auto& n : names()) known += " " + n;
    throw std::invalid_argument("unknown DSGD configuration '" + name + "'; known:" + known);
  }
  return c;
}

void DsgdConfig::validate(const std::string& where) const {
  if (input_size < 32 || input_size > 2048 || input_size % 32 != 0)
    bad(where, "input_size", "a multiple of 32 in 32..2048", std::to_string(input_size));
  if (!(crop_fraction > 0.05 && crop_fraction <= 1.0))
    bad(where, "crop_fraction", "in (0.05, 1]", std::to_string(crop_fraction));
  checkSpec(ggn, where, "ggn");
  checkSpec(pgn, where, "pgn");
  checkSpec(rgn, where, "rgn");
  if (bottleneck < 1 || bottleneck > 16) bad(where, "bottleneck", "1..16", std::to_string(bottleneck));
  if (!(compression > 0.0 && compression <= 1.0)) bad(where, "compression", "in (0, 1]", std::to_string(compression));
  if (angle_bins < 2 || angle_bins > 360) bad(where, "angle_bins", "2..360", std::to_string(angle_bins));
  if (regions < 1 || regions > 4096) bad(where, "regions", "1..4096", std::to_string(regions));
  if (roi_size < 1 || roi_size > 64) bad(where, "roi_size", "1..64", std::to_string(roi_size));
  if (roi_sampling < 1 || roi_sampling > 8) bad(where, "roi_sampling", "1..8", std::to_string(roi_sampling));
  if (srn_channels < 1) bad(where, "srn_channels", "> 0", std::to_string(srn_channels));
  if (seg_channels < 1) bad(where, "seg_channels", "> 0", std::to_string(seg_channels));
  if (anchor_scales.empty()) bad(where, "anchor_scales", "a non-empty list", "[]");
  for (size_t i = 0; i < anchor_scales.size(); ++i)
    if (!(anchor_scales[i] > 0.0 && anchor_scales[i] <= 2.0))
      bad(where, "anchor_scales[" + std::to_string(i) + "]", "in (0, 2]", std::to_string(anchor_scales[i]));
  if (anchor_ratios.empty()) bad(where, "anchor_ratios", "a non-empty list", "[]");
  for (size_t i = 0; i < anchor_ratios.size(); ++i)
    if (!(anchor_ratios[i] > 0.0 && anchor_ratios[i] < 100.0))
      bad(where, "anchor_ratios[" + std::to_string(i) + "]", "in (0, 100)", std::to_string(anchor_ratios[i]));
  if (!(rgn_threshold >= 0 && rgn_threshold <= 1))
    bad(where, "rgn_threshold", "in [0, 1]", std::to_string(rgn_threshold));
  if (!(pgn_threshold >= 0 && pgn_threshold <= 1))
    bad(where, "pgn_threshold", "in [0, 1]", std::to_string(pgn_threshold));
  if (pgn_up_channels.size() != 4)
    bad(where, "pgn_up_channels", "4 entries (stride 16 -> 1)", std::to_string(pgn_up_channels.size()) + " entries");
  for (size_t i = 0; i < pgn_up_channels.size(); ++i)
    if (pgn_up_channels[i] < 1)
      bad(where, "pgn_up_channels[" + std::to_string(i) + "]", "> 0", std::to_string(pgn_up_channels[i]));
  if (pgn_orientation != "bins" && pgn_orientation != "vector")
    bad(where, "pgn_orientation", "\"bins\" or \"vector\"", "\"" + pgn_orientation + "\"");
  for (int i = 0; i < 3; ++i) {
    if (!(stdev[i] > 0.0f) || !std::isfinite(stdev[i]))
      bad(where, "stdev[" + std::to_string(i) + "]", "> 0", std::to_string(stdev[i]));
    if (!std::isfinite(mean[i]))
      bad(where, "mean[" + std::to_string(i) + "]", "a finite number", std::to_string(mean[i]));
  }
}

std::string DsgdConfig::toJson() const {
  nlohmann::json j = {{"name", name},
                      {"input_size", input_size},
                      {"crop_fraction", crop_fraction},
                      {"ggn", specJson(ggn)},
                      {"pgn", specJson(pgn)},
                      {"rgn", specJson(rgn)},
                      {"bottleneck", bottleneck},
                      {"compression", compression},
                      {"angle_bins", angle_bins},
                      {"regions", regions},
                      {"roi_size", roi_size},
                      {"roi_sampling", roi_sampling},
                      {"srn_channels", srn_channels},
                      {"seg_channels", seg_channels},
                      {"anchor_scales", anchor_scales},
                      {"anchor_ratios", anchor_ratios},
                      {"pgn_up_channels", pgn_up_channels},
                      {"pgn_orientation", pgn_orientation},
                      {"mean", mean},
                      {"stdev", stdev},
                      {"rgn_threshold", rgn_threshold},
                      {"pgn_threshold", pgn_threshold}};
  return j.dump();
}

DsgdConfig DsgdConfig::fromJson(const std::string& text, const std::string& where) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(where + ": invalid JSON: " + e.what());
  }
  rejectUnknown(j, {"name",          "input_size",      "crop_fraction",   "ggn",          "pgn",
                    "rgn",           "bottleneck",      "compression",     "angle_bins",   "regions",
                    "roi_size",      "roi_sampling",    "srn_channels",    "seg_channels", "anchor_scales",
                    "anchor_ratios", "pgn_up_channels", "pgn_orientation", "mean",         "stdev",
                    "rgn_threshold", "pgn_threshold"},
                where);
  DsgdConfig c;
  c.name = get<std::string>(j, "name", where);
  c.input_size = get<int>(j, "input_size", where);
  // Optional: model files written before the crop was configurable used the largest square.
  if (j.contains("crop_fraction")) c.crop_fraction = get<double>(j, "crop_fraction", where);
  if (!j.contains("ggn") || !j.contains("pgn") || !j.contains("rgn"))
    throw std::invalid_argument(where + ": ggn/pgn/rgn: missing");
  c.ggn = specFromJson(j.at("ggn"), where + ": ggn");
  c.pgn = specFromJson(j.at("pgn"), where + ": pgn");
  c.rgn = specFromJson(j.at("rgn"), where + ": rgn");
  c.bottleneck = get<int>(j, "bottleneck", where);
  c.compression = get<double>(j, "compression", where);
  c.angle_bins = get<int>(j, "angle_bins", where);
  c.regions = get<int>(j, "regions", where);
  c.roi_size = get<int>(j, "roi_size", where);
  c.roi_sampling = get<int>(j, "roi_sampling", where);
  c.srn_channels = get<int>(j, "srn_channels", where);
  c.seg_channels = get<int>(j, "seg_channels", where);
  c.anchor_scales = get<std::vector<double>>(j, "anchor_scales", where);
  c.anchor_ratios = get<std::vector<double>>(j, "anchor_ratios", where);
  c.pgn_up_channels = get<std::vector<int>>(j, "pgn_up_channels", where);
  // Optional: model files written before the vector head existed use the paper's bins.
  if (j.contains("pgn_orientation")) c.pgn_orientation = get<std::string>(j, "pgn_orientation", where);
  c.mean = get<std::array<float, 3>>(j, "mean", where);
  c.stdev = get<std::array<float, 3>>(j, "stdev", where);
  // Optional: model files written before calibration carry the paper's thresholds.
  if (j.contains("rgn_threshold")) c.rgn_threshold = get<double>(j, "rgn_threshold", where);
  if (j.contains("pgn_threshold")) c.pgn_threshold = get<double>(j, "pgn_threshold", where);
  c.validate(where);
  return c;
}

std::pair<double, double> dsgdSelectionThresholds(const DsgdConfig& config, const DsgdOptions& options) {
  return {options.rgn_threshold.value_or(config.rgn_threshold), options.pgn_threshold.value_or(config.pgn_threshold)};
}

int dsgdCropSide(const DsgdConfig& config, int width, int height) {
  return std::max(1, static_cast<int>(std::lround(config.crop_fraction * std::min(width, height))));
}

std::string selectDsgdBranch(const std::vector<GraspRect>& ggn, const std::vector<GraspRect>& pgn,
                             const std::vector<GraspRect>& rgn, double rgn_threshold, double pgn_threshold) {
  // Strict inequalities: the paper selects a branch when its confidence *exceeds* the threshold.
  if (!rgn.empty() && rgn.front().confidence > rgn_threshold) return "rgn";
  if (!pgn.empty() && pgn.front().confidence > pgn_threshold) return "pgn";
  if (!ggn.empty()) return "ggn";
  // No global grasp (never the case for a DSGD model): fall back to the best of what remains.
  if (!pgn.empty() && (rgn.empty() || pgn.front().confidence >= rgn.front().confidence)) return "pgn";
  if (!rgn.empty()) return "rgn";
  return "";
}

namespace {
/// A grasp centre this close to an object region (pixels) still counts as on it: about a finger pad's length
/// at the benchmark cameras' distance, since a rectangle's centre may sit on a depth hole at the object's edge.
constexpr int kPlacementSearchRadiusPx = 15;
}  // namespace

int placementCheckedRank(const std::vector<GraspRect>& ranked, const ObjectRegions& regions, const DsgdOptions& o) {
  const int n = std::min(o.placement_candidates, int(ranked.size()));
  for (int i = 0; i < n; ++i) {
    const GraspPlacement p = regions.placement(ranked[size_t(i)].x, ranked[size_t(i)].y, kPlacementSearchRadiusPx);
    if (!p.on_object || p.elongation < o.placement_min_elongation || p.end_offset <= o.placement_max_end_offset)
      return i;
  }
  return 0;
}

bool placementCheckRuns(const DsgdOptions& o, const CameraIntrinsics& intrinsics) {
  return o.placement_candidates >= 2 && intrinsics.fx > 0 && intrinsics.fy > 0;
}

void applyPlacementCheck(DsgdResult& r, const ObjectRegions& regions, const DsgdOptions& o) {
  for (const auto& [list, rank] :
       {std::pair{&r.ggn, &r.ggn_checked_rank}, {&r.pgn, &r.pgn_checked_rank}, {&r.rgn, &r.rgn_checked_rank}})
    *rank = placementCheckedRank(*list, regions, o);
  if (r.selected_branch.empty()) return;
  const auto& [list, rank] = r.selected_branch == "rgn"   ? std::pair{&r.rgn, r.rgn_checked_rank}
                             : r.selected_branch == "pgn" ? std::pair{&r.pgn, r.pgn_checked_rank}
                                                          : std::pair{&r.ggn, r.ggn_checked_rank};
  r.selected_rank = rank;
  r.selected = (*list)[size_t(rank)];
}

std::vector<GraspRect> rankedDsgdGrasps(const DsgdResult& r) {
  std::vector<GraspRect> rest;
  for (const auto* list : {&r.rgn, &r.pgn, &r.ggn})
    for (size_t i = 0; i < list->size(); ++i)
      if (!(int(i) == r.selected_rank && (*list)[i].branch == r.selected_branch)) rest.push_back((*list)[i]);
  sortByConfidence(rest);
  std::vector<GraspRect> out;
  if (!r.selected_branch.empty()) out.push_back(r.selected);
  out.insert(out.end(), rest.begin(), rest.end());
  return out;
}

}  // namespace graspbench
