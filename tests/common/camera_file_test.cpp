// camera.json: one reader for frame sets and datasets; every key `render` writes reads back, and bad values
// are reported with the file, the key and the value.
#include "graspbench/common/camera_file.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "support/test_scratch.hpp"

namespace graspbench {
namespace {

std::string errorOf(const nlohmann::json& j, CameraFileOptions o = {}) {
  try {
    cameraFileFromJson(j, "cam.json", o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

CameraFile full() {
  CameraFile c;
  c.width = 64, c.height = 48, c.fx = 60, c.fy = 61, c.cx = 31.5, c.cy = 23.5, c.near_m = 0.1, c.far_m = 3.0;
  c.world_from_camera =
      std::array<std::array<double, 4>, 4>{{{1, 0, 0, 0.4}, {0, -1, 0, 0}, {0, 0, -1, 1.2}, {0, 0, 0, 1}}};
  return c;
}

TEST(CameraFile, RoundTripsEveryKey) {
  const nlohmann::json j = cameraFileToJson(full());
  for (const char* key : {"width", "height", "fx", "fy", "cx", "cy", "near_m", "far_m", "world_from_camera",
                          "depth_png_scale_m", "convention"})
    EXPECT_TRUE(j.contains(key)) << key;
  const CameraFile c = cameraFileFromJson(j, "cam.json");
  EXPECT_EQ(c.width, 64);
  EXPECT_EQ(c.fy, 61);
  EXPECT_EQ(*c.far_m, 3.0);
  EXPECT_EQ((*c.world_from_camera)[0][3], 0.4);  // row-major
  EXPECT_EQ((*c.world_from_camera)[2][2], -1);
}

TEST(CameraFile, DatasetFilesMayGiveOnlySomeIntrinsics) {
  // The dataset form (docs/training.md): the six intrinsics, any of them omitted, widths written as 640.0.
  const CameraFile c = cameraFileFromJson({{"fx", 600.0}, {"width", 640.0}}, "cam.json", {.require_intrinsics = false});
  EXPECT_EQ(c.fx, 600.0);
  EXPECT_EQ(c.fy, 570.3);
  EXPECT_EQ(c.width, 640);
  EXPECT_FALSE(c.near_m);
  EXPECT_EQ(errorOf({{"fx", 600.0}}), "cam.json: width: missing");  // frame sets need all of them
}

TEST(CameraFile, BadValuesNameKeyAndValue) {
  nlohmann::json j = cameraFileToJson(full());
  j["fx"] = "abc";
  EXPECT_EQ(errorOf(j), "cam.json: fx: expected a number, got \"abc\"");
  j = cameraFileToJson(full());
  j["fy"] = -1;
  EXPECT_EQ(errorOf(j), "cam.json: fy: expected > 0, got -1");
  j = cameraFileToJson(full());
  j["width"] = 64.5;
  EXPECT_EQ(errorOf(j), "cam.json: width: expected an integer, got 64.5");
  j = cameraFileToJson(full());
  j["far_m"] = 0.05;
  EXPECT_EQ(errorOf(j), "cam.json: far_m: expected > near_m (0.1), got 0.05");
  j = cameraFileToJson(full());
  j["depth_png_scale_m"] = 0.0001;
  EXPECT_EQ(errorOf(j), "cam.json: depth_png_scale_m: expected 0.001, got 0.0001");
  j = cameraFileToJson(full());
  j["world_from_camera"][1] = {1, 2, 3};
  EXPECT_EQ(errorOf(j), "cam.json: world_from_camera[1]: expected 4 numbers, got [1,2,3]");
  j = cameraFileToJson(full());
  j["fz"] = 1;
  EXPECT_NE(errorOf(j, {.require_intrinsics = false}).find("cam.json: fz: unknown key (known: width, height"),
            std::string::npos);
  EXPECT_EQ(errorOf(nlohmann::json::array()), "cam.json: (top level): expected an object, got []");
}

TEST(CameraFile, ReadsAFileAndNamesItOnErrors) {
  graspbench_test::ScratchDir dir;
  std::ofstream(dir / "camera.json") << cameraFileToJson(full()).dump(2);
  EXPECT_EQ(readCameraFile(dir / "camera.json").width, 64);
  std::ofstream(dir / "broken.json") << "{\"fx\": ";
  try {
    readCameraFile(dir / "broken.json");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "broken.json").string() + ": not valid JSON");
  }
  EXPECT_THROW(readCameraFile(dir / "missing.json"), std::invalid_argument);
}

}  // namespace
}  // namespace graspbench
