// The `torchscript` detector: GG-CNN / GR-ConvNet-style quality, cos 2θ, sin 2θ and width maps from a
// TorchScript model, turned into ranked rectangles by peak finding with non-maximum suppression.
// saveTorchScriptModule builds such models from TorchScript source.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <torch/script.h>
#include <torch/torch.h>

#include "dsgd/preprocess.hpp"
#include "graspbench/common/cores.hpp"
#include "graspbench/detector/depth_fill.hpp"
#include "graspbench/detector/dsgd.hpp"  // saveTorchScriptModule
#include "graspbench/detector/torch_detectors.hpp"

namespace graspbench {
using dsgd::CropTransform;

struct TorchScriptDetector::Impl {
  std::string path;
  TorchScriptOptions opt;
  torch::jit::Module module;
};

TorchScriptDetector::TorchScriptDetector(const std::string& path, TorchScriptOptions o)
    : impl_(std::make_unique<Impl>()) {
  const std::string w = "torchscript: ";
  if (o.input != "depth" && o.input != "rgbd" && o.input != "rgb")
    throw std::invalid_argument(w + "input: expected depth, rgbd or rgb, got '" + o.input + "'");
  if (o.input_size < 8 || o.input_size > 4096)
    throw std::invalid_argument(w + "input_size: expected 8..4096, got " + std::to_string(o.input_size));
  if (!(o.width_scale > 0))
    throw std::invalid_argument(w + "width_scale: expected > 0, got " + std::to_string(o.width_scale));
  if (!(o.jaw_ratio > 0))
    throw std::invalid_argument(w + "jaw_ratio: expected > 0, got " + std::to_string(o.jaw_ratio));
  if (o.angle_sign != 1.0 && o.angle_sign != -1.0)
    throw std::invalid_argument(w + "angle_sign: expected 1 or -1, got " + std::to_string(o.angle_sign));
  if (!(o.blur_sigma >= 0))
    throw std::invalid_argument(w + "blur_sigma: expected >= 0, got " + std::to_string(o.blur_sigma));
  if (o.peak_radius < 0)
    throw std::invalid_argument(w + "peak_radius: expected >= 0, got " + std::to_string(o.peak_radius));
  if (o.max_grasps < 1)
    throw std::invalid_argument(w + "max_grasps: expected >= 1, got " + std::to_string(o.max_grasps));
  impl_->path = path;
  impl_->opt = o;
  try {
    impl_->module = torch::jit::load(path);
  } catch (const c10::Error& e) {
    const std::string what = e.what();
    throw std::runtime_error(path + ": cannot load TorchScript model (" + what.substr(0, what.find('\n')) + ")");
  }
  impl_->module.eval();
  torch::set_num_threads(threadsOrAllCores(o.threads));
  dsgd::limitBlasThreads();
}

TorchScriptDetector::~TorchScriptDetector() = default;

namespace {
cv::Mat toMat(const torch::Tensor& t) {
  auto c = t.to(torch::kCPU).to(torch::kFloat32).contiguous();
  return cv::Mat(int(c.size(-2)), int(c.size(-1)), CV_32FC1, c.data_ptr<float>()).clone();
}

/// The model's 1×C×S×S input from the crop `t` of `image`: the depth channel, then RGB, as o.input asks.
torch::Tensor modelInput(const RgbdImage& image, const CropTransform& t, const TorchScriptOptions& o) {
  const int s = o.input_size;
  std::vector<torch::Tensor> channels;
  if (o.input != "rgb") {
    // Missing depth (0 or NaN) is inpainted, as the GG-CNN pipeline feeds its network, so a hole reads as the
    // surface around it rather than as an object at the camera.
    cv::Mat d = inpaintMissingDepth(image.depth);
    cv::Mat crop = dsgd::applyCrop(d, t, s);
    crop -= cv::mean(crop)[0];
    cv::min(cv::max(crop, -1.0), 1.0, crop);
    channels.push_back(torch::from_blob(crop.data, {1, s, s}, torch::kFloat32).clone());
  }
  if (o.input != "depth") {
    cv::Mat crop = dsgd::applyCrop(image.rgb, t, s), f;
    crop.convertTo(f, CV_32FC3, 1.0 / 255.0);
    const cv::Scalar m = cv::mean(f);
    f -= cv::Scalar::all((m[0] + m[1] + m[2]) / 3.0);
    channels.push_back(torch::from_blob(f.data, {s, s, 3}, torch::kFloat32).permute({2, 0, 1}).clone());
  }
  return torch::cat(channels, 0).unsqueeze(0);
}

/// The model's four maps (quality, cos 2θ, sin 2θ, width) on `x` (1×C×s×s), from a tuple, a list or one 1×4×H×W
/// tensor. Throws std::runtime_error naming the model file when forward fails or its output is not four maps of one
/// size.
std::vector<torch::Tensor> outputMaps(torch::jit::Module& module, const torch::Tensor& x, int s,
                                      const std::string& path) {
  std::vector<torch::Tensor> maps;
  torch::NoGradGuard guard;
  c10::IValue out;
  try {
    out = module.forward({x});
  } catch (const std::exception& e) {
    const std::string what = e.what();
    throw std::runtime_error(path + ": forward failed on a 1x" + std::to_string(x.size(1)) + "x" + std::to_string(s) +
                             "x" + std::to_string(s) + " input (" + what.substr(0, what.find('\n')) + ")");
  }
  if (out.isTuple()) {
    for (const auto& e : out.toTuple()->elements())
      if (e.isTensor()) maps.push_back(e.toTensor());
  } else if (out.isList()) {
    for (const auto& e : out.toListRef())
      if (e.isTensor()) maps.push_back(e.toTensor());
  } else if (out.isTensor()) {
    auto y = out.toTensor();
    if (y.dim() == 4 && y.size(1) == 4)
      for (int i = 0; i < 4; ++i) maps.push_back(y.narrow(1, i, 1));
  }
  if (maps.size() != 4)
    throw std::runtime_error(path +
                             ": output: expected (quality, cos2θ, sin2θ, width) as 4 tensors or one 1x4xHxW tensor");
  for (size_t i = 0; i < 4; ++i)
    if (maps[i].dim() < 2 || maps[i].numel() != maps[i].size(-1) * maps[i].size(-2) ||
        maps[i].sizes() != maps[0].sizes())
      throw std::runtime_error(path + ": output " + std::to_string(i) + ": expected 1x1xHxW maps of one size");
  return maps;
}

/// Pixels of `q` equal to the maximum of their (2r+1)² neighbourhood and at least min_quality, best first (equal
/// qualities in raster order).
std::vector<std::pair<float, cv::Point>> qualityPeaks(const cv::Mat& q, int r, double min_quality) {
  cv::Mat dil;
  cv::dilate(q, dil, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * r + 1, 2 * r + 1)));
  std::vector<std::pair<float, cv::Point>> peaks;
  for (int yy = 0; yy < q.rows; ++yy)
    for (int xx = 0; xx < q.cols; ++xx) {
      const float v = q.at<float>(yy, xx);
      if (v >= dil.at<float>(yy, xx) && v >= min_quality) peaks.push_back({v, {xx, yy}});
    }
  std::stable_sort(peaks.begin(), peaks.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  return peaks;
}
}  // namespace

