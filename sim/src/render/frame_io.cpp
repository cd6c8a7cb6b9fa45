#include "graspbench/render/frame_io.hpp"

#include "graspbench/common/camera_file.hpp"
#include "graspbench/common/image_file.hpp"

#include <array>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <stdexcept>

namespace graspbench::sim {
namespace fs = std::filesystem;
namespace {

cv::Mat readImage(const fs::path& path, int flags, int expected_type, const PinholeCamera& camera) {
  if (!fs::exists(path)) throw std::runtime_error(path.string() + ": missing");
  cv::Mat image = cv::imread(path.string(), flags);
  if (image.empty()) throw std::runtime_error(path.string() + ": not a readable image");
  if (image.type() != expected_type)
    throw std::runtime_error(path.string() + ": unexpected pixel type (OpenCV type " + std::to_string(image.type()) +
                             ", expected " + std::to_string(expected_type) + ")");
  if (image.cols != camera.width || image.rows != camera.height)
    throw std::runtime_error(path.string() + ": size " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                             " differs from camera.json's " + std::to_string(camera.width) + "x" +
                             std::to_string(camera.height));
  return image;
}

void checkImage(const cv::Mat& image, int type, const PinholeCamera& camera, const char* name) {
  if (image.type() != type || image.cols != camera.width || image.rows != camera.height)
    throw std::invalid_argument(std::string("writeFrameSet: frame.") + name + ": expected " +
                                std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                                " of OpenCV type " + std::to_string(type) + ", got " + std::to_string(image.cols) +
                                "x" + std::to_string(image.rows) + " of type " + std::to_string(image.type()));
}

}  // namespace

nlohmann::json cameraToJson(const PinholeCamera& c) {
  CameraFile f{.width = c.width,
               .height = c.height,
               .fx = c.fx,
               .fy = c.fy,
               .cx = c.cx,
               .cy = c.cy,
               .near_m = c.near_m,
               .far_m = c.far_m,
               .world_from_camera = std::array<std::array<double, 4>, 4>{}};
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) (*f.world_from_camera)[r][k] = c.world_from_camera.matrix()(r, k);
  return cameraFileToJson(f);
}

PinholeCamera cameraFromJson(const nlohmann::json& j, const std::string& source) {
  const CameraFile f = cameraFileFromJson(j, source);
  PinholeCamera c;
  c.width = f.width, c.height = f.height, c.fx = f.fx, c.fy = f.fy, c.cx = f.cx, c.cy = f.cy;
  if (f.near_m) c.near_m = *f.near_m;
  if (f.far_m) c.far_m = *f.far_m;
  if (f.world_from_camera)
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 4; ++k) c.world_from_camera.matrix()(r, k) = (*f.world_from_camera)[r][k];
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  return c;
}

cv::Mat depthPreview(const cv::Mat& depth_m) {
  const cv::Mat valid = depth_m > 0.f;
  double lo = 0, hi = 0;
  cv::minMaxLoc(depth_m, &lo, &hi, nullptr, nullptr, valid);
  cv::Mat scaled;
  // Near → 255 (red in TURBO), far → 0 (blue).
  const double span = hi > lo ? hi - lo : 1.0;
  depth_m.convertTo(scaled, CV_8UC1, -255.0 / span, 255.0 * hi / span);
  cv::Mat preview;
  cv::applyColorMap(scaled, preview, cv::COLORMAP_TURBO);
  preview.setTo(cv::Scalar::all(0), ~valid);
  return preview;
}

void writeFrameSet(const std::string& dir, const Frame& frame) {
  frame.camera.validate();
  checkImage(frame.rgb, CV_8UC3, frame.camera, "rgb");
  checkImage(frame.depth, CV_32FC1, frame.camera, "depth");
  if (!frame.mask.empty()) checkImage(frame.mask, CV_16UC1, frame.camera, "mask");
  const fs::path root(dir);
  std::error_code ec;
  fs::create_directories(root, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create folder: " + ec.message());

  writeRgbImageFile(root / "rgb.png", frame.rgb);
  cv::Mat depth_mm;
  // convertTo rounds to nearest and saturates to [0, 65535]; NaN or negative become 0.
  frame.depth.convertTo(depth_mm, CV_16UC1, 1.0 / kDepthPngScaleM);
  writeImageFile(root / "depth.png", depth_mm);
  writeImageFile(root / "depth.tiff", frame.depth);
  if (!frame.mask.empty()) writeImageFile(root / "mask.png", frame.mask);
  writeImageFile(root / "depth_preview.png", depthPreview(frame.depth));

  const fs::path json_path = root / "camera.json";
  std::ofstream out(json_path);
  out << cameraToJson(frame.camera).dump(2) << "\n";
  out.close();
  if (!out) throw std::runtime_error(json_path.string() + ": cannot write");
}

Frame readFrameSet(const std::string& dir) {
  const fs::path root(dir);
  const fs::path json_path = root / "camera.json";
  std::ifstream in(json_path);
  if (!in) throw std::runtime_error(json_path.string() + ": missing or unreadable");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(json_path.string() + ": not valid JSON: " + e.what());
  }
  Frame frame;
  frame.camera = cameraFromJson(j, json_path.string());
  const cv::Mat bgr = readImage(root / "rgb.png", cv::IMREAD_COLOR, CV_8UC3, frame.camera);
  cv::cvtColor(bgr, frame.rgb, cv::COLOR_BGR2RGB);
  if (fs::exists(root / "depth.tiff")) {
    frame.depth = readImage(root / "depth.tiff", cv::IMREAD_UNCHANGED, CV_32FC1, frame.camera);
  } else if (fs::exists(root / "depth.png")) {
    const cv::Mat mm = readImage(root / "depth.png", cv::IMREAD_UNCHANGED, CV_16UC1, frame.camera);
    mm.convertTo(frame.depth, CV_32FC1, kDepthPngScaleM);
  } else {
    throw std::runtime_error((root / "depth.tiff").string() + " and " + (root / "depth.png").string() +
                             ": both missing");
  }
  if (fs::exists(root / "mask.png"))
    frame.mask = readImage(root / "mask.png", cv::IMREAD_UNCHANGED, CV_16UC1, frame.camera);
  return frame;
}

}  // namespace graspbench::sim
