#pragma once
// Grasp datasets on disk: the Cornell and Jacquard layouts (read and write), a Dataset type with lazy
// image loading, and reproducible image-wise / object-wise splits stored in `splits.json`.
// docs/datasets.md describes both formats and the splits file with worked examples.

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "graspbench/detector/detector.hpp"
#include "graspbench/detector/grasp_rect.hpp"

namespace graspbench {

enum class DatasetFormat { kCornell, kJacquard };

/// What a depth file's values measure.
enum class DepthKind {
  /// Distance along the optical axis (z), metres: Jacquard's `*_perfect_depth.tiff`, RgbdImage::depth.
  kAxial,
  /// Euclidean distance from the camera centre, metres: Cornell's `pcdNNNNd.tiff` as the public GG-CNN /
  /// GR-ConvNet tools derive it from the point cloud (sqrt(x² + y² + z²) / 1000 of the millimetre points).
  kRange,
};

/// Receives non-fatal problems (a skipped NaN rectangle, a sample without depth), one sentence each,
/// starting with the file concerned.
using WarningSink = std::function<void(const std::string& message)>;

/// One image of a dataset. Images are not loaded until asked for.
struct GraspSample {
  std::string id;                          ///< "pcd0100" (Cornell) or the file prefix "0_1a2b3c" (Jacquard).
  std::filesystem::path rgb_path;          ///< 8-bit colour PNG.
  std::filesystem::path depth_path;        ///< float32 TIFF in metres, or a Cornell ASCII point cloud.
  std::filesystem::path point_cloud_path;  ///< Cornell `pcdNNNN.txt` when present; empty otherwise.
  std::vector<GraspRect> positives;        ///< Good grasps (Cornell cpos, all Jacquard grasps), pixels.
  std::vector<GraspRect> negatives;        ///< Bad grasps (Cornell cneg); empty for Jacquard.
  std::string object;                      ///< Object name; object-wise splits keep each object in one split.
};

struct DatasetReadOptions {
  /// Turn every warning into an exception (std::runtime_error).
  bool strict = false;
  /// Where warnings go; empty prints them to stderr.
  WarningSink warn;
  /// Cornell: when `pcdNNNNd.tiff` is missing but `pcdNNNN.txt` exists, compute the range image from the
  /// point cloud on loading (slow: an ASCII parse) instead of skipping the sample.
  bool depth_from_point_cloud = true;
};

/// A list of samples read from one root folder. Samples are sorted by id.
struct Dataset {
  DatasetFormat format = DatasetFormat::kCornell;
  std::filesystem::path root;
  std::vector<GraspSample> samples;

