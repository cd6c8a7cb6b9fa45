// RGD input construction and the square crop shared by the torch detectors.
#include "dsgd/preprocess.hpp"

#include <dlfcn.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "graspbench/detector/depth_fill.hpp"
#include "graspbench/detector/dsgd.hpp"

namespace graspbench {

cv::Mat makeRgdImage(const cv::Mat& rgb, const cv::Mat& depth_m) {
  if (rgb.empty() || rgb.type() != CV_8UC3)
    throw std::invalid_argument("makeRgdImage: rgb: expected a non-empty CV_8UC3 image, got type " +
                                std::to_string(rgb.type()));
  if (depth_m.type() != CV_32FC1 || depth_m.size() != rgb.size())
    throw std::invalid_argument("makeRgdImage: depth: expected CV_32FC1 of " + std::to_string(rgb.cols) + "x" +
                                std::to_string(rgb.rows) + ", got type " + std::to_string(depth_m.type()) + " of " +
                                std::to_string(depth_m.cols) + "x" + std::to_string(depth_m.rows));
  // Holes (shadows, edge dropouts) are filled first: the networks see a dense depth map, as GG-CNN's pipeline
  // gives its network, instead of holes that would read as the farthest depth.
  const cv::Mat dense = inpaintMissingDepth(depth_m);
  cv::Mat valid = dense > 0.0f;
  cv::Mat blue(depth_m.size(), CV_8UC1, cv::Scalar(255));
  if (cv::countNonZero(valid) > 0) {
    double lo = 0, hi = 0;
    cv::minMaxLoc(dense, &lo, &hi, nullptr, nullptr, valid);
    const double range = hi - lo;
    cv::Mat scaled;
    // Near = 0, far = 255; a flat image maps to 0.
    dense.convertTo(scaled, CV_8UC1, range > 0 ? 255.0 / range : 0.0, range > 0 ? -lo * 255.0 / range : 0.0);
    scaled.copyTo(blue, valid);
  }
  std::vector<cv::Mat> ch;
  cv::split(rgb, ch);
  ch[2] = blue;  // RGB order: channel 2 is blue
  cv::Mat out;
  cv::merge(ch, out);
  return out;
}

namespace dsgd {

GraspRect CropTransform::toOriginal(GraspRect r) const {
  r.x = offset_x + r.x * scale;
  r.y = offset_y + r.y * scale;
  r.width *= scale;
  r.height *= scale;
  return r;
}

GraspRect CropTransform::toNetwork(GraspRect r) const {
  r.x = (r.x - offset_x) / scale;
  r.y = (r.y - offset_y) / scale;
  r.width /= scale;
  r.height /= scale;
  return r;
}

CropTransform squareCrop(int width, int height, int input_size, std::optional<int> crop_size) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("image: empty (" + std::to_string(width) + "x" + std::to_string(height) + ")");
  const int side = crop_size.value_or(std::min(width, height));
  if (side <= 0 || side > std::min(width, height))
    throw std::invalid_argument("crop_size: expected 1.." + std::to_string(std::min(width, height)) + " for a " +
                                std::to_string(width) + "x" + std::to_string(height) + " image, got " +
                                std::to_string(side));
  CropTransform t;
  t.scale = double(side) / input_size;
  // Pixel centres: network pixel i covers original [x0 + i·s, x0 + (i+1)·s); its centre maps to
  // x0 + (i + 0.5)·s − 0.5 in original pixel-centre coordinates.
  const int x0 = (width - side) / 2, y0 = (height - side) / 2;
  t.offset_x = x0 + 0.5 * t.scale - 0.5;
  t.offset_y = y0 + 0.5 * t.scale - 0.5;
  return t;
}

cv::Mat applyCrop(const cv::Mat& image, const CropTransform& t, int input_size, bool nearest) {
  const int side = int(std::lround(t.scale * input_size));
  const int x0 = int(std::lround(t.offset_x - 0.5 * t.scale + 0.5));
  const int y0 = int(std::lround(t.offset_y - 0.5 * t.scale + 0.5));
  cv::Mat roi = image(cv::Rect(x0, y0, side, side));
  cv::Mat out;
  const int interp = nearest ? cv::INTER_NEAREST : (side > input_size ? cv::INTER_AREA : cv::INTER_LINEAR);
  cv::resize(roi, out, cv::Size(input_size, input_size), 0, 0, interp);
  return out;
}

bool limitBlasThreads() {
  using SetThreads = void (*)(int);
  auto* fn = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (fn == nullptr) return false;
  fn(1);
  return true;
}

}  // namespace dsgd
}  // namespace graspbench
