#pragma once
// One trial of the paper's robot experiment: reset the world from the trial's seed, render, detect, pick
// a candidate by the selection policy, execute it and score it — or, for clutter scenes, a round of such
// attempts that removes one grasped object per success.

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "graspbench/detector/detector.hpp"
#include "graspbench/sim/grasp_execution.hpp"
#include "graspbench/sim/scene.hpp"
#include "graspbench/sim/world_renderer.hpp"
#include "graspbench/trials/perception.hpp"

namespace graspbench::trials {

/// Which candidate is executed.
struct SelectionPolicy {
  enum class Kind {
    MostConfident,  ///< candidates in the detector's order (descending confidence); the first executable one
    RandomAbove,    ///< a random candidate with confidence > threshold whose grasp point lies in the workspace
  };
  Kind kind = Kind::MostConfident;
  double threshold = 0.9;  ///< for RandomAbove, exclusive

  /// "most-confident" or "random-above:<t>" with t in [0, 1); throws std::invalid_argument naming the text.
  static SelectionPolicy parse(const std::string& text);
  std::string toString() const;
};

/// The order in which an attempt tries the candidates `rects` (with their poses): MostConfident keeps the
/// detector's order, RandomAbove shuffles the executable ones above its threshold (draws from `policy_rng`
/// only). Either way candidates whose pose is RectPose::tight come after the others, in the same relative order.
std::vector<int> candidateOrder(const std::vector<GraspRect>& rects, const std::vector<RectPose>& poses,
                                const SelectionPolicy& policy, std::mt19937_64& policy_rng);

struct TrialOptions {
  sim::ExecutionOptions execution;  ///< thresholds and durations of execution and scoring (3 s hold, 1 N, ...)
  RectToPoseOptions pose;           ///< rectangle → grasp pose
  SelectionPolicy policy;
  /// Most candidates considered per attempt (rejected and unreachable ones included); unset = all of them.
  std::optional<int> max_candidates;
  /// Clutter round: attempts continue until the table is clear, the detector finds no grasp, or this many
  /// consecutive failures (VGN's protocol: 2).
  bool clutter = false;
  int max_consecutive_failures = 2;
  /// Clutter round: most attempts; unset = twice the number of placed objects.
  std::optional<int> max_attempts;
  /// Seconds simulated after an attempt (fingers opened, arm back home) before the next one, s.
  double between_attempts_settle = 0.5;
};

/// Wall-clock (and simulated) seconds spent in each stage of one attempt.
struct StageTimes {
  double reset = 0;        ///< s wall: world construction, placement and settling (first attempt only)
  double render = 0;       ///< s wall
  double detect = 0;       ///< s wall
  double execute = 0;      ///< s wall in planning and executeGrasp() (all candidates tried)
  double execute_sim = 0;  ///< s of simulated time of the executed grasp
  double reset_sim = 0;    ///< s of simulated settling (placement, between attempts)
};

/// One grasp attempt: what was seen, chosen, executed and how it ended.
struct Attempt {
  bool success = false;
  sim::FailureReason reason = sim::FailureReason::None;  ///< None on success; written as its code (sim::toString)
  std::string detail;  ///< a sentence on what happened (or the exception's message for Error)
  int target =
      -1;  ///< world object index of the target (the object the rectangle covers most, else the one nearest the grasp point), -1 if none
  std::string object;                  ///< the target's object name, empty if none
  std::vector<GraspRect> candidates;   ///< all rectangles the detector returned, in its order
  std::optional<int> chosen;           ///< index into candidates of the executed rectangle
  std::optional<sim::GraspPose> pose;  ///< its world grasp pose
  bool tight = false;                  ///< that pose left the pads no side clearance (RectPose::tight)
  int candidates_tried = 0;            ///< candidates considered up to and including the executed one
  sim::ExecutionReport execution;      ///< the executed grasp's report (forces, flags, simulated stage times)
  StageTimes times;
  cv::Mat rgb;  ///< the RGB frame the detector saw (for thumbnails; not serialised)
};

/// A trial (single-object scene: one attempt) or a clutter round (several attempts).
struct TrialResult {
  int trial = 0;
  std::uint64_t run_seed = 0;
  std::uint64_t placement_seed = 0, noise_seed = 0, detector_seed = 0,
                policy_seed = 0;  ///< trialSeed() of each purpose
  int objects_placed = 0;
  std::vector<std::string> placed;                    ///< object name of each placed object, in world order
  std::vector<std::vector<std::string>> placed_tags;  ///< their tags (e.g. "fits", "too_wide"), same order
  std::vector<Attempt> attempts;                      ///< at least one
  int cleared = 0;                                    ///< objects removed by successful grasps
  double wall_seconds = 0;
  /// Outcome of a single-object trial: the first attempt's.
  bool success() const { return !attempts.empty() && attempts.front().success; }
};

/// Runs trial `trial_index` of a run with seed `run_seed`. Every random draw comes from
/// sim::trialRng(run_seed, trial_index, purpose) for purposes "placement", "noise", "detector", "policy", so
/// the result depends only on those two numbers (not on the thread or the other trials). An exception inside
/// the trial is caught and recorded as FailureReason::Error with its message (DetectorFailure as DetectorError);
/// physics trouble is PhysicsUnstable.
TrialResult runTrial(const sim::Scene& scene, Detector& detector, sim::WorldRenderer& renderer, std::uint64_t run_seed,
                     int trial_index, const TrialOptions& options = {});

}  // namespace graspbench::trials