  /// What loadDepth() returns: kRange for Cornell, kAxial for Jacquard.
  DepthKind depthKind() const { return format == DatasetFormat::kCornell ? DepthKind::kRange : DepthKind::kAxial; }
  std::size_t size() const { return samples.size(); }
  /// The sample with this id, or nullptr.
  const GraspSample* find(const std::string& id) const;
  /// The samples with these ids, in the order given; throws std::invalid_argument on an unknown id.
  Dataset subset(const std::vector<std::string>& ids) const;
  /// H×W CV_8UC3 in RGB order; throws std::runtime_error naming the file when it cannot be read.
  cv::Mat loadRgb(std::size_t index) const;
  /// H×W CV_32FC1 metres as stored (see depthKind()), 0 where missing; throws naming the file.
  cv::Mat loadDepth(std::size_t index) const;
  /// Depth along the optical axis (converts Cornell's range with `intrinsics`).
  cv::Mat loadAxialDepth(std::size_t index, const CameraIntrinsics& intrinsics) const;
  /// Detector input for one sample: colour, axial depth and `intrinsics` with width and height set
  /// from the image; no mask (datasets carry none).
  RgbdImage loadImage(std::size_t index, const CameraIntrinsics& intrinsics) const;
  /// The names of all objects, sorted, without repeats.
  std::vector<std::string> objects() const;
};

/// Reads a Cornell-layout tree: every `pcdNNNNr.png` under `root` (folders `01/`…`10/`, searched
/// recursively) with `pcdNNNNd.tiff`, `pcdNNNNcpos.txt`, optional `pcdNNNNcneg.txt` and `pcdNNNN.txt`.
/// Object names come from `root/objects.json` ({"pcd0100": "mug", …}) when present, else each image
/// is its own object (a warning says so). Rectangle files: four `x y` lines per rectangle, edge 0→1
/// the opening (GraspRect::fromCornellCorners). A rectangle with a NaN corner is skipped with a
/// warning; a line that is not two numbers, or a file whose line count is not a multiple of four,
/// throws std::runtime_error naming the file and line. A sample without depth is skipped with a warning.
Dataset readCornell(const std::filesystem::path& root, const DatasetReadOptions& options = {});

/// Reads a Jacquard-layout tree: every `<prefix>_grasps.txt` under `root` (recursively) with
/// `<prefix>_RGB.png` and `<prefix>_perfect_depth.tiff` beside it. Lines are `x;y;θ;w;h`: centre in
/// pixels, θ in degrees in image axes (from +x towards +y, i.e. clockwise on screen), w the opening and
/// h the jaw size in pixels. The object is the name of the folder holding the files. Errors as readCornell().
Dataset readJacquard(const std::filesystem::path& root, const DatasetReadOptions& options = {});

/// readCornell() or readJacquard(), whichever finds samples (Cornell first); throws when neither does.
Dataset readDataset(const std::filesystem::path& root, const DatasetReadOptions& options = {});

/// Parses a Cornell rectangle file (see readCornell()).
std::vector<GraspRect> readCornellRectangles(const std::filesystem::path& file, const WarningSink& warn = {});
/// Parses a Jacquard grasp file (see readJacquard()).
std::vector<GraspRect> readJacquardGrasps(const std::filesystem::path& file, const WarningSink& warn = {});
/// Reads a Cornell ASCII point cloud (PCD v0.7, fields `x y z rgb index`, millimetres) into a
/// height×width range image in metres (pixel row = index / width, column = index % width).
cv::Mat readCornellPointCloud(const std::filesystem::path& file, int width, int height);

/// Depth conversions for a pinhole camera: range = z · sqrt(1 + ((u − cx)/fx)² + ((v − cy)/fy)²).
cv::Mat axialToRange(const cv::Mat& axial, const CameraIntrinsics& intrinsics);
cv::Mat rangeToAxial(const cv::Mat& range, const CameraIntrinsics& intrinsics);

struct CornellWriteOptions {
  /// Also write the ASCII point cloud `pcdNNNN.txt` (about 15 MB per 640×480 image).
  bool write_point_cloud = true;
};

/// Writes samples in the Cornell layout: sample number N goes to `root/<N / 100, two digits>/pcdNNNN*`.
/// The depth TIFF holds range (DepthKind::kRange) like the public tools' files; the point cloud holds
/// camera-frame points in millimetres (x right, y down, z forward). finish() writes `objects.json`.
class CornellWriter {
 public:
  explicit CornellWriter(std::filesystem::path root, CornellWriteOptions options = {});
  ~CornellWriter();  ///< Calls finish() if it was not called (errors are then printed, not thrown).
  /// `rgb`: CV_8UC3 RGB; `depth`: CV_32FC1 axial metres (0 = missing), same size. N in [0, 9999].
  void add(int number, const cv::Mat& rgb, const cv::Mat& depth, const CameraIntrinsics& intrinsics,
           const std::vector<GraspRect>& positives, const std::vector<GraspRect>& negatives, const std::string& object);
  void finish();

 private:
  std::filesystem::path root_;
  CornellWriteOptions options_;
  std::map<std::string, std::string> objects_;
  bool finished_ = false;
};

/// Writes samples in the Jacquard layout: `root/<object>/<scene>_<object>_{RGB.png,perfect_depth.tiff,grasps.txt}`.
/// `depth` is axial metres; grasps are written as `x;y;θ(deg);w;h`.
void writeJacquardSample(const std::filesystem::path& root, const std::string& object, int scene, const cv::Mat& rgb,
                         const cv::Mat& depth, const std::vector<GraspRect>& grasps);

/// Writes Cornell rectangle lines (four `x y` corners per rectangle, GraspRect::cornellCorners()).
void writeCornellRectangles(const std::filesystem::path& file, const std::vector<GraspRect>& rects);

// ----------------------------------------------------------------------------------------------- splits

enum class SplitKind {
  kImage,   ///< Images are shuffled and divided.
  kObject,  ///< Objects are shuffled and divided; all images of an object land in the same split.
};

struct SplitOptions {
  SplitKind kind = SplitKind::kImage;
  /// Named fractions in order; they must be positive and sum to 1 (within 1e-9).
  std::vector<std::pair<std::string, double>> fractions = {{"train", 0.9}, {"test", 0.1}};
  /// Seed of the std::mt19937_64 that shuffles the (sorted) units.
  unsigned long long seed = 0;
};

struct Splits {
  SplitOptions options;
  std::map<std::string, std::vector<std::string>> ids;  ///< Split name -> sample ids (sorted).
};

/// Deterministic for (dataset ids and objects, options): units are sorted by name, shuffled by a
/// Fisher–Yates pass drawing `engine() % (i + 1)`, and cut at the rounded cumulative fractions.
Splits makeSplits(const Dataset& dataset, const SplitOptions& options = {});
/// JSON: {"kind": "image"|"object", "seed": N, "fractions": [["train", 0.9], ...], "splits": {"train": [ids]}}.
void writeSplits(const std::filesystem::path& file, const Splits& splits);
/// Throws std::runtime_error naming the file and key on malformed input.
Splits readSplits(const std::filesystem::path& file);

/// The samples of one split: `root/splits.json`'s list named `split`, or every sample for "all". Throws
/// std::invalid_argument naming the split and the known ones when it is not in the file, or naming the
/// file when it is missing (and `split` is not "all").
Dataset datasetSplit(const Dataset& dataset, const std::string& split);

}  // namespace graspbench
