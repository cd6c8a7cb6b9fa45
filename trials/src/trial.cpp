#include "graspbench/trials/trial.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "graspbench/common/random.hpp"
#include "graspbench/sim/rng.hpp"
#include "graspbench/sim/world.hpp"
#include "graspbench/trials/perception.hpp"

namespace graspbench::trials {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

int presentCount(const sim::TrialWorld& world) {
  int n = 0;
  for (int i = 0; i < world.objectCount(); ++i) n += !world.object(i).removed;
  return n;
}

/// Each candidate's pose: rectToPose()'s, except that a ground-truth rectangle is executed with the pose it was
/// made from, on the object it was planned on (`planned_on`; -1 for every other candidate).
std::vector<RectPose> candidatePoses(const sim::Scene& scene, const sim::Frame& frame,
                                     const std::vector<GraspRect>& candidates,
                                     const std::vector<GroundTruthGrasp>& truth, const TrialOptions& o,
                                     std::vector<int>& planned_on) {
  std::vector<RectPose> poses;
  planned_on.assign(candidates.size(), -1);
  poses.reserve(candidates.size());
  for (const GraspRect& r : candidates) {
    poses.push_back(rectToPose(r, frame.camera, frame.depth, scene.table.topZ(), scene.workspace, o.pose));
    for (const auto& t : truth)
      if (t.rect.x == r.x && t.rect.y == r.y && t.rect.angle == r.angle && t.rect.width == r.width) {
        poses.back().pose = t.pose;
        poses.back().rejection = PoseRejection::None;
        poses.back().tight = false;  // the planner's pose, not one the depth check widened
        planned_on[poses.size() - 1] = t.object;
      }
  }
  return poses;
}

/// Tries candidates in a given order until one is executed, remembering why the others were skipped.
struct CandidateExecution {
  sim::TrialWorld& world;
  const sim::Frame& frame;
  const std::vector<RectPose>& poses;
  const std::vector<int>& planned_on;
  const TrialOptions& o;
  Attempt& a;
  Clock::time_point started;  ///< when pose conversion began: Attempt::times.execute counts from here
  std::string last_skip;
  bool any_unreachable = false;  // a candidate failed IK or left the workspace (else none was executable at all)

  /// Tries the candidates in `order` (up to max_candidates); true when one was executed, which ends the attempt.
  bool executeFirst(const std::vector<int>& order) {
    const int limit = o.max_candidates ? std::min<int>(*o.max_candidates, int(order.size())) : int(order.size());
    for (int k = 0; k < limit; ++k) {
      const int ci = order[size_t(k)];
      a.candidates_tried = std::max(a.candidates_tried, k + 1);  // distinct candidates: a retry is counted once
      const RectPose& rp = poses[size_t(ci)];
      if (!rp.pose) {
        any_unreachable |= rp.rejection == PoseRejection::OutsideWorkspace;
        last_skip = "candidate " + std::to_string(ci) + ": " + toString(rp.rejection);
        continue;
      }
      const int target = planned_on[size_t(ci)] >= 0
                             ? planned_on[size_t(ci)]
                             : aimedObject(world, frame.mask, a.candidates[size_t(ci)], rp.pose->position);
      if (target < 0) return false;
      sim::ExecutionReport report = sim::executeGrasp(world, target, *rp.pose, o.execution);
      // Unreachable is decided before anything is simulated: the world is untouched, try the next one.
      if (!report.success && report.reason == sim::FailureReason::Unreachable) {
        any_unreachable = true;
        last_skip = "candidate " + std::to_string(ci) + ": " + report.detail;
        continue;
      }
      record(ci, rp, target, std::move(report));
      return true;
    }
    return false;
  }

