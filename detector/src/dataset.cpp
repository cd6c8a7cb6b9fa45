#include "graspbench/detector/dataset.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <numbers>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace fs = std::filesystem;

namespace graspbench {
namespace {

// The whitespace of std::isspace and of stream extraction: a line trim() leaves non-empty has a token for
// splitBy(' ') (a lone vertical tab or form feed once gave an empty token list that was indexed).
constexpr const char* kWhitespace = " \t\r\n\v\f";

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(kWhitespace);
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(kWhitespace) - b + 1);
}

// Parses a whole token as a double ("nan" and "NaN" included); false when it is not a number.
bool parseDouble(const std::string& token, double& out) {
  const char* first = token.data();
  const char* last = first + token.size();
  if (first != last && *first == '+') ++first;
  const auto [end, ec] = std::from_chars(first, last, out);
  return ec == std::errc() && end == last;
}

std::string format(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
  return std::string(buf, end);
}

void emit(const WarningSink& warn, const std::string& message) {
  if (warn)
    warn(message);
  else
    std::cerr << "warning: " << message << '\n';
}

std::vector<std::string> splitBy(const std::string& line, char sep) {
  std::vector<std::string> out;
  if (sep == ' ') {
    std::istringstream in(line);
    for (std::string t; in >> t;) out.push_back(t);
  } else {
    std::string t;
    std::istringstream in(line);
    while (std::getline(in, t, sep)) out.push_back(trim(t));
  }
  return out;
}

WarningSink sinkFor(const DatasetReadOptions& options) {
  if (options.strict) return [](const std::string& m) { throw std::runtime_error(m); };
  return options.warn;
}

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::vector<fs::path> filesUnder(const fs::path& root) {
  if (!fs::is_directory(root)) throw std::runtime_error(root.string() + ": not a directory");
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(root, fs::directory_options::follow_directory_symlink))
    if (e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

void writeImages(const fs::path& rgb_path, const fs::path& depth_path, const cv::Mat& rgb, const cv::Mat& depth) {
  if (rgb.type() != CV_8UC3) throw std::invalid_argument(rgb_path.string() + ": rgb must be CV_8UC3");
  if (depth.type() != CV_32FC1) throw std::invalid_argument(depth_path.string() + ": depth must be CV_32FC1 metres");
  if (rgb.size() != depth.size()) throw std::invalid_argument(rgb_path.string() + ": rgb and depth sizes differ");
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  if (!cv::imwrite(rgb_path.string(), bgr)) throw std::runtime_error(rgb_path.string() + ": cannot write image");
  if (!cv::imwrite(depth_path.string(), depth)) throw std::runtime_error(depth_path.string() + ": cannot write image");
}

std::ofstream openForWrite(const fs::path& file) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error(file.string() + ": cannot open for writing");
  return out;
}

}  // namespace

// ------------------------------------------------------------------------------------------ conversions

cv::Mat axialToRange(const cv::Mat& axial, const CameraIntrinsics& k) {
  CV_Assert(axial.type() == CV_32FC1);
  cv::Mat out(axial.size(), CV_32F);
  for (int v = 0; v < axial.rows; ++v)
    for (int u = 0; u < axial.cols; ++u) {
      const double a = (u - k.cx) / k.fx, b = (v - k.cy) / k.fy;
      out.at<float>(v, u) = static_cast<float>(axial.at<float>(v, u) * std::sqrt(1.0 + a * a + b * b));
    }
  return out;
}

cv::Mat rangeToAxial(const cv::Mat& range, const CameraIntrinsics& k) {
  CV_Assert(range.type() == CV_32FC1);
  cv::Mat out(range.size(), CV_32F);
  for (int v = 0; v < range.rows; ++v)
    for (int u = 0; u < range.cols; ++u) {
      const double a = (u - k.cx) / k.fx, b = (v - k.cy) / k.fy;
      out.at<float>(v, u) = static_cast<float>(range.at<float>(v, u) / std::sqrt(1.0 + a * a + b * b));
    }
  return out;
}

// ------------------------------------------------------------------------------------ rectangle files

