#include "graspbench/detector/exec_detector.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <thread>

#include <nlohmann/json.hpp>

#include "graspbench/common/camera_file.hpp"
#include "graspbench/common/image_file.hpp"
#include "graspbench/detector/params.hpp"
#include "graspbench/detector/predictions.hpp"

extern char** environ;

namespace graspbench {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

/// A reply longer than this is garbage (a detector writing an image to stdout, say), not a list of grasps.
constexpr std::size_t kMaxReplyBytes = 16 << 20;

[[noreturn]] void throwSystemError(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), "detector 'exec': " + what);
}

/// A unique, empty folder for one detector's request files: $TMPDIR (else /tmp)/graspbench-exec-XXXXXX.
fs::path makeScratchFolder() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = (fs::path(tmp && *tmp ? tmp : "/tmp") / "graspbench-exec-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) throwSystemError("cannot create a scratch folder " + pattern);
  return pattern;
}

/// The request's three files, in the formats `graspbench render` writes (docs/rendering.md).
void writeRequestFiles(const RgbdImage& image, const fs::path& rgb, const fs::path& depth, const fs::path& camera) {
  if (image.rgb.type() != CV_8UC3 || image.depth.type() != CV_32FC1 || image.rgb.size() != image.depth.size())
    throw std::invalid_argument("detector 'exec': expected an 8-bit RGB image and a float depth image of one size");
  writeRgbImageFile(rgb, image.rgb);
  writeImageFile(depth, image.depth);
  const CameraIntrinsics& k = image.intrinsics;
  // The detector sees intrinsics only: near_m, far_m and world_from_camera stay unset (absent from the file).
  CameraFile file;
  file.width = k.width, file.height = k.height, file.fx = k.fx, file.fy = k.fy, file.cx = k.cx, file.cy = k.cy;
  std::ofstream out(camera);
  out << cameraFileToJson(file).dump(2) << "\n";
  out.close();
  if (!out) throw std::runtime_error(camera.string() + ": cannot write");
}