  /// The executed candidate and its outcome into the attempt.
  void record(int ci, const RectPose& rp, int target, sim::ExecutionReport report) {
    a.chosen = ci;
    a.pose = rp.pose;
    a.tight = rp.tight;
    a.target = target;
    a.object = world.objectAsset(target).spec.name;
    a.success = report.success;
    a.reason = report.success ? sim::FailureReason::None : report.reason;
    a.detail = report.detail;
    a.times.execute_sim = report.sim_approach + report.sim_close + report.sim_hold + report.sim_removal;
    if (o.execution.shake.enabled) a.times.execute_sim += report.sim_shake;
    a.execution = std::move(report);
    a.times.execute = since(started);
  }
};

/// One detect-select-execute attempt in the world as it is.
void attempt(const sim::Scene& scene, sim::TrialWorld& world, Detector& detector, sim::WorldRenderer& renderer,
             std::mt19937_64& noise_rng, std::mt19937_64& policy_rng, std::uint64_t detector_seed,
             const TrialOptions& o, Attempt& a) {
  auto t = Clock::now();
  const sim::Frame frame = renderer.render(world, noise_rng);
  a.times.render = since(t);
  a.rgb = frame.rgb;

  t = Clock::now();
  std::vector<GroundTruthGrasp> truth;
  const RgbdImage image = detectorInputFor(detector, frame, world, o.pose.opening_margin, truth);
  detector.reseed(detector_seed);
  a.candidates = detector.detect(image);
  a.times.detect = since(t);
  if (a.candidates.empty()) {
    a.reason = sim::FailureReason::NoGrasp;
    a.detail = "the detector returned no candidate";
    return;
  }

  t = Clock::now();
  std::vector<int> planned_on;
  std::vector<RectPose> poses = candidatePoses(scene, frame, a.candidates, truth, o, planned_on);
  CandidateExecution execution{world, frame, poses, planned_on, o, a, t};
  const std::vector<int> order = candidateOrder(a.candidates, poses, o.policy, policy_rng);
  if (!order.empty() && execution.executeFirst(order)) return;
  bool any_candidate = !order.empty();  // the policy admitted some candidate in either pass
  // Holes in the depth image were read as the surface beside them (RectToPoseOptions::hole_window). When that
  // left nothing executable, the candidates whose pads it blocked get a second pass with holes read as clear:
  // a grasp the sensor cannot confirm is tried rather than none.
  const std::vector<bool> retried = retryBlockedWithHolesClear(a.candidates, poses, frame.camera, frame.depth,
                                                               scene.table.topZ(), scene.workspace, o.pose);
  if (std::find(retried.begin(), retried.end(), true) != retried.end()) {
    std::vector<int> retry = candidateOrder(a.candidates, poses, o.policy, policy_rng);
    retry.erase(std::remove_if(retry.begin(), retry.end(), [&](int i) { return !retried[size_t(i)]; }), retry.end());
    if (!retry.empty() && execution.executeFirst(retry)) return;
    any_candidate |= !retry.empty();
  }
  a.times.execute = since(t);
  if (!any_candidate) {
    a.reason = sim::FailureReason::NoGrasp;
    a.detail = "no candidate with confidence above " + std::to_string(o.policy.threshold) + " inside the workspace";
    return;
  }
  // Unreachable when some candidate was a real grasp the arm cannot make; no_grasp when none was a grasp
  // the gripper could make anywhere (too wide, no depth).
  a.reason = execution.any_unreachable ? sim::FailureReason::Unreachable : sim::FailureReason::NoGrasp;
  a.detail =
      "none of " + std::to_string(a.candidates_tried) + " candidates is executable (last: " + execution.last_skip + ")";
}

}  // namespace

std::vector<int> candidateOrder(const std::vector<GraspRect>& rects, const std::vector<RectPose>& poses,
                                const SelectionPolicy& policy, std::mt19937_64& policy_rng) {
  std::vector<int> order;
  if (policy.kind == SelectionPolicy::Kind::MostConfident) {
    for (int i = 0; i < static_cast<int>(rects.size()); ++i) order.push_back(i);
  } else {
    for (int i = 0; i < static_cast<int>(rects.size()); ++i)
      if (rects[size_t(i)].confidence > policy.threshold && poses[size_t(i)].pose) order.push_back(i);
    // Trying the shuffled list in order is a uniform random choice among the executable candidates.
    random::shuffle(order.begin(), order.end(), policy_rng);
  }
  // Grasps that leave the pads no side clearance come last: they shove the object more often (RectPose::tight).
  std::stable_partition(order.begin(), order.end(), [&](int i) { return !poses[size_t(i)].tight; });
  return order;
}

