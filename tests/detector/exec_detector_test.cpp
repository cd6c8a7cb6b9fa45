// `--detector exec`: real child processes (small /bin/sh and python3 programs written into a scratch folder)
// that reply well, crash, hang or reply garbage. Every failure is a DetectorFailure naming what went wrong, the
// process is gone afterwards (no zombie, no orphan) and the next frame starts a new one.
#include "graspbench/detector/exec_detector.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <tuple>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "graspbench/common/camera_file.hpp"
#include "support/test_scratch.hpp"

namespace fs = std::filesystem;
using namespace graspbench;
using Clock = std::chrono::steady_clock;

namespace {

RgbdImage smallFrame() {
  RgbdImage image;
  image.intrinsics = CameraIntrinsics{.width = 64, .height = 48, .fx = 57.0, .fy = 58.0, .cx = 31.5, .cy = 23.5};
  image.rgb = cv::Mat(48, 64, CV_8UC3, cv::Scalar(200, 100, 50));  // R, G, B
  image.depth = cv::Mat(48, 64, CV_32F, cv::Scalar(0.85f));
  image.depth.at<float>(10, 20) = 0.0f;        // missing
  image.depth.at<float>(30, 40) = 0.7312345f;  // not a whole millimetre: float metres survive the file
  return image;
}

std::unique_ptr<Detector> execDetector(const std::string& command, const std::string& timeout_s = "10") {
  registerBuiltinDetectors();
  DetectorConfig config;
  config.params = {{"command", command}, {"timeout_s", timeout_s}};
  return DetectorRegistry::instance().create("exec", config);
}

/// Writes `text` to `dir/name` and returns a shell command running it with `interpreter`.
std::string program(const graspbench_test::ScratchDir& dir, const std::string& name, const std::string& interpreter,
                    const std::string& text) {
  std::ofstream(dir / name) << text;
  return interpreter + " '" + (dir / name).string() + "'";
}

/// The message of the DetectorFailure that `f` throws (fails the test when it throws nothing or another type).
template <typename F>
std::string failureOf(F&& f) {
  try {
    f();
  } catch (const DetectorFailure& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected DetectorFailure, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected DetectorFailure, nothing was thrown";
  return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// Waits up to 2 s for `pid` to stop running: gone, or dead and waiting for its parent to reap it (the
/// detector's program runs under `/bin/sh -c`, so it is a grandchild, reaped by init once the group is killed).
bool stopsRunning(pid_t pid) {
  for (int i = 0; i < 200; ++i) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return true;
    const auto close = line.rfind(')');  // "pid (name) state ..."
    if (close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z') return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

/// True when this test process has no child left: the detector reaped the shell it started (no zombie).
bool noChildLeft() {
  int status = 0;
  return ::waitpid(-1, &status, WNOHANG) == -1 && errno == ECHILD;
}

pid_t readPid(const fs::path& file) {
  std::ifstream in(file);
  pid_t pid = -1;
  in >> pid;
  return pid;
}

// Replies with two rectangles whose values have no short decimal form, echoing the request's id.
const char* kGoodReply = R"(import json, sys
for line in sys.stdin:
    req = json.loads(line)
    g = [{"x": 312.123456789, "y": 0.1, "width": 38.000000001, "height": 15.2, "angle": -2.5, "confidence": 0.93,
          "branch": "mine"},
         {"x": 1e-7, "y": 479.5, "width": 1e3, "height": 0.5, "angle": 3.141592653589793}]
    print(json.dumps({"id": req["id"], "grasps": g}), flush=True)
)";

}  // namespace

TEST(ExecDetector, GoodReplyRoundTripsExactly) {
  graspbench_test::ScratchDir dir;
  auto detector = execDetector(program(dir, "good.py", "python3", kGoodReply));
  for (int frame = 0; frame < 3; ++frame) {  // one process answers every frame
    const std::vector<GraspRect> grasps = detector->detect(smallFrame());
    ASSERT_EQ(grasps.size(), 2u);
    EXPECT_EQ(grasps[0].x, 312.123456789);
    EXPECT_EQ(grasps[0].y, 0.1);
    EXPECT_EQ(grasps[0].width, 38.000000001);
    EXPECT_EQ(grasps[0].height, 15.2);
    EXPECT_EQ(grasps[0].angle, -2.5);
    EXPECT_EQ(grasps[0].confidence, 0.93);
    EXPECT_EQ(grasps[0].branch, "mine");
    EXPECT_EQ(grasps[1].x, 1e-7);
    EXPECT_EQ(grasps[1].y, 479.5);
    EXPECT_EQ(grasps[1].width, 1000.0);
    EXPECT_EQ(grasps[1].height, 0.5);
    EXPECT_EQ(grasps[1].angle, 3.141592653589793);
    EXPECT_EQ(grasps[1].confidence, 0.0);  // optional, default 0
  }
}

TEST(ExecDetector, RequestFilesAreWhatRenderWrites) {
  // The child copies the request's files and its line aside, then replies with no grasp.
  graspbench_test::ScratchDir dir;
  const fs::path keep = dir / "seen";
  fs::create_directories(keep);
  const std::string command = program(dir, "copy.py", "python3",
                                      "import json, shutil, sys\n"
                                      "keep = '" +
                                          keep.string() +
                                          "'\n"
                                          "for line in sys.stdin:\n"
                                          "    open(keep + '/request.json', 'w').write(line)\n"
                                          "    req = json.loads(line)\n"
                                          "    for key in ('rgb', 'depth', 'camera'):\n"
                                          "        shutil.copy(req[key], keep)\n"
                                          "    print(json.dumps({'id': req['id'], 'grasps': []}), flush=True)\n");
  auto detector = execDetector(command);
  const RgbdImage frame = smallFrame();
  EXPECT_TRUE(detector->detect(frame).empty());

  const nlohmann::json request = nlohmann::json::parse(std::ifstream(keep / "request.json"));
  EXPECT_EQ(request.at("id"), "1");
  for (const char* key : {"rgb", "depth", "camera"})
    EXPECT_TRUE(fs::path(request.at(key).get<std::string>()).is_absolute());
  EXPECT_EQ(fs::path(request.at("rgb").get<std::string>()).filename(), "rgb.png");
  EXPECT_EQ(fs::path(request.at("depth").get<std::string>()).filename(), "depth.tiff");
  EXPECT_EQ(fs::path(request.at("camera").get<std::string>()).filename(), "camera.json");

  const cv::Mat bgr = cv::imread((keep / "rgb.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(bgr.type(), CV_8UC3);
  EXPECT_EQ(bgr.at<cv::Vec3b>(5, 5), cv::Vec3b(50, 100, 200));  // stored BGR, as OpenCV writes it
  const cv::Mat depth = cv::imread((keep / "depth.tiff").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(depth.type(), CV_32FC1);
  EXPECT_EQ(cv::norm(depth, frame.depth, cv::NORM_INF), 0.0);  // float metres, bit for bit; 0 = missing
  const CameraFile camera = readCameraFile(keep / "camera.json");
  EXPECT_EQ(std::tie(camera.width, camera.height), std::make_tuple(64, 48));
  EXPECT_EQ(std::tie(camera.fx, camera.fy, camera.cx, camera.cy), std::make_tuple(57.0, 58.0, 31.5, 23.5));
}

TEST(ExecDetector, CrashIsAFailureAndTheNextFrameRestarts) {
  // Replies to the first frame of each process, exits with status 1 on the second; counts its starts.
  graspbench_test::ScratchDir dir;
  const std::string starts = (dir / "starts").string();
  auto detector =
      execDetector(program(dir, "crash.py", "python3",
                           "import json, sys\n"
                           "open('" +
                               starts +
                               "', 'a').write('x')\n"
                               "for n, line in enumerate(sys.stdin):\n"
                               "    if n == 1:\n"
                               "        print('segmentation fault (pretend)', file=sys.stderr, flush=True)\n"
                               "        sys.exit(1)\n"
                               "    req = json.loads(line)\n"
                               "    print(json.dumps({'id': req['id'], 'grasps': []}), flush=True)\n"));
  EXPECT_TRUE(detector->detect(smallFrame()).empty());
  const std::string message = failureOf([&] { detector->detect(smallFrame()); });
  EXPECT_TRUE(contains(message, "exited with status 1")) << message;
  EXPECT_TRUE(contains(message, "frame 2")) << message;
  EXPECT_TRUE(contains(message, "segmentation fault (pretend)")) << message;  // the stderr tail
  EXPECT_TRUE(contains(message, "crash.py")) << message;                      // the command
  EXPECT_TRUE(noChildLeft());                                                 // reaped
  EXPECT_TRUE(detector->detect(smallFrame()).empty());                        // a new process
  std::ifstream in(starts);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "xx");
}

TEST(ExecDetector, HangIsKilledAfterTheTimeoutAndTheNextFrameRestarts) {
  // The first process hangs (its shell and a child sleep); a later one answers at once.
  graspbench_test::ScratchDir dir;
  const std::string marker = (dir / "hung-once").string(), pids = (dir / "pids").string();
  auto detector = execDetector(program(dir, "hang.sh", "/bin/sh",
                                       "echo $$ > '" + pids +
                                           "'\n"
                                           "if [ ! -e '" +
                                           marker + "' ]; then touch '" + marker +
                                           "'; sleep 60; fi\n"
                                           "while read -r line; do\n"
                                           "  id=$(echo \"$line\" | sed 's/.*\"id\": *\\(\"[^\"]*\"\\).*/\\1/')\n"
                                           "  echo \"{\\\"id\\\": $id, \\\"grasps\\\": [{\\\"x\\\": 1, \\\"y\\\": 2, "
                                           "\\\"width\\\": 3, \\\"height\\\": 4, \\\"angle\\\": 0}]}\"\n"
                                           "done\n"),
                               "0.5");
  const auto t0 = Clock::now();
  const std::string message = failureOf([&] { detector->detect(smallFrame()); });
  const double waited = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_TRUE(contains(message, "within timeout_s = 0.5 s")) << message;
  EXPECT_GE(waited, 0.5);
  EXPECT_LT(waited, 2.0);
  const pid_t hung = readPid(pids);
  ASSERT_GT(hung, 0);
  EXPECT_TRUE(stopsRunning(hung));  // the group was killed: the script and its sleep
  EXPECT_TRUE(noChildLeft());

  const std::vector<GraspRect> grasps = detector->detect(smallFrame());
  ASSERT_EQ(grasps.size(), 1u);
  EXPECT_EQ(grasps[0].width, 3.0);
  EXPECT_NE(readPid(pids), hung);  // a new process answered
}

TEST(ExecDetector, GarbageRepliesAreFailures) {
  struct Case {
    const char* name;
    const char* reply;     // printed for every request; {id} is the request's id
    const char* expected;  // part of the message
  };
  const Case cases[] = {
      {"not json", "hello, grasps!", "invalid JSON"},
      {"wrong id", R"({"id": "999", "grasps": []})", "id: expected '1', got '999'"},
      {"id not a string", R"({"id": 1, "grasps": []})", "id: expected a string"},
      {"grasps missing", R"({"id": "{id}"})", "grasps: expected an array"},
      {"grasps not an array", R"({"id": "{id}", "grasps": {"x": 1}})", "grasps: expected an array"},
      {"rectangle key missing", R"({"id": "{id}", "grasps": [{"x": 1, "y": 2, "width": 3, "angle": 0}]})",
       "grasps[0].height: missing"},
      {"rectangle key not a number",
       R"({"id": "{id}", "grasps": [{"x": "1", "y": 2, "width": 3, "height": 4, "angle": 0}]})",
       "grasps[0].x: expected a number"},
      {"negative width", R"({"id": "{id}", "grasps": [{"x": 1, "y": 2, "width": -3, "height": 4, "angle": 0}]})",
       "grasps[0].width: expected a finite number > 0"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    graspbench_test::ScratchDir dir;
    const std::string pids = (dir / "pids").string();
    // The reply as Python source: a string literal with the request's id spliced in where {id} stands.
    std::string py_reply = "'";
    const std::string reply = c.reply;
    for (std::size_t i = 0; i < reply.size(); ++i) {
      if (reply.compare(i, 4, "{id}") == 0) {
        py_reply += "' + req['id'] + '";
        i += 3;
      } else {
        py_reply += reply[i];
      }
    }
    py_reply += "'";
    auto detector = execDetector(program(dir, "garbage.py", "python3",
                                         "import json, os, sys\n"
                                         "open('" +
                                             pids +
                                             "', 'w').write(str(os.getpid()))\n"
                                             "for line in sys.stdin:\n"
                                             "    req = json.loads(line)\n"
                                             "    print(" +
                                             py_reply + ", flush=True)\n"));
    const std::string message = failureOf([&] { detector->detect(smallFrame()); });
    EXPECT_TRUE(contains(message, c.expected)) << message;
    EXPECT_TRUE(contains(message, "reply to frame 1")) << message;
    const pid_t pid = readPid(pids);
    ASSERT_GT(pid, 0);
    EXPECT_TRUE(stopsRunning(pid));  // garbage: the process is killed
    EXPECT_TRUE(noChildLeft());      // and its shell reaped
  }
}

TEST(ExecDetector, ParseExecReplyChecksRectangles) {
  EXPECT_EQ(parseExecReply(R"({"id": "7", "grasps": []})", "7").size(), 0u);
  const auto one =
      parseExecReply(R"({"id": "7", "grasps": [{"x": 1, "y": 2, "width": 3, "height": 4, "angle": 5}]})", "7");
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].angle, 5.0);
  // A number JSON cannot hold in a double overflows to infinity.
  EXPECT_THROW(
      parseExecReply(R"({"id": "7", "grasps": [{"x": 1e999, "y": 2, "width": 3, "height": 4, "angle": 5}]})", "7"),
      DetectorFailure);
  EXPECT_THROW(parseExecReply(R"({"id": "7", "grasps": [{"x": 1, "y": 2, "width": 3, "height": 0, "angle": 5}]})", "7"),
               DetectorFailure);
  EXPECT_THROW(parseExecReply(R"([1, 2])", "7"), DetectorFailure);
  EXPECT_THROW(parseExecReply("", "7"), DetectorFailure);
}

TEST(ExecDetector, MissingOrBadParamsNameTheKey) {
  registerBuiltinDetectors();
  auto create = [](std::map<std::string, std::string> params) {
    DetectorConfig config;
    config.params = std::move(params);
    return DetectorRegistry::instance().create("exec", config);
  };
  try {
    create({});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "params.command: missing")) << e.what();
  }
  EXPECT_THROW(create({{"command", "  "}}), std::invalid_argument);
  try {
    create({{"command", "true"}, {"timeout_s", "0"}});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "params.timeout_s")) << e.what();
  }
  EXPECT_THROW(create({{"command", "true"}, {"timeout_s", "soon"}}), std::invalid_argument);
  EXPECT_THROW(create({{"command", "true"}, {"timeuot_s", "1"}}), std::invalid_argument);
}

