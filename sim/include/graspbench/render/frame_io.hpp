#pragma once
/// \file frame_io.hpp
/// Frame sets on disk: one folder per frame with
///   rgb.png            8-bit RGB (stored by OpenCV as BGR, as every PNG reader expects)
///   depth.png          16-bit unsigned, millimetres along the optical axis (rounded), 0 = missing
///   depth.tiff         32-bit float, metres along the optical axis, 0 = missing (lossless copy of Frame::depth)
///   mask.png           16-bit unsigned instance ids, 0 = background
///   camera.json        intrinsics, clipping planes and world_from_camera (see docs/rendering.md)
///   depth_preview.png  false-colour depth for people (cv::COLORMAP_TURBO, near = red, far = blue, black = missing)
/// JSON values cross this interface as nlohmann::json (header-only library; only the forward declaration here).

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "graspbench/render/camera.hpp"
#include "graspbench/render/frame.hpp"

namespace graspbench::sim {

/// The camera as a JSON object with keys width, height, fx, fy, cx, cy, near_m, far_m and world_from_camera
/// (4×4 row-major nested arrays, metres), plus a "convention" note.
nlohmann::json cameraToJson(const PinholeCamera& camera);

/// Parses cameraToJson's layout (near_m, far_m and world_from_camera are optional: defaults apply) and validates
/// it. Throws std::invalid_argument with `source` (a file name), the key and the bad value, e.g.
/// "frames/0/camera.json: fx: expected a number, got \"abc\"".
PinholeCamera cameraFromJson(const nlohmann::json& json, const std::string& source);

/// Writes the six files into `dir` (created with parents if missing). Frame images must be the camera's size;
/// the mask may be empty (then mask.png is not written). Throws std::runtime_error naming the file that failed
/// and std::invalid_argument for images of the wrong type or size.
void writeFrameSet(const std::string& dir, const Frame& frame);

/// Reads a frame set: camera.json and rgb.png are required; depth comes from depth.tiff when present, else from
/// depth.png (millimetres → metres); mask.png is optional (Frame::mask stays empty without it). Throws
/// std::runtime_error naming the missing or unreadable file, or the file whose size disagrees with camera.json.
Frame readFrameSet(const std::string& dir);

/// The false-colour preview written as depth_preview.png: BGR CV_8UC3, valid depth stretched over its own
/// [min, max] range, missing pixels black.
cv::Mat depthPreview(const cv::Mat& depth_m);

}  // namespace graspbench::sim
