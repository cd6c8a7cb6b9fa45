// `graspbench detect`: runs a DSGD model on one RGB-D image and writes grasps.json and overlay.png.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>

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

void runDetect(const DetectArgs& a) {
  const cv::Mat rgb = readRgb(a.rgb);
  const cv::Mat depth = readDepth(a.depth);
  if (depth.size() != rgb.size())
    throw UsageError(a.depth + ": size " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
                     " differs from " + a.rgb + " (" + std::to_string(rgb.cols) + "x" + std::to_string(rgb.rows) + ")");
  RgbdImage image;
  image.rgb = rgb;
  image.depth = depth;
  image.intrinsics = readCamera(a.camera, rgb.size());

  DsgdModel model = [&] {
    try {
      return DsgdModel::load(a.model);
    } catch (const std::runtime_error& e) {
      throw UsageError(e.what());
    }
  }();
  const std::string config_name = model.config().name;
  DsgdOptions options;
  options.threads = a.threads;
  options.rgn_threshold = a.rgn_threshold;
  options.pgn_threshold = a.pgn_threshold;
  const auto [rgn_threshold, pgn_threshold] = dsgdSelectionThresholds(model.config(), options);
  if (a.crop_size > 0) options.crop_size = a.crop_size;
  DsgdResult result;
  std::vector<GraspRect> ranked;
  double ms = 0;
  try {
    DsgdDetector detector(std::move(model), options);
    const auto t0 = std::chrono::steady_clock::now();
    result = detector.detectAll(image);
    ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ranked = rankedDsgdGrasps(result);  // the order DsgdDetector::detect() gives a trial
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }

  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  if (ec) throw UsageError(a.out + ": --out: cannot create directory (" + ec.message() + ")");
  nlohmann::json j;
  j["model"] = a.model;
  j["config"] = config_name;
  j["image"] = {{"rgb", a.rgb}, {"depth", a.depth}, {"width", rgb.cols}, {"height", rgb.rows}};
  j["thresholds"] = {{"rgn", rgn_threshold}, {"pgn", pgn_threshold}};
  j["selected_branch"] = result.selected_branch;
  j["detect_ms"] = ms;
  j["grasps"] = nlohmann::json::array();
  for (size_t i = 0; i < ranked.size(); ++i) {
    auto g = graspRectToJson(ranked[i]);
    g["rank"] = i;
    g["selected"] = (i == 0 && !result.selected_branch.empty());
    j["grasps"].push_back(g);
  }
  for (const auto& [name, list] : {std::pair{"ggn", &result.ggn}, {"pgn", &result.pgn}, {"rgn", &result.rgn}}) {
    j["branches"][name] = nlohmann::json::array();
    for (const auto& g : *list) j["branches"][name].push_back(graspRectToJson(g));
  }
  const std::string json_path = (std::filesystem::path(a.out) / "grasps.json").string();
  std::ofstream out(json_path);
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error(json_path + ": write failed");

  // Overlay: each branch's best grasp in its colour (BGR), the selected one thicker with a white outline.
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
  const std::string png_path = (std::filesystem::path(a.out) / "overlay.png").string();
  if (!cv::imwrite(png_path, bgr)) throw std::runtime_error(png_path + ": write failed");
  std::cout << "selected " << (result.selected_branch.empty() ? "none" : result.selected_branch) << " grasp; "
            << ranked.size() << " candidates in " << cv::format("%.1f", ms) << " ms; wrote " << json_path << " and "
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