std::vector<GraspRect> TorchScriptDetector::detect(const RgbdImage& image) {
  const auto& o = impl_->opt;
  const int s = o.input_size;
  const bool want_depth = o.input != "rgb", want_rgb = o.input != "depth";
  if (want_depth && (image.depth.empty() || image.depth.type() != CV_32FC1))
    throw std::invalid_argument("torchscript: input '" + o.input + "' needs a CV_32FC1 depth image");
  if (want_rgb && (image.rgb.empty() || image.rgb.type() != CV_8UC3))
    throw std::invalid_argument("torchscript: input '" + o.input + "' needs a CV_8UC3 RGB image");
  const cv::Size size = want_depth ? image.depth.size() : image.rgb.size();
  const CropTransform t = dsgd::squareCrop(size.width, size.height, s, o.crop_size);

  const std::vector<torch::Tensor> maps = outputMaps(impl_->module, modelInput(image, t, o), s, impl_->path);
  cv::Mat q = toMat(maps[0]), cos2 = toMat(maps[1]), sin2 = toMat(maps[2]), width = toMat(maps[3]);
  const double cell = double(s) / q.cols;  // network pixels per map pixel
  if (o.blur_sigma > 0) cv::GaussianBlur(q, q, cv::Size(0, 0), o.blur_sigma);

  // Peaks, then greedy suppression of plateau duplicates closer than r.
  const int r = o.peak_radius;
  std::vector<GraspRect> out;
  std::vector<cv::Point> kept;
  for (const auto& [v, p] : qualityPeaks(q, r, o.min_quality)) {
    if (int(out.size()) >= o.max_grasps) break;
    bool close = false;
    for (const auto& k : kept) close |= (std::hypot(double(k.x - p.x), double(k.y - p.y)) <= r);
    if (close && r > 0) continue;
    kept.push_back(p);
    GraspRect g;
    g.x = (p.x + 0.5) * cell - 0.5;
    g.y = (p.y + 0.5) * cell - 0.5;
    g.angle = o.angle_sign * 0.5 * std::atan2(sin2.at<float>(p), cos2.at<float>(p));
    g.width = std::abs(width.at<float>(p)) * o.width_scale * cell;
    g.height = o.jaw_ratio * g.width;
    g.confidence = std::clamp(double(v), 0.0, 1.0);
    g.branch = "torchscript";
    out.push_back(t.toOriginal(g));
  }
  return out;
}

void saveTorchScriptModule(const std::string& path, const std::string& forward_source) {
  torch::jit::Module m("graspbench_model");
  try {
    m.define(forward_source);
  } catch (const std::exception& e) {  // c10::Error or torch::jit::ErrorReport
    const std::string what = e.what();
    throw std::invalid_argument("TorchScript source: " + what.substr(0, what.find('\n')));
  }
  try {
    m.save(path);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot write TorchScript module");
  }
}

}  // namespace graspbench
