#pragma once
/// \file exec_detector.hpp
/// `--detector exec`: a detector in another program, one process per Detector instance, spoken to in JSON
/// lines over its stdin and stdout (docs/bring-your-own.md).
///
/// Per frame the harness writes rgb.png (8-bit, stored BGR as OpenCV writes it), depth.tiff (32-bit float
/// metres, 0 = missing) and camera.json (common/camera_file.hpp) into the instance's scratch folder and sends
///   {"id": "3", "rgb": "/tmp/graspbench-exec-Ab12Cd/rgb.png", "depth": ".../depth.tiff", "camera": ".../camera.json"}
/// The process answers with one line in the predictions-file schema (predictions.hpp):
///   {"id": "3", "grasps": [{"x": 312.5, "y": 240.0, "width": 38.0, "height": 15.2, "angle": 0.52, "confidence": 0.9}]}
/// A crash, no reply within the timeout or a reply that is not that (not JSON, another id, missing keys, bad
/// rectangles) throws DetectorFailure; the process (its whole process group) is then killed and the next frame
/// starts a new one.

#include <memory>
#include <string>
#include <vector>

#include "graspbench/detector/detector.hpp"

namespace graspbench {

/// The exec detector's options, read from DetectorConfig::params.
struct ExecDetectorOptions {
  /// The command line, run as `/bin/sh -c COMMAND` in graspbench's working folder with its environment.
  /// Required (params.command).
  std::string command;
  /// Seconds to wait for the reply to one frame (params.timeout_s, in (0, 3600]). On the first frame after a
  /// (re)start it includes the process's own start-up (interpreter, imports, model loading).
  double timeout_s = 30.0;
  /// Bytes of the end of the process's stderr quoted in failure messages.
  std::size_t stderr_tail_bytes = 500;
};

/// Reads params.command and params.timeout_s; throws std::invalid_argument naming the key (a missing or empty
/// command, a timeout out of range, an unknown key).
ExecDetectorOptions execDetectorOptions(const DetectorConfig& config);

/// Parses one reply line to the request with id `expected_id`: the ranked grasps. Throws DetectorFailure
/// saying what is wrong (invalid JSON, another id, grasps not an array, a missing or non-numeric rectangle
/// key, a non-finite value, width or height not > 0).
std::vector<GraspRect> parseExecReply(const std::string& line, const std::string& expected_id);

/// The detector; the process is started on the first detect() call. Registered as `exec` by
/// registerBuiltinDetectors().
std::unique_ptr<Detector> makeExecDetector(const ExecDetectorOptions& options);

}  // namespace graspbench