std::vector<GraspRect> readCornellRectangles(const fs::path& file, const WarningSink& warn) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  std::vector<GraspRect> out;
  std::array<std::array<double, 2>, 4> corners{};
  int filled = 0, line_no = 0, block_start = 0;
  bool has_nan = false;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (trim(line).empty()) continue;
    const auto tok = splitBy(line, ' ');
    double x = 0, y = 0;
    if (tok.size() != 2 || !parseDouble(tok[0], x) || !parseDouble(tok[1], y))
      throw std::runtime_error(file.string() + ":" + std::to_string(line_no) + ": expected two numbers 'x y', got '" +
                               trim(line) + "'");
    if (filled == 0) block_start = line_no, has_nan = false;
    has_nan |= !std::isfinite(x) || !std::isfinite(y);
    corners[filled++] = {x, y};
    if (filled == 4) {
      filled = 0;
      if (has_nan) {
        emit(warn, file.string() + ":" + std::to_string(block_start) + "-" + std::to_string(line_no) +
                       ": rectangle with a NaN corner skipped");
        continue;
      }
      out.push_back(GraspRect::fromCornellCorners(corners));
    }
  }
  if (filled != 0)
    throw std::runtime_error(file.string() + ":" + std::to_string(line_no) + ": incomplete rectangle (" +
                             std::to_string(filled) + " of 4 corner lines)");
  return out;
}

void writeCornellRectangles(const fs::path& file, const std::vector<GraspRect>& rects) {
  auto out = openForWrite(file);
  for (const auto& r : rects)
    for (const auto& p : r.cornellCorners()) out << format(p[0]) << ' ' << format(p[1]) << '\n';
  if (!out) throw std::runtime_error(file.string() + ": write failed");
}

std::vector<GraspRect> readJacquardGrasps(const fs::path& file, const WarningSink& warn) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  std::vector<GraspRect> out;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (trim(line).empty()) continue;
    const auto tok = splitBy(trim(line), ';');
    double v[5];
    bool ok = tok.size() == 5;
    for (std::size_t i = 0; ok && i < 5; ++i) ok = parseDouble(tok[i], v[i]);
    if (!ok)
      throw std::runtime_error(file.string() + ":" + std::to_string(line_no) +
                               ": expected five numbers 'x;y;theta;w;h', got '" + trim(line) + "'");
    if (!std::all_of(v, v + 5, [](double d) { return std::isfinite(d); })) {
      emit(warn, file.string() + ":" + std::to_string(line_no) + ": grasp with a NaN value skipped");
      continue;
    }
    GraspRect g;
    g.x = v[0];
    g.y = v[1];
    g.angle = v[2] * std::numbers::pi / 180.0;
    g.width = v[3];
    g.height = v[4];
    out.push_back(g);
  }
  return out;
}

// ---------------------------------------------------------------------------------------- point cloud

cv::Mat readCornellPointCloud(const fs::path& file, int width, int height) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  cv::Mat range(height, width, CV_32F, cv::Scalar(0));
  int line_no = 0;
  bool data = false;
  std::vector<std::string> fields;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto tok = splitBy(t, ' ');
    if (!data) {
      if (tok[0] == "FIELDS") fields.assign(tok.begin() + 1, tok.end());
      if (tok[0] == "DATA") {
        if (tok.size() < 2 || tok[1] != "ascii")
          throw std::runtime_error(file.string() + ":" + std::to_string(line_no) + ": DATA: expected ascii, got '" + t +
                                   "'");
        const std::vector<std::string> want = {"x", "y", "z", "rgb", "index"};
        if (fields != want) throw std::runtime_error(file.string() + ": FIELDS: expected 'x y z rgb index'");
        data = true;
      }
      continue;
    }
    double v[5];
    bool ok = tok.size() == 5;
    for (std::size_t i = 0; ok && i < 5; ++i) ok = parseDouble(tok[i], v[i]);
    if (!ok)
      throw std::runtime_error(file.string() + ":" + std::to_string(line_no) + ": expected 'x y z rgb index', got '" +
                               t + "'");
    const long index = std::lround(v[4]);
    if (index < 0 || index >= static_cast<long>(width) * height)
      throw std::runtime_error(file.string() + ":" + std::to_string(line_no) + ": index " + tok[4] + " outside a " +
                               std::to_string(width) + "x" + std::to_string(height) + " image");
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) continue;
    range.at<float>(static_cast<int>(index / width), static_cast<int>(index % width)) =
        static_cast<float>(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) / 1000.0);
  }
  if (!data) throw std::runtime_error(file.string() + ": no 'DATA ascii' header line");
  return range;
}

// -------------------------------------------------------------------------------------------- dataset