std::string describeStatus(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return std::string("was killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
           ::strsignal(WTERMSIG(status)) + ")";
  return "stopped";
}

/// Blocks SIGPIPE in this thread while alive, so that writing to a pipe whose reader died fails with EPIPE
/// instead of killing graspbench, and discards a SIGPIPE raised meanwhile. Only this thread is affected.
class ScopedSigpipeBlock {
 public:
  ScopedSigpipeBlock() {
    sigemptyset(&pipe_);
    sigaddset(&pipe_, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_, &previous_);
  }
  ~ScopedSigpipeBlock() {
    const timespec zero{0, 0};
    while (sigtimedwait(&pipe_, nullptr, &zero) == SIGPIPE) {}
    pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
  }
  ScopedSigpipeBlock(const ScopedSigpipeBlock&) = delete;
  ScopedSigpipeBlock& operator=(const ScopedSigpipeBlock&) = delete;

 private:
  sigset_t pipe_, previous_;
};

class ExecDetector : public Detector {
 public:
  explicit ExecDetector(ExecDetectorOptions options) : options_(std::move(options)), scratch_(makeScratchFolder()) {}

  ~ExecDetector() override {
    stop(/*grace_s=*/1.0);
    std::error_code ignored;
    fs::remove_all(scratch_, ignored);
  }

  std::string name() const override { return "exec"; }

  std::vector<GraspRect> detect(const RgbdImage& image) override {
    const std::string id = std::to_string(++frames_);
    const fs::path rgb = scratch_ / "rgb.png", depth = scratch_ / "depth.tiff", camera = scratch_ / "camera.json";
    writeRequestFiles(image, rgb, depth, camera);
    const nlohmann::json request = {
        {"id", id}, {"rgb", rgb.string()}, {"depth", depth.string()}, {"camera", camera.string()}};
    if (pid_ < 0) start();
    const auto deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.timeout_s));
    try {
      send(request.dump() + "\n", id, deadline);
      const std::string line = receiveLine(id, deadline);
      return parseExecReply(line, id);
    } catch (const DetectorFailure& e) {
      stop(/*grace_s=*/0.0);  // garbage or a hang: this process is not to be trusted with the next frame
      throw DetectorFailure("detector 'exec' (" + options_.command + "): " + e.what() + stderrTail());
    }
  }

 private:
  std::string stderrTail() const {
    const auto end = stderr_tail_.find_last_not_of(" \t\r\n");
    if (end == std::string::npos) return "";
    return "; its stderr ended with: " + stderr_tail_.substr(0, end + 1);
  }

  void start() {
    int in[2] = {-1, -1}, out[2] = {-1, -1}, err[2] = {-1, -1};
    // O_CLOEXEC: another worker's child must not inherit this child's pipes (it would hold them open).
    if (::pipe2(in, O_CLOEXEC) != 0 || ::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(err, O_CLOEXEC) != 0) {
      for (int fd : {in[0], in[1], out[0], out[1], err[0], err[1]})
        if (fd >= 0) ::close(fd);
      throwSystemError("cannot create pipes");
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, in[0], STDIN_FILENO);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, err[1], STDERR_FILENO);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    // Its own process group, so that a kill reaches whatever the shell started; default signal handling and
    // an empty mask whatever graspbench has set (a child ignoring SIGPIPE would not die with its reader).
    sigset_t all, none;
    sigfillset(&all);
    sigemptyset(&none);
    posix_spawnattr_setpgroup(&attr, 0);
    posix_spawnattr_setsigdefault(&attr, &all);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
    std::string sh = "/bin/sh", dash_c = "-c", command = options_.command;
    char* argv[] = {sh.data(), dash_c.data(), command.data(), nullptr};
    pid_t pid = -1;
    const int rc = ::posix_spawn(&pid, "/bin/sh", &actions, &attr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    ::close(in[0]);
    ::close(out[1]);
    ::close(err[1]);
    if (rc != 0) {
      for (int fd : {in[1], out[0], err[0]}) ::close(fd);
      errno = rc;
      throwSystemError("cannot start /bin/sh -c " + options_.command);
    }
    pid_ = pid;
    stdin_ = in[1];
    stdout_ = out[0];
    stderr_ = err[0];
    for (int fd : {stdin_, stdout_, stderr_}) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    pending_.clear();
    stderr_tail_.clear();
  }

  /// Ends the process: closes its stdin (a well-behaved detector exits on end of input), waits up to
  /// `grace_s`, then kills its process group and reaps it. Returns the wait status (-1 when none ran).
  int stop(double grace_s) {
    if (pid_ < 0) return -1;
    closeFd(stdin_);
    int status = 0;
    pid_t done = 0;
    const auto until =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(grace_s));
    while ((done = ::waitpid(pid_, &status, WNOHANG)) == 0 && Clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    // The group also holds what the shell started; the leader's pid stays reserved until it is reaped.
    ::kill(-pid_, SIGKILL);
    if (done == 0) {
      while ((done = ::waitpid(pid_, &status, 0)) < 0 && errno == EINTR) {}
    }
    drainStderr();
    closeFd(stdout_);
    closeFd(stderr_);
    pid_ = -1;
    return done > 0 ? status : -1;
  }

  static void closeFd(int& fd) {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }

  /// The process has closed its stdout or its stdin: it has exited or is about to. Reaps it (for its exit
  /// status) and throws.
  [[noreturn]] void failEnded(const std::string& when) {
    const int status = stop(/*grace_s=*/0.5);
    throw DetectorFailure("the process " + (status >= 0 ? describeStatus(status) : std::string("ended")) + " " + when);
  }

  [[noreturn]] void failTimeout(const std::string& id) const {
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%g", options_.timeout_s);
    throw DetectorFailure("no reply to frame " + id + " within timeout_s = " + seconds + " s; the process was killed");
  }

  int remainingMs(Clock::time_point deadline) const {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    return left <= 0 ? 0 : static_cast<int>(std::min<long long>(left + 1, 1 << 30));
  }

  void send(const std::string& text, const std::string& id, Clock::time_point deadline) {
    ScopedSigpipeBlock sigpipe;
    std::size_t sent = 0;
    while (sent < text.size()) {
      const ssize_t n = ::write(stdin_, text.data() + sent, text.size() - sent);
      if (n > 0) {
        sent += static_cast<std::size_t>(n);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && errno == EPIPE) failEnded("before frame " + id + " was sent (its stdin is closed)");
      if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) throwSystemError("writing to the process");
      pollfd fds[2] = {{stdin_, POLLOUT, 0}, {stderr_, POLLIN, 0}};
      const int ms = remainingMs(deadline);
      if (ms == 0) failTimeout(id);
      if (::poll(fds, 2, ms) < 0 && errno != EINTR) throwSystemError("poll");
      if (fds[1].revents) drainStderr();
    }
  }

  std::string receiveLine(const std::string& id, Clock::time_point deadline) {
    while (true) {
      const auto newline = pending_.find('\n');
      if (newline != std::string::npos) {
        std::string line = pending_.substr(0, newline);
        pending_.erase(0, newline + 1);
        return line;
      }
      if (pending_.size() > kMaxReplyBytes)
        throw DetectorFailure("reply to frame " + id + ": no end of line in the first " +
                              std::to_string(kMaxReplyBytes) + " bytes");
      pollfd fds[2] = {{stdout_, POLLIN, 0}, {stderr_, POLLIN, 0}};
      const int ms = remainingMs(deadline);
      if (ms == 0) failTimeout(id);
      if (::poll(fds, stderr_ >= 0 ? 2 : 1, ms) < 0) {
        if (errno == EINTR) continue;
        throwSystemError("poll");
      }
      if (fds[1].revents) drainStderr();
      if (fds[0].revents) {
        char buf[65536];
        const ssize_t n = ::read(stdout_, buf, sizeof buf);
        if (n > 0)
          pending_.append(buf, static_cast<std::size_t>(n));
        else if (n == 0)
          failEnded("before replying to frame " + id);
        else if (errno != EINTR && errno != EAGAIN && errno != EWOULDBLOCK)
          throwSystemError("reading from the process");
      }
    }
  }

  /// Reads what the process wrote to stderr so far without blocking, keeping the last stderr_tail_bytes.
  void drainStderr() {
    if (stderr_ < 0) return;
    char buf[4096];
    while (true) {
      const ssize_t n = ::read(stderr_, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        if (n == 0) closeFd(stderr_);  // end of file: the process and its children have all let go of it
        break;
      }
      stderr_tail_.append(buf, static_cast<std::size_t>(n));
      if (stderr_tail_.size() > options_.stderr_tail_bytes)
        stderr_tail_.erase(0, stderr_tail_.size() - options_.stderr_tail_bytes);
    }
  }

  ExecDetectorOptions options_;
  fs::path scratch_;
  long long frames_ = 0;  ///< request ids: 1, 2, ... over this detector's life (restarts included)
  pid_t pid_ = -1;
  int stdin_ = -1, stdout_ = -1, stderr_ = -1;
  std::string pending_;      ///< stdout read but not yet consumed as a line
  std::string stderr_tail_;  ///< the last stderr_tail_bytes of the process's stderr
};

}  // namespace

