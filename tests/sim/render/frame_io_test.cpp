#include "graspbench/render/frame_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "support/test_scratch.hpp"

using namespace graspbench::sim;
namespace fs = std::filesystem;

namespace {

/// A path for a frame set that does not exist yet, inside `scratch` (writeFrameSet creates it).
fs::path frameDir(const graspbench_test::ScratchDir& scratch) { return scratch / "frame"; }

Frame syntheticFrame() {
  Frame f;
  f.camera.width = 64;
  f.camera.height = 48;
  f.camera.fx = 61.25;
  f.camera.fy = 60.5;
  f.camera.cx = 31.5;
  f.camera.cy = 24.0;
  f.camera.near_m = 0.1;
  f.camera.far_m = 3.0;
  f.camera.world_from_camera = PinholeCamera::lookAt({0.4, -0.2, 0.7}, {0, 0, 0}, {0, 0, 1});
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_real_distribution<float> depth(0.2f, 2.5f);
  f.rgb.create(48, 64, CV_8UC3);
  f.depth.create(48, 64, CV_32FC1);
  f.mask.create(48, 64, CV_16UC1);
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u) {
      f.rgb.at<cv::Vec3b>(v, u) = cv::Vec3b(byte(rng), byte(rng), byte(rng));
      f.depth.at<float>(v, u) = u < 8 ? 0.f : depth(rng);  // a band of missing depth
      f.mask.at<uint16_t>(v, u) = static_cast<uint16_t>(u < 8 ? 0 : 1000 + (u / 8));
    }
  f.rgb.at<cv::Vec3b>(0, 0) = cv::Vec3b(255, 0, 0);  // pure red in RGB order
  return f;
}

std::string errorOf(const std::string& dir) {
  try {
    readFrameSet(dir);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(FrameIo, RoundTripKeepsEveryImageAndTheCamera) {
  const Frame f = syntheticFrame();
  const graspbench_test::ScratchDir scratch("roundtrip");
  const fs::path dir = frameDir(scratch);
  writeFrameSet(dir.string(), f);
  for (const char* name : {"rgb.png", "depth.png", "depth.tiff", "mask.png", "camera.json", "depth_preview.png"})
    EXPECT_TRUE(fs::exists(dir / name)) << name;

  const Frame g = readFrameSet(dir.string());
  EXPECT_EQ(cv::norm(f.rgb, g.rgb, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(f.depth, g.depth, cv::NORM_INF), 0.0);  // TIFF float32 is lossless
  EXPECT_EQ(cv::norm(f.mask, g.mask, cv::NORM_INF), 0.0);
  EXPECT_EQ(g.camera.fx, f.camera.fx);
  EXPECT_EQ(g.camera.cy, f.camera.cy);
  EXPECT_EQ(g.camera.far_m, f.camera.far_m);
  EXPECT_EQ((g.camera.world_from_camera.matrix() - f.camera.world_from_camera.matrix()).norm(), 0.0);

  // Files are what other tools expect: BGR PNG, 16-bit millimetres.
  const cv::Mat bgr = cv::imread((dir / "rgb.png").string(), cv::IMREAD_COLOR);
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255));
  const cv::Mat mm = cv::imread((dir / "depth.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mm.type(), CV_16UC1);
  EXPECT_EQ(mm.at<uint16_t>(10, 20), static_cast<uint16_t>(std::lround(f.depth.at<float>(10, 20) * 1000.0)));
  EXPECT_EQ(mm.at<uint16_t>(10, 2), 0);
  const cv::Mat preview = cv::imread((dir / "depth_preview.png").string(), cv::IMREAD_COLOR);
  EXPECT_EQ(preview.at<cv::Vec3b>(5, 3), cv::Vec3b(0, 0, 0));  // missing depth is black
  EXPECT_GT(cv::norm(preview.at<cv::Vec3b>(5, 30)), 0.0);
}

TEST(FrameIo, FallsBackToMillimetrePngAndOptionalMask) {
  const Frame f = syntheticFrame();
  const graspbench_test::ScratchDir scratch("png_depth");
  const fs::path dir = frameDir(scratch);
  writeFrameSet(dir.string(), f);
  fs::remove(dir / "depth.tiff");
  fs::remove(dir / "mask.png");
  const Frame g = readFrameSet(dir.string());
  EXPECT_LE(cv::norm(f.depth, g.depth, cv::NORM_INF), 0.0005 + 1e-6);  // half a millimetre of rounding
  EXPECT_TRUE(g.mask.empty());
}

TEST(FrameIo, CameraJsonKeysAndErrors) {
  PinholeCamera c = syntheticFrame().camera;
  const nlohmann::json j = cameraToJson(c);
  for (const char* key : {"width", "height", "fx", "fy", "cx", "cy", "near_m", "far_m", "world_from_camera"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["world_from_camera"][0][3].get<double>(), 0.4);  // row-major: translation in the last column

  nlohmann::json bad = j;
  bad["fx"] = "abc";
  try {
    cameraFromJson(bad, "frames/0/camera.json");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "frames/0/camera.json: fx: expected a number, got \"abc\"");
  }
  bad = j;
  bad["cx"] = 100.0;
  try {
    cameraFromJson(bad, "cam.json");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "cam.json: camera: cx: expected within the image [-0.5, 64 - 0.5], got 100");
  }
  bad = j;
  bad["fz"] = 1.0;
  EXPECT_THROW(cameraFromJson(bad, "cam.json"), std::invalid_argument);
  bad = j;
  bad.erase("fy");
  EXPECT_THROW(cameraFromJson(bad, "cam.json"), std::invalid_argument);
  bad = j;
  bad["world_from_camera"][1] = {1, 2, 3};
  EXPECT_THROW(cameraFromJson(bad, "cam.json"), std::invalid_argument);
}

TEST(FrameIo, ReadErrorsNameTheFile) {
  const graspbench_test::ScratchDir scratch("errors");
  const fs::path dir = frameDir(scratch);
  EXPECT_NE(errorOf(dir.string()).find((dir / "camera.json").string()), std::string::npos);

  writeFrameSet(dir.string(), syntheticFrame());
  fs::remove(dir / "rgb.png");
  EXPECT_EQ(errorOf(dir.string()), (dir / "rgb.png").string() + ": missing");

  writeFrameSet(dir.string(), syntheticFrame());
  cv::imwrite((dir / "depth.tiff").string(), cv::Mat(10, 10, CV_32FC1, cv::Scalar(1.0)));
  EXPECT_EQ(errorOf(dir.string()), (dir / "depth.tiff").string() + ": size 10x10 differs from camera.json's 64x48");

  std::ofstream((dir / "camera.json").string()) << "{ not json";
  EXPECT_NE(errorOf(dir.string()).find("camera.json: not valid JSON"), std::string::npos);
}

TEST(FrameIo, WriteRejectsMismatchedImages) {
  Frame f = syntheticFrame();
  f.depth = cv::Mat(48, 64, CV_16UC1, cv::Scalar(0));
  const graspbench_test::ScratchDir scratch;
  EXPECT_THROW(writeFrameSet(frameDir(scratch).string(), f), std::invalid_argument);
}
