#pragma once
/// \file camera_file.hpp
/// camera.json, the one format for a camera's intrinsics on disk: what `graspbench render` writes beside a
/// frame set and what a dataset carries at its root (docs/rendering.md, docs/datasets.md).
///
/// Keys: width, height (pixels, integers > 0), fx, fy (pixels, > 0), cx, cy (pixels), and optionally
/// near_m, far_m (metres, 0 < near_m < far_m), world_from_camera (4×4 row-major nested arrays, metres),
/// depth_png_scale_m (must be 0.001) and convention (a note for people). Any other key is an error.

#include <array>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace graspbench {

/// Metres per unit of a frame set's 16-bit depth.png.
inline constexpr double kDepthPngScaleM = 0.001;
/// The "convention" note written into every camera.json.
inline constexpr const char* kCameraConvention =
    "pinhole, no distortion; pixel (u, v) centre at integers, u right, v down; camera frame x right, y down, "
    "z forward; depth in metres along z; world_from_camera maps camera-frame points to the world, row-major";

/// The contents of a camera.json. Defaults are the Kinect depth intrinsics used where a dataset has no camera.json.
struct CameraFile {
  int width = 640;               ///< Image width, pixels.
  int height = 480;              ///< Image height, pixels.
  double fx = 570.3;             ///< Focal length along u, pixels.
  double fy = 570.3;             ///< Focal length along v, pixels.
  double cx = 319.5;             ///< Principal point u, pixels.
  double cy = 239.5;             ///< Principal point v, pixels.
  std::optional<double> near_m;  ///< Near clipping plane, metres; unset when the file has none.
  std::optional<double> far_m;   ///< Far clipping plane, metres; unset when the file has none.
  /// Pose of the camera frame in the world, row-major 4×4; unset when the file has none.
  std::optional<std::array<std::array<double, 4>, 4>> world_from_camera;
};

struct CameraFileOptions {
  /// true: width, height, fx, fy, cx and cy must all be present (frame sets, which `render` writes in full).
  /// false: missing ones keep CameraFile's defaults (dataset camera.json files written by hand with a subset).
  bool require_intrinsics = true;
};

/// Parses a camera.json object. Throws std::invalid_argument starting with `source` (a file name) and naming
/// the key and the bad value, e.g. "frames/0/camera.json: fx: expected a number, got \"abc\"".
CameraFile cameraFileFromJson(const nlohmann::json& json, const std::string& source,
                              const CameraFileOptions& options = {});

/// The camera as a camera.json object (every key; the optional ones only when set), with depth_png_scale_m
/// and convention.
nlohmann::json cameraFileToJson(const CameraFile& camera);

/// Reads and parses `file`; throws std::invalid_argument naming the file when it cannot be read or is not JSON.
CameraFile readCameraFile(const std::filesystem::path& file, const CameraFileOptions& options = {});

}  // namespace graspbench