const GraspSample* Dataset::find(const std::string& id) const {
  auto it = std::lower_bound(samples.begin(), samples.end(), id,
                             [](const GraspSample& s, const std::string& key) { return s.id < key; });
  if (it != samples.end() && it->id == id) return &*it;
  for (const auto& s : samples)  // samples may have been reordered by subset()
    if (s.id == id) return &s;
  return nullptr;
}

Dataset Dataset::subset(const std::vector<std::string>& ids) const {
  Dataset out{format, root, {}};
  for (const auto& id : ids) {
    const GraspSample* s = find(id);
    if (!s) throw std::invalid_argument(root.string() + ": unknown sample id '" + id + "'");
    out.samples.push_back(*s);
  }
  return out;
}

cv::Mat Dataset::loadRgb(std::size_t index) const {
  const auto& s = samples.at(index);
  if (!fs::exists(s.rgb_path)) throw std::runtime_error(s.rgb_path.string() + ": missing colour image");
  cv::Mat bgr = cv::imread(s.rgb_path.string(), cv::IMREAD_COLOR);
  if (bgr.empty()) throw std::runtime_error(s.rgb_path.string() + ": cannot read image");
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

cv::Mat Dataset::loadDepth(std::size_t index) const {
  const auto& s = samples.at(index);
  if (s.depth_path.extension() == ".txt") {
    const cv::Mat rgb = loadRgb(index);
    return readCornellPointCloud(s.depth_path, rgb.cols, rgb.rows);
  }
  if (!fs::exists(s.depth_path)) throw std::runtime_error(s.depth_path.string() + ": missing depth file");
  cv::Mat depth = cv::imread(s.depth_path.string(), cv::IMREAD_UNCHANGED);
  if (depth.empty()) throw std::runtime_error(s.depth_path.string() + ": cannot read depth image");
  if (depth.channels() != 1)
    throw std::runtime_error(s.depth_path.string() + ": expected one channel, got " + std::to_string(depth.channels()));
  if (depth.depth() != CV_32F && depth.depth() != CV_64F)
    throw std::runtime_error(s.depth_path.string() + ": expected floating-point metres, got OpenCV depth " +
                             std::to_string(depth.depth()));
  depth.convertTo(depth, CV_32F);
  cv::patchNaNs(depth, 0.0);
  return depth;
}

cv::Mat Dataset::loadAxialDepth(std::size_t index, const CameraIntrinsics& intrinsics) const {
  cv::Mat d = loadDepth(index);
  return depthKind() == DepthKind::kRange ? rangeToAxial(d, intrinsics) : d;
}

RgbdImage Dataset::loadImage(std::size_t index, const CameraIntrinsics& intrinsics) const {
  RgbdImage image;
  image.rgb = loadRgb(index);
  image.intrinsics = intrinsics;
  image.intrinsics.width = image.rgb.cols;
  image.intrinsics.height = image.rgb.rows;
  image.depth = loadAxialDepth(index, image.intrinsics);
  if (image.depth.size() != image.rgb.size())
    throw std::runtime_error(samples[index].depth_path.string() + ": depth is " + std::to_string(image.depth.cols) +
                             "x" + std::to_string(image.depth.rows) + " but the colour image is " +
                             std::to_string(image.rgb.cols) + "x" + std::to_string(image.rgb.rows));
  return image;
}

std::vector<std::string> Dataset::objects() const {
  std::set<std::string> names;
  for (const auto& s : samples) names.insert(s.object);
  return {names.begin(), names.end()};
}

Dataset readCornell(const fs::path& root, const DatasetReadOptions& options) {
  const WarningSink warn = sinkFor(options);
  std::map<std::string, std::string> objects;
  const fs::path objects_file = root / "objects.json";
  if (fs::exists(objects_file)) {
    std::ifstream in(objects_file);
    nlohmann::json j;
    try {
      in >> j;
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(objects_file.string() + ": invalid JSON: " + e.what());
    }
    if (!j.is_object()) throw std::runtime_error(objects_file.string() + ": expected an object {\"pcdNNNN\": name}");
    for (const auto& [id, name] : j.items()) {
      if (!name.is_string())
        throw std::runtime_error(objects_file.string() + ": " + id + ": expected a string, got " + name.dump());
      objects[id] = name.get<std::string>();
    }
  }
  Dataset ds{DatasetFormat::kCornell, root, {}};
  static const std::regex rgb_name(R"(pcd(\d{4})r\.png)");
  bool warned_objects = false;
  std::set<std::string> seen;
  for (const auto& file : filesUnder(root)) {
    std::smatch m;
    const std::string name = file.filename().string();
    if (!std::regex_match(name, m, rgb_name)) continue;
    GraspSample s;
    s.id = "pcd" + m[1].str();
    const fs::path dir = file.parent_path();
    s.rgb_path = file;
    const fs::path cpos = dir / (s.id + "cpos.txt"), cneg = dir / (s.id + "cneg.txt");
    const fs::path tiff = dir / (s.id + "d.tiff"), cloud = dir / (s.id + ".txt");
    if (fs::exists(cloud)) s.point_cloud_path = cloud;
    if (fs::exists(tiff)) {
      s.depth_path = tiff;
    } else if (options.depth_from_point_cloud && fs::exists(cloud)) {
      s.depth_path = cloud;
    } else {
      emit(warn, tiff.string() + ": missing depth file; sample " + s.id + " skipped");
      continue;
    }
    if (!fs::exists(cpos)) {
      emit(warn, cpos.string() + ": missing rectangle file; sample " + s.id + " skipped");
      continue;
    }
    s.positives = readCornellRectangles(cpos, warn);
    if (fs::exists(cneg)) s.negatives = readCornellRectangles(cneg, warn);
    if (auto it = objects.find(s.id); it != objects.end()) {
      s.object = it->second;
    } else {
      s.object = s.id;
      if (!warned_objects) {
        emit(warn, objects_file.string() + ": no object name for " + s.id +
                       " (and possibly others); such images count as their own objects");
        warned_objects = true;
      }
    }
    if (!seen.insert(s.id).second) throw std::runtime_error(file.string() + ": duplicate sample id " + s.id);
    ds.samples.push_back(std::move(s));
  }
  std::sort(ds.samples.begin(), ds.samples.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return ds;
}

Dataset readJacquard(const fs::path& root, const DatasetReadOptions& options) {
  const WarningSink warn = sinkFor(options);
  Dataset ds{DatasetFormat::kJacquard, root, {}};
  const std::string tail = "_grasps.txt";
  std::set<std::string> seen;
  for (const auto& file : filesUnder(root)) {
    const std::string name = file.filename().string();
    if (!endsWith(name, tail)) continue;
    GraspSample s;
    s.id = name.substr(0, name.size() - tail.size());
    const fs::path dir = file.parent_path();
    s.rgb_path = dir / (s.id + "_RGB.png");
    s.depth_path = dir / (s.id + "_perfect_depth.tiff");
    s.object = dir.filename().string();
    if (!fs::exists(s.rgb_path)) {
      emit(warn, s.rgb_path.string() + ": missing colour image; sample " + s.id + " skipped");
      continue;
    }
    if (!fs::exists(s.depth_path)) {
      emit(warn, s.depth_path.string() + ": missing depth file; sample " + s.id + " skipped");
      continue;
    }
    s.positives = readJacquardGrasps(file, warn);
    if (!seen.insert(s.id).second) throw std::runtime_error(file.string() + ": duplicate sample id " + s.id);
    ds.samples.push_back(std::move(s));
  }
  std::sort(ds.samples.begin(), ds.samples.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return ds;
}

Dataset readDataset(const fs::path& root, const DatasetReadOptions& options) {
  Dataset c = readCornell(root, options);
  if (!c.samples.empty()) return c;
  Dataset j = readJacquard(root, options);
  if (!j.samples.empty()) return j;
  throw std::runtime_error(root.string() + ": no Cornell (pcdNNNNr.png) or Jacquard (*_grasps.txt) samples found");
}

// ---------------------------------------------------------------------------------------------- writers

CornellWriter::CornellWriter(fs::path root, CornellWriteOptions options) : root_(std::move(root)), options_(options) {
  fs::create_directories(root_);
}

CornellWriter::~CornellWriter() {
  if (finished_) return;
  try {
    finish();
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
  }
}

void CornellWriter::add(int number, const cv::Mat& rgb, const cv::Mat& depth, const CameraIntrinsics& k,
                        const std::vector<GraspRect>& positives, const std::vector<GraspRect>& negatives,
                        const std::string& object) {
  if (number < 0 || number > 9999)
    throw std::invalid_argument(root_.string() + ": Cornell sample number must be in [0, 9999], got " +
                                std::to_string(number));
  char id[16], folder[8];
  std::snprintf(id, sizeof id, "pcd%04d", number);
  std::snprintf(folder, sizeof folder, "%02d", number / 100);
  const fs::path dir = root_ / folder;
  fs::create_directories(dir);
  writeImages(dir / (std::string(id) + "r.png"), dir / (std::string(id) + "d.tiff"), rgb, axialToRange(depth, k));
  writeCornellRectangles(dir / (std::string(id) + "cpos.txt"), positives);
  writeCornellRectangles(dir / (std::string(id) + "cneg.txt"), negatives);
  if (options_.write_point_cloud) {
    std::ostringstream body;
    std::size_t points = 0;
    for (int v = 0; v < depth.rows; ++v)
      for (int u = 0; u < depth.cols; ++u) {
        const float z = depth.at<float>(v, u);
        if (!(z > 0 && std::isfinite(z))) continue;
        const double zm = 1000.0 * z;  // millimetres, as in Cornell's files
        const cv::Vec3b c = rgb.at<cv::Vec3b>(v, u);
        const std::uint32_t packed = (std::uint32_t(c[0]) << 16) | (std::uint32_t(c[1]) << 8) | c[2];
        float rgbf;
        std::memcpy(&rgbf, &packed, sizeof rgbf);  // PCL packs 0x00RRGGBB into a float's bits
        body << format((u - k.cx) / k.fx * zm) << ' ' << format((v - k.cy) / k.fy * zm) << ' ' << format(zm) << ' '
             << format(rgbf) << ' ' << (v * depth.cols + u) << '\n';
        ++points;
      }
    const fs::path cloud = dir / (std::string(id) + ".txt");
    auto out = openForWrite(cloud);
    out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z rgb index\nSIZE 4 4 4 4 4\n"
           "TYPE F F F F U\nCOUNT 1 1 1 1 1\nWIDTH "
        << points << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points << "\nDATA ascii\n"
        << body.str();
    if (!out) throw std::runtime_error(cloud.string() + ": write failed");
  }
  objects_[id] = object;
}

void CornellWriter::finish() {
  finished_ = true;
  const fs::path file = root_ / "objects.json";
  nlohmann::json j(objects_);
  auto out = openForWrite(file);
  out << j.dump(1) << '\n';
  if (!out) throw std::runtime_error(file.string() + ": write failed");
}

void writeJacquardSample(const fs::path& root, const std::string& object, int scene, const cv::Mat& rgb,
                         const cv::Mat& depth, const std::vector<GraspRect>& grasps) {
  if (object.empty() || object.find_first_of("/\\_") != std::string::npos)
    throw std::invalid_argument(
        root.string() + ": Jacquard object name must be non-empty without '/', '\\' or '_', got '" + object + "'");
  const fs::path dir = root / object;
  fs::create_directories(dir);
  const std::string prefix = std::to_string(scene) + "_" + object;
  writeImages(dir / (prefix + "_RGB.png"), dir / (prefix + "_perfect_depth.tiff"), rgb, depth);
  auto out = openForWrite(dir / (prefix + "_grasps.txt"));
  for (const auto& g : grasps)
    out << format(g.x) << ';' << format(g.y) << ';' << format(g.angle * 180.0 / std::numbers::pi) << ';'
        << format(g.width) << ';' << format(g.height) << '\n';
  if (!out) throw std::runtime_error((dir / (prefix + "_grasps.txt")).string() + ": write failed");
}

// ----------------------------------------------------------------------------------------------- splits

Splits makeSplits(const Dataset& dataset, const SplitOptions& options) {
  if (options.fractions.empty()) throw std::invalid_argument("splits: fractions: expected at least one split");
  double total = 0;
  for (const auto& [name, f] : options.fractions) {
    if (!(f > 0)) throw std::invalid_argument("splits: fractions." + name + ": expected > 0, got " + format(f));
    total += f;
  }
  if (std::abs(total - 1.0) > 1e-9)
    throw std::invalid_argument("splits: fractions: expected a sum of 1, got " + format(total));

  // Units: images or objects, sorted so the result does not depend on directory order.
  std::map<std::string, std::vector<std::string>> members;
  for (const auto& s : dataset.samples) members[options.kind == SplitKind::kObject ? s.object : s.id].push_back(s.id);
  std::vector<std::string> units;
  for (const auto& [unit, ids] : members) units.push_back(unit);
  std::mt19937_64 rng(options.seed);
  for (std::size_t i = units.size(); i > 1; --i) std::swap(units[i - 1], units[rng() % i]);

  Splits out{options, {}};
  double cumulative = 0;
  std::size_t begin = 0;
  for (std::size_t k = 0; k < options.fractions.size(); ++k) {
    cumulative += options.fractions[k].second;
    const std::size_t end =
        k + 1 == options.fractions.size()
            ? units.size()
            : std::min(units.size(), static_cast<std::size_t>(std::llround(cumulative * units.size())));
    auto& ids = out.ids[options.fractions[k].first];
    for (std::size_t i = begin; i < end; ++i) ids.insert(ids.end(), members[units[i]].begin(), members[units[i]].end());
    std::sort(ids.begin(), ids.end());
    begin = std::max(begin, end);
  }
  return out;
}

void writeSplits(const fs::path& file, const Splits& splits) {
  nlohmann::json j;
  j["kind"] = splits.options.kind == SplitKind::kObject ? "object" : "image";
  j["seed"] = splits.options.seed;
  j["fractions"] = nlohmann::json::array();
  for (const auto& [name, f] : splits.options.fractions) j["fractions"].push_back({name, f});
  j["splits"] = splits.ids;
  auto out = openForWrite(file);
  out << j.dump(1) << '\n';
  if (!out) throw std::runtime_error(file.string() + ": write failed");
}

Splits readSplits(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(file.string() + ": invalid JSON: " + e.what());
  }
  const auto need = [&](const char* key) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(key)) throw std::runtime_error(file.string() + ": " + key + ": missing");
    return j[key];
  };
  Splits s;
  const auto& kind = need("kind");
  if (kind == "image")
    s.options.kind = SplitKind::kImage;
  else if (kind == "object")
    s.options.kind = SplitKind::kObject;
  else
    throw std::runtime_error(file.string() + ": kind: expected \"image\" or \"object\", got " + kind.dump());
  const auto& seed = need("seed");
  if (!seed.is_number_unsigned())
    throw std::runtime_error(file.string() + ": seed: expected an unsigned integer, got " + seed.dump());
  s.options.seed = seed.get<unsigned long long>();
  s.options.fractions.clear();
  const auto& fr = need("fractions");
  if (!fr.is_array()) throw std::runtime_error(file.string() + ": fractions: expected an array, got " + fr.dump());
  for (std::size_t i = 0; i < fr.size(); ++i) {
    const auto& e = fr[i];
    if (!e.is_array() || e.size() != 2 || !e[0].is_string() || !e[1].is_number())
      throw std::runtime_error(file.string() + ": fractions[" + std::to_string(i) +
                               "]: expected [name, fraction], got " + e.dump());
    s.options.fractions.emplace_back(e[0].get<std::string>(), e[1].get<double>());
  }
  const auto& sp = need("splits");
  if (!sp.is_object()) throw std::runtime_error(file.string() + ": splits: expected an object, got " + sp.dump());
  for (const auto& [name, ids] : sp.items()) {
    if (!ids.is_array()) throw std::runtime_error(file.string() + ": splits." + name + ": expected an array of ids");
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (!ids[i].is_string())
        throw std::runtime_error(file.string() + ": splits." + name + "[" + std::to_string(i) +
                                 "]: expected a string, got " + ids[i].dump());
      s.ids[name].push_back(ids[i].get<std::string>());
    }
  }
  return s;
}

Dataset datasetSplit(const Dataset& dataset, const std::string& split) {
  if (split == "all") return dataset;
  const fs::path file = dataset.root / "splits.json";
  if (!fs::exists(file))
    throw std::invalid_argument(file.string() + ": not found (needed for split '" + split +
                                "'; use split 'all' for every image)");
  Splits s;
  try {
    s = readSplits(file);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
  auto it = s.ids.find(split);
  if (it == s.ids.end()) {
    std::string known;
    for (const auto& [name, ids] : s.ids) known += (known.empty() ? "" : ", ") + name;
    throw std::invalid_argument(file.string() + ": split '" + split + "' not found (known: " + known + ", or 'all')");
  }
  try {
    return dataset.subset(it->second);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(file.string() + ": split '" + split + "': " + e.what());
  }
}

}  // namespace graspbench
