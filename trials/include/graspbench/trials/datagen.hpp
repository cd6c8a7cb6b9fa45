#pragma once
// Physics-labelled grasp data (`graspbench datagen`, docs/datasets.md): settled scenes are rendered, many
// grasp candidates per object are drawn from the object's geometry (antipodal chords, plus perturbed ones),
// each candidate's rectangle is turned into the grasp the trial runner would execute (rectToPose) and that
// grasp is tested with a free-floating copy of the gripper (close, lift, 3 s hold). Successes become positive
// and failures negative rectangles of a Cornell-layout dataset.

#include <cstdint>
#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "graspbench/detector/grasp_rect.hpp"
#include "graspbench/render/frame.hpp"
#include "graspbench/sim/free_gripper.hpp"
#include "graspbench/sim/grasp_planner.hpp"
#include "graspbench/sim/scene.hpp"
#include "graspbench/sim/world_renderer.hpp"
#include "graspbench/trials/perception.hpp"

namespace graspbench::trials {

struct DatagenOptions {
  int images = 100;  ///< images of the training scenes (splits "train" and "val"), numbered 0 … images−1
  /// With several training scenes, how many images each makes, in order: scene k makes the images numbered
  /// from the sum of the counts before it. Empty = one scene makes all `images`; else the counts sum to `images`.
  std::vector<int> scene_images;
  int test_images = 0;         ///< images of the test scene (split "test"), numbered images … images+test_images−1
  std::uint64_t seed = 1;      ///< every draw of image N comes from sim::trialRng(seed, N, "datagen.<purpose>")
  int grasps_per_object = 16;  ///< candidates tested per object and image
  /// Candidates per object in test images; 0 = grasps_per_object. Denser test labels cover more of the
  /// grasps that work, so that the rectangle metric rejects fewer correct predictions for lack of a match.
  int test_grasps_per_object = 0;
  int graspsPerObject(int number) const {
    return number >= images && test_grasps_per_object > 0 ? test_grasps_per_object : grasps_per_object;
  }
  /// Share of the candidates that are perturbed copies of antipodal ones (closing direction turned by
  /// 30–90°, or the centre moved 15–30 mm): plausible-looking grasps that mostly fail, i.e. negatives.
  double perturbed_fraction = 0.25;
  double val_fraction = 0.1;  ///< training-scene images drawn into "val" (each with this probability; 1 = all)
  int shard_index = 0;        ///< this process makes the images N with N % shard_count == shard_index
  int shard_count = 1;
  int jobs = 1;                     ///< worker threads (one renderer each)
  RectToPoseOptions pose;           ///< rectangle → executed grasp, as in the trials
  sim::FreeGripperOptions gripper;  ///< the physical test
  sim::GraspCandidateOptions candidates;
  bool write_point_cloud = false;  ///< also write Cornell's ASCII pcdNNNN.txt (about 15 MB per image)
};

/// One physically tested (or rejected) candidate.
struct TestedGrasp {
  GraspRect rect;           ///< in image pixels, as written to the dataset
  int object = -1;          ///< world index of the object the candidate was drawn on
  bool perturbed = false;   ///< drawn as a perturbed copy of an antipodal candidate
  bool executable = false;  ///< rectToPose gave a pose (else: not tested, written as a negative)
  sim::GraspPose pose;      ///< the executed pose (valid when executable)
  bool success = false;
  sim::FailureReason reason = sim::FailureReason::None;  ///< why the physical test failed (None: success or untested)
  PoseRejection rejection = PoseRejection::None;         ///< why rectToPose gave no pose (when not executable)
  /// The "reason" written to grasps.jsonl: "none", a sim::FailureReason code, or "not_executable: <why>".
  std::string reasonCode() const;
};

/// One generated image and its labels.
struct GeneratedImage {
  int number = 0;
  std::string split;  ///< "train", "val" or "test"
  sim::Frame frame;
  std::vector<sim::ObjectState> objects;  ///< the settled objects, world order
  std::vector<std::string> object_names;  ///< their asset names
  std::vector<TestedGrasp> grasps;
  double wall_seconds = 0;
  int tested() const;
  int positives() const;
};

/// Throws std::invalid_argument naming the option and value when `options` cannot be run (nothing to make,
/// more than Cornell's 10000 images, test images without a test scene, a bad shard, fraction or count).
void validateDatagenOptions(const DatagenOptions& options, bool has_test_scene);

/// Which split image `number` belongs to (deterministic in seed and number alone).
std::string datagenSplit(const DatagenOptions& options, int number);

/// Which training scene makes image `number` (< options.images): its index in `scene_images`, 0 when that is empty.
int datagenTrainingScene(const DatagenOptions& options, int number);

/// Makes image `number` of `scene`: places and settles the objects from the image's seed, renders,
/// draws and tests the candidates. Thread-safe for distinct renderers.
GeneratedImage generateImage(const sim::Scene& scene, const sim::FreeGripper& gripper, sim::WorldRenderer& renderer,
                             const DatagenOptions& options, int number);

struct DatagenSummary {
  int images = 0;   ///< made by this process
  long tested = 0;  ///< candidates physically tested
  long positives = 0;
  long not_executable = 0;  ///< candidates rectToPose rejected (negatives, not tested)
  double wall_seconds = 0;
  double tested_per_second = 0;                ///< tested / wall_seconds
  std::map<sim::FailureReason, long> reasons;  ///< failures of the tested candidates by reason
  bool combined = false;  ///< this process found every shard finished and wrote the dataset's root files
};

/// Makes this shard's images into `out/shard-<i>-of-<n>/` (Cornell layout, plus `pcdNNNNmask.png` object
/// masks and `grasps.jsonl` with every candidate), then `shard.json`. When every shard of the run has
/// finished, writes the dataset's root files: `objects.json`, `splits.json` (train / val / test), `camera.json`
/// and `datagen.json` (options, totals, tested grasps per second). `test_scene` may be null when
/// options.test_images is 0. Throws std::invalid_argument for bad options, std::runtime_error for I/O errors.
DatagenSummary runDatagen(const sim::Scene& train_scene, const sim::Scene* test_scene, const std::filesystem::path& out,
                          const DatagenOptions& options, std::ostream* progress = nullptr, bool progress_tty = false);

/// The same with several training scenes (for example single objects and clutter), which make the training
/// images in the counts of options.scene_images. Every scene must have the first one's camera intrinsics,
/// since one camera.json describes the dataset; std::invalid_argument names the scene that differs.
DatagenSummary runDatagen(const std::vector<const sim::Scene*>& train_scenes, const sim::Scene* test_scene,
                          const std::filesystem::path& out, const DatagenOptions& options,
                          std::ostream* progress = nullptr, bool progress_tty = false);

/// Writes the root files from the finished shards' `shard.json` files; false (and nothing written) when a
/// shard of `shard_count` has not finished.
bool combineDatagenShards(const std::filesystem::path& out, int shard_count);

}  // namespace graspbench::trials
