// `graspbench detect`: runs a DSGD model on one RGB-D image and writes grasps.json and overlay.png.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <tuple>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "commands.hpp"
#include "graspbench/detector/dsgd.hpp"
#include "graspbench/detector/grasp_rect_json.hpp"
#include "graspbench/render/frame_io.hpp"

namespace graspbench::cli {
namespace {

struct DetectArgs {
  std::string model, rgb, depth, camera, out;
  int threads = 0;
  std::optional<double> rgn_threshold, pgn_threshold;  // unset: the model's
  int crop_size = 0;                                   // 0 = the largest centred square
};

cv::Mat readRgb(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw UsageError(path + ": --rgb: no such file");
  cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty()) throw UsageError(path + ": --rgb: not a readable image");
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

/// 16-bit PNG in millimetres or float32 TIFF in metres -> CV_32FC1 metres.
cv::Mat readDepth(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw UsageError(path + ": --depth: no such file");
  cv::Mat raw = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
  if (raw.empty()) throw UsageError(path + ": --depth: not a readable image");
  cv::Mat m;
  if (raw.type() == CV_16UC1)
    raw.convertTo(m, CV_32FC1, 0.001);
  else if (raw.type() == CV_32FC1)
    m = raw;
  else
    throw UsageError(path +
                     ": --depth: expected a 16-bit PNG (millimetres) or a float32 TIFF (metres), got OpenCV type " +
                     std::to_string(raw.type()));
  return m;
}

CameraIntrinsics readCamera(const std::string& path, cv::Size size) {
  CameraIntrinsics k;
  k.width = size.width, k.height = size.height;
  k.cx = (size.width - 1) / 2.0, k.cy = (size.height - 1) / 2.0;
  if (path.empty()) return k;
  std::ifstream in(path);
  if (!in) throw UsageError(path + ": --camera: cannot open");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(path + ": invalid JSON: " + e.what());
  }
  sim::PinholeCamera cam;
  try {
    cam = sim::cameraFromJson(j, path);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (cam.width != size.width || cam.height != size.height)
    throw UsageError(path + ": width/height: expected the image size " + std::to_string(size.width) + "x" +
                     std::to_string(size.height) + ", got " + std::to_string(cam.width) + "x" +
                     std::to_string(cam.height));
  k.fx = cam.fx, k.fy = cam.fy, k.cx = cam.cx, k.cy = cam.cy;
  return k;
}

void drawGrasp(cv::Mat& bgr, const GraspRect& g, const cv::Scalar& colour, int thickness) {
  const auto c = g.corners();
  auto pt = [&](int i) {
    return cv::Point(int(std::lround(c[size_t(i)][0] * 16)), int(std::lround(c[size_t(i)][1] * 16)));
  };
  // Jaw edges (0-1, 2-3) thick, opening edges (1-2, 3-0) thin.
  cv::line(bgr, pt(0), pt(1), colour, thickness + 1, cv::LINE_AA, 4);
  cv::line(bgr, pt(2), pt(3), colour, thickness + 1, cv::LINE_AA, 4);
  cv::line(bgr, pt(1), pt(2), colour, std::max(1, thickness - 1), cv::LINE_AA, 4);
  cv::line(bgr, pt(3), pt(0), colour, std::max(1, thickness - 1), cv::LINE_AA, 4);
}

/// --rgb, --depth and --camera as one image; the depth must have the colour image's size.
RgbdImage readImage(const DetectArgs& a) {
  const cv::Mat rgb = readRgb(a.rgb);
  const cv::Mat depth = readDepth(a.depth);
  if (depth.size() != rgb.size())
    throw UsageError(a.depth + ": size " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
                     " differs from " + a.rgb + " (" + std::to_string(rgb.cols) + "x" + std::to_string(rgb.rows) + ")");
  RgbdImage image;
  image.rgb = rgb;
  image.depth = depth;
  image.intrinsics = readCamera(a.camera, rgb.size());
  return image;
}

/// What one run of the model on the image gave, and with which settings.
struct Detection {
  std::string config_name;
  double rgn_threshold = 0, pgn_threshold = 0;  // the selection thresholds in effect
  DsgdResult result;
  std::vector<GraspRect> ranked;  // the order DsgdDetector::detect() gives a trial
  double ms = 0;                  // detectAll's wall time
};

Detection detect(const DetectArgs& a, const RgbdImage& image) {
  DsgdModel model = [&] {
    try {
      return DsgdModel::load(a.model);
    } catch (const std::runtime_error& e) {
      throw UsageError(e.what());
    }
  }();
  Detection d;
  d.config_name = model.config().name;
  DsgdOptions options;
  options.threads = a.threads;
  options.rgn_threshold = a.rgn_threshold;
  options.pgn_threshold = a.pgn_threshold;
  std::tie(d.rgn_threshold, d.pgn_threshold) = dsgdSelectionThresholds(model.config(), options);
  if (a.crop_size > 0) options.crop_size = a.crop_size;
  try {
    DsgdDetector detector(std::move(model), options);
    const auto t0 = std::chrono::steady_clock::now();
    d.result = detector.detectAll(image);
    d.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    d.ranked = rankedDsgdGrasps(d.result);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return d;
}

/// OUT/grasps.json: the settings, the ranked grasps and each branch's list; returns its path.
std::string writeGraspsJson(const DetectArgs& a, const cv::Mat& rgb, const Detection& d) {
  nlohmann::json j;
  j["model"] = a.model;
  j["config"] = d.config_name;
  j["image"] = {{"rgb", a.rgb}, {"depth", a.depth}, {"width", rgb.cols}, {"height", rgb.rows}};
  j["thresholds"] = {{"rgn", d.rgn_threshold}, {"pgn", d.pgn_threshold}};
  j["selected_branch"] = d.result.selected_branch;
  j["detect_ms"] = d.ms;
  j["grasps"] = nlohmann::json::array();
  for (size_t i = 0; i < d.ranked.size(); ++i) {
    auto g = graspRectToJson(d.ranked[i]);
    g["rank"] = i;
    g["selected"] = (i == 0 && !d.result.selected_branch.empty());
    j["grasps"].push_back(g);
  }
  const DsgdResult& result = d.result;
  for (const auto& [name, list] : {std::pair{"ggn", &result.ggn}, {"pgn", &result.pgn}, {"rgn", &result.rgn}}) {
    j["branches"][name] = nlohmann::json::array();
    for (const auto& g : *list) j["branches"][name].push_back(graspRectToJson(g));
  }
  const std::string json_path = (std::filesystem::path(a.out) / "grasps.json").string();
  std::ofstream out(json_path);
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error(json_path + ": write failed");
  return json_path;
}

/// OUT/overlay.png: each branch's best grasp in its colour (BGR), the selected one thicker with a white
/// outline, and each branch's top confidence; returns its path.
std::string writeOverlay(const std::string& out_dir, const cv::Mat& rgb, const DsgdResult& result) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  const std::map<std::string, cv::Scalar> colours{{"ggn", {255, 128, 0}}, {"pgn", {0, 200, 0}}, {"rgn", {0, 0, 255}}};
  for (const auto& [name, list] : {std::pair{"ggn", &result.ggn}, {"pgn", &result.pgn}, {"rgn", &result.rgn}})
    if (!list->empty() && name != result.selected_branch) drawGrasp(bgr, list->front(), colours.at(name), 1);
  if (!result.selected_branch.empty()) {
    drawGrasp(bgr, result.selected, cv::Scalar(255, 255, 255), 4);
    drawGrasp(bgr, result.selected, colours.at(result.selected_branch), 2);
  }
  int y = 16;
  for (const auto& [name, list] : {std::pair{"ggn", &result.ggn}, {"pgn", &result.pgn}, {"rgn", &result.rgn}}) {
    const std::string text = std::string(name) +
                             (list->empty() ? " -" : " " + cv::format("%.3f", list->front().confidence)) +
                             (name == result.selected_branch ? " (selected)" : "");
    cv::putText(bgr, text, {6, y}, cv::FONT_HERSHEY_SIMPLEX, 0.45, colours.at(name), 1, cv::LINE_AA);
    y += 16;
  }
  const std::string png_path = (std::filesystem::path(out_dir) / "overlay.png").string();
  if (!cv::imwrite(png_path, bgr)) throw std::runtime_error(png_path + ": write failed");
  return png_path;
}

void runDetect(const DetectArgs& a) {
  const RgbdImage image = readImage(a);
  const Detection d = detect(a, image);
  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  if (ec) throw UsageError(a.out + ": --out: cannot create directory (" + ec.message() + ")");
  const std::string json_path = writeGraspsJson(a, image.rgb, d);
  const std::string png_path = writeOverlay(a.out, image.rgb, d.result);
  std::cout << "selected " << (d.result.selected_branch.empty() ? "none" : d.result.selected_branch) << " grasp; "
            << d.ranked.size() << " candidates in " << cv::format("%.1f", d.ms) << " ms; wrote " << json_path << " and "
            << png_path << "\n";
}

}  // namespace

void addDetectCommand(CLI::App& app) {
  auto args = std::make_shared<DetectArgs>();
  auto* cmd = app.add_subcommand("detect", "Run a DSGD model on one RGB-D image; write grasps.json and overlay.png");
  cmd->add_option("--model", args->model, "DSGD model file (docs/dsgd.md)")->required();
  cmd->add_option("--rgb", args->rgb, "RGB image (PNG/JPEG)")->required();
  cmd->add_option("--depth", args->depth, "Depth: 16-bit PNG in millimetres or float32 TIFF in metres")->required();
  cmd->add_option("--camera", args->camera, "camera.json as written by `graspbench render` (optional)");
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_option("--threads", args->threads, "Intra-op threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--rgn-threshold", args->rgn_threshold,
                  "δ_rgn: select the RGN grasp above this confidence (default: the model's)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--pgn-threshold", args->pgn_threshold,
                  "δ_pgn: else the PGN grasp above this confidence (default: the model's)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--crop-size", args->crop_size, "Side of the centred square crop, pixels (0 = the largest)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args] { runDetect(*args); });
}

}  // namespace graspbench::cli