TEST(ExecDetector, ACommandThatIsNotThereIsAFailureWithTheShellsMessage) {
  auto detector = execDetector("/nonexistent/detector --flag");
  const std::string message = failureOf([&] { detector->detect(smallFrame()); });
  EXPECT_TRUE(contains(message, "exited with status 127")) << message;  // the shell's "not found"
  EXPECT_TRUE(contains(message, "/nonexistent/detector")) << message;
}

TEST(ExecDetector, DestructorRemovesTheScratchFolderAndReapsTheProcess) {
  graspbench_test::ScratchDir dir;
  const std::string seen = (dir / "seen").string();
  fs::path scratch;
  {
    auto detector = execDetector(program(dir, "where.py", "python3",
                                         "import json, sys\n"
                                         "for line in sys.stdin:\n"
                                         "    req = json.loads(line)\n"
                                         "    open('" +
                                             seen +
                                             "', 'w').write(req['rgb'])\n"
                                             "    print(json.dumps({'id': req['id'], 'grasps': []}), flush=True)\n"));
    detector->detect(smallFrame());
    std::ifstream in(seen);
    std::string rgb;
    std::getline(in, rgb);
    scratch = fs::path(rgb).parent_path();
    EXPECT_TRUE(fs::is_directory(scratch));
  }
  EXPECT_FALSE(fs::exists(scratch));
  EXPECT_TRUE(noChildLeft());  // the destructor ended and reaped the process
}