SelectionPolicy SelectionPolicy::parse(const std::string& text) {
  SelectionPolicy p;
  if (text == "most-confident") return p;
  const std::string prefix = "random-above:";
  if (text.rfind(prefix, 0) == 0) {
    const std::string num = text.substr(prefix.size());
    size_t used = 0;
    double t = std::numeric_limits<double>::quiet_NaN();
    try {
      t = std::stod(num, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != num.size() || num.empty() || !(t >= 0 && t < 1))
      throw std::invalid_argument("--policy: " + text +
                                  ": expected a threshold in [0, 1) after 'random-above:', got '" + num + "'");
    p.kind = Kind::RandomAbove;
    p.threshold = t;
    return p;
  }
  throw std::invalid_argument("--policy: expected 'most-confident' or 'random-above:<threshold>', got '" + text + "'");
}

std::string SelectionPolicy::toString() const {
  if (kind == Kind::MostConfident) return "most-confident";
  char buf[64];
  std::snprintf(buf, sizeof buf, "random-above:%g", threshold);
  return buf;
}

namespace {

/// A trial's record before anything ran: its index and the seeds of each purpose, from the run seed.
TrialResult seededTrial(std::uint64_t run_seed, int trial_index) {
  TrialResult r;
  r.trial = trial_index;
  r.run_seed = run_seed;
  const auto idx = static_cast<std::uint64_t>(trial_index);
  r.placement_seed = sim::trialSeed(run_seed, idx, "placement");
  r.noise_seed = sim::trialSeed(run_seed, idx, "noise");
  r.detector_seed = sim::trialSeed(run_seed, idx, "detector");
  r.policy_seed = sim::trialSeed(run_seed, idx, "policy");
  return r;
}

/// A fresh world with the trial's objects placed and settled, what was placed recorded in `r` and the time in
/// `first`; nullptr when placing failed or blew up, with that failure recorded as the trial's only attempt.
std::unique_ptr<sim::TrialWorld> placedWorld(const sim::Scene& scene, std::mt19937_64& placement_rng, TrialResult& r,
                                             Attempt& first) {
  std::unique_ptr<sim::TrialWorld> world;
  try {
    auto t = Clock::now();
    world = std::make_unique<sim::TrialWorld>(scene);
    world->placeObjects(placement_rng);
    first.times.reset = since(t);
    first.times.reset_sim = world->time();
    // Objects that fell off the table while settling (a pile's walls gone) are out of the world: not placed.
    r.objects_placed = presentCount(*world);
    for (int i = 0; i < world->objectCount(); ++i) {
      if (world->object(i).removed) continue;
      r.placed.push_back(world->objectAsset(i).spec.name);
      r.placed_tags.push_back(world->objectAsset(i).spec.tags);
    }
    if (world->unstable()) {
      first.reason = sim::FailureReason::PhysicsUnstable;
      first.detail = "the simulation blew up while the objects settled";
      r.attempts.push_back(std::move(first));
      return nullptr;
    }
  } catch (const std::exception& e) {
    first.reason = sim::FailureReason::Error;
    first.detail = std::string("while placing the objects: ") + e.what();
    r.attempts.push_back(std::move(first));
    return nullptr;
  }
  return world;
}

/// attempt() with a failure of the detector or of anything else recorded as the attempt's reason.
void recordedAttempt(const sim::Scene& scene, sim::TrialWorld& world, Detector& detector, sim::WorldRenderer& renderer,
                     std::mt19937_64& noise_rng, std::mt19937_64& policy_rng, std::uint64_t detector_seed,
                     const TrialOptions& o, Attempt& a) {
  try {
    attempt(scene, world, detector, renderer, noise_rng, policy_rng, detector_seed, o, a);
  } catch (const DetectorFailure& e) {
    a.success = false;
    a.reason = sim::FailureReason::DetectorError;
    a.detail = e.what();
  } catch (const std::exception& e) {
    a.success = false;
    a.reason = sim::FailureReason::Error;
    a.detail = e.what();
  }
}

/// Between two attempts of a clutter round: the grasped object leaves the world, the arm goes home with open
/// fingers, objects that fell off the table or left the workspace are taken out (they count as not cleared),
/// the rest settles. Its time goes to the last attempt. False when the round must end here (a failure, recorded
/// as an attempt of its own, or nothing left on the table).
bool resetBetweenAttempts(const sim::Scene& scene, sim::TrialWorld& world, const Eigen::VectorXd& home, int grasped,
                          const TrialOptions& o, TrialResult& r) {
  auto t = Clock::now();
  const double sim_before = world.time();
  try {
    if (grasped >= 0) world.removeObject(grasped);
    world.robot().setFingerOpening(scene.gripper.max_opening);
    world.stepFor(0.2);
    world.robot().resetPosture(home, scene.gripper.max_opening);
    for (int i = 0; i < world.objectCount(); ++i) {
      if (world.object(i).removed) continue;
      const Eigen::Vector3d p = world.objectPose(i).translation();
      if (!scene.workspace.contains(p) || p.z() < scene.table.topZ() - 0.02) world.removeObject(i);
    }
    world.stepFor(o.between_attempts_settle);
  } catch (const std::exception& e) {
    Attempt err;
    err.reason = sim::FailureReason::Error;
    err.detail = std::string("while resetting between attempts: ") + e.what();
    r.attempts.push_back(std::move(err));
    return false;
  }
  r.attempts.back().times.reset += since(t);
  r.attempts.back().times.reset_sim += world.time() - sim_before;
  if (world.unstable()) {
    Attempt u;
    u.reason = sim::FailureReason::PhysicsUnstable;
    u.detail = "the simulation blew up while resetting between attempts";
    r.attempts.push_back(std::move(u));
    return false;
  }
  return presentCount(world) > 0;
}

}  // namespace

TrialResult runTrial(const sim::Scene& scene, Detector& detector, sim::WorldRenderer& renderer, std::uint64_t run_seed,
                     int trial_index, const TrialOptions& options) {
  TrialOptions o = options;
  o.pose = withGripper(options.pose, scene.gripper);  // the gripper read from the scene's URDF
  const auto t_start = Clock::now();
  TrialResult r = seededTrial(run_seed, trial_index);
  std::mt19937_64 placement_rng(r.placement_seed), noise_rng(r.noise_seed), policy_rng(r.policy_seed);

  Attempt first;
  const std::unique_ptr<sim::TrialWorld> world = placedWorld(scene, placement_rng, r, first);
  if (!world) {
    r.wall_seconds = since(t_start);
    return r;
  }

  const Eigen::VectorXd home = scene.robot.home.size() ? scene.robot.home : world->robot().armPositions();
  const int max_attempts = !o.clutter ? 1 : (o.max_attempts ? *o.max_attempts : 2 * r.objects_placed);
  int consecutive_failures = 0;
  for (int k = 0; k < max_attempts; ++k) {
    Attempt a = k == 0 ? std::move(first) : Attempt{};
    const std::uint64_t detector_seed =
        k == 0 ? r.detector_seed : sim::mixSeed(r.detector_seed + static_cast<std::uint64_t>(k));
    recordedAttempt(scene, *world, detector, renderer, noise_rng, policy_rng, detector_seed, o, a);
    const bool success = a.success;
    // A failed detector ends a clutter round too: its next frame (the next trial) restarts it.
    const bool fatal = a.reason == sim::FailureReason::Error || a.reason == sim::FailureReason::DetectorError ||
                       a.reason == sim::FailureReason::PhysicsUnstable;
    if (success) ++r.cleared;
    consecutive_failures = success ? 0 : consecutive_failures + 1;
    const int target = a.target;
    r.attempts.push_back(std::move(a));
    // A round ends (VGN's rules) when the detector finds no grasp or after max_consecutive_failures in a row.
    const bool no_grasp = r.attempts.back().reason == sim::FailureReason::NoGrasp;
    if (!o.clutter || fatal || no_grasp || consecutive_failures >= o.max_consecutive_failures) break;
    if (!resetBetweenAttempts(scene, *world, home, success ? target : -1, o, r)) break;
  }
  r.wall_seconds = since(t_start);
  return r;
}

}  // namespace graspbench::trials