ExecDetectorOptions execDetectorOptions(const DetectorConfig& config) {
  ExecDetectorOptions o;
  ParamReader reader("exec", config.params);
  reader.text("command", o.command);
  reader.number("timeout_s", o.timeout_s, 1e-3, 3600.0);
  reader.finish();
  if (o.command.find_first_not_of(" \t") == std::string::npos)
    throw std::invalid_argument(
        "detector 'exec': params.command: missing; expected the detector's command line, e.g. "
        "--param command='python3 tools/detectors/depth_peak_detector.py'");
  return o;
}

std::vector<GraspRect> parseExecReply(const std::string& line, const std::string& expected_id) {
  PredictionLine reply;
  try {
    reply = parsePredictionLine(line);
  } catch (const std::invalid_argument& e) {
    constexpr std::size_t kQuote = 200;
    throw DetectorFailure("reply to frame " + expected_id + ": " + e.what() + " (the reply: '" +
                          line.substr(0, kQuote) + (line.size() > kQuote ? "...'" : "'") + ")");
  }
  if (reply.id != expected_id)
    throw DetectorFailure("reply to frame " + expected_id + ": id: expected '" + expected_id + "', got '" + reply.id +
                          "'");
  for (std::size_t i = 0; i < reply.grasps.size(); ++i) {
    const GraspRect& g = reply.grasps[i];
    const std::string where = "reply to frame " + expected_id + ": grasps[" + std::to_string(i) + "]";
    using Field = std::pair<const char*, double>;
    for (const auto& [key, value] :
         {Field{"x", g.x}, Field{"y", g.y}, Field{"angle", g.angle}, Field{"confidence", g.confidence}})
      if (!std::isfinite(value))
        throw DetectorFailure(where + "." + key + ": expected a finite number, got " + std::to_string(value));
    for (const auto& [key, value] : {Field{"width", g.width}, Field{"height", g.height}})
      if (!(std::isfinite(value) && value > 0))
        throw DetectorFailure(where + "." + key + ": expected a finite number > 0, got " + std::to_string(value));
  }
  return std::move(reply.grasps);
}

std::unique_ptr<Detector> makeExecDetector(const ExecDetectorOptions& options) {
  if (options.command.empty()) throw std::invalid_argument("detector 'exec': params.command: missing");
  return std::make_unique<ExecDetector>(options);
}

}  // namespace graspbench
