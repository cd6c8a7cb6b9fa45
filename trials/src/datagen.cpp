#include "graspbench/trials/datagen.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <tuple>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "graspbench/common/atomic_file.hpp"
#include "graspbench/common/worker_pool.hpp"
#include "graspbench/common/build_info.hpp"
#include "graspbench/common/random.hpp"
#include "graspbench/detector/dataset.hpp"
#include "graspbench/detector/grasp_rect_json.hpp"
#include "graspbench/sim/rng.hpp"
#include "graspbench/trials/runner.hpp"
#include "progress.hpp"

namespace graspbench::trials {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;

std::string shardFolder(int index, int count) {
  return "shard-" + std::to_string(index) + "-of-" + std::to_string(count);
}

std::string sampleId(int number) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "pcd%04d", number);
  return buf;
}

using random::uniformIndex;

/// Candidates that look alike to the camera (same centre within 3 px, angle within 10°, width within 4 px)
/// are one rectangle for the dataset; the first (best-scored) one stands for them.
std::vector<sim::GraspPose> distinctInImage(const std::vector<sim::GraspPose>& poses, const sim::PinholeCamera& camera,
                                            double opening_margin) {
  std::set<std::tuple<long, long, long, long>> seen;
  std::vector<sim::GraspPose> out;
  for (const auto& p : poses) {
    const auto r = projectGrasp(p, camera, opening_margin, 0.0);  // only centre, angle and width are compared
    if (!r) continue;
    double deg = std::fmod(r->angle * 180.0 / M_PI, 180.0);
    if (deg < 0) deg += 180.0;
    const auto key = std::make_tuple(std::lround(r->x / 3.0), std::lround(r->y / 3.0), std::lround(deg / 10.0) % 18,
                                     std::lround(r->width / 4.0));
    if (seen.insert(key).second) out.push_back(p);
  }
  return out;
}

/// A copy of `g` turned by 30–90° about the approach, or moved 15–30 mm across or along the jaw.
sim::GraspPose perturb(const sim::GraspPose& g, std::mt19937_64& rng) {
  sim::GraspPose p = g;
  const double sign = (rng() & 1) ? 1.0 : -1.0;
  const int kind = static_cast<int>(uniformIndex(rng, 3));
  if (kind == 0) {
    p.yaw += sign * sim::uniform(rng, 30.0, 90.0) * M_PI / 180.0;
  } else {
    const Eigen::Matrix3d axes = g.orientation();
    const Eigen::Vector3d dir = kind == 1 ? axes.col(1) : axes.col(0);  // closing direction or jaw
    p.position += sign * sim::uniform(rng, 0.015, 0.030) * dir;
  }
  return p;
}

/// Images per training scene: options.scene_images, or all the images from the one scene.
std::vector<int> trainingSceneCounts(const DatagenOptions& o) {
  return o.scene_images.empty() ? std::vector<int>{o.images} : o.scene_images;
}

/// The intrinsics camera.json records for a dataset.
json cameraJson(const sim::PinholeCamera& c) {
  return {{"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}};
}

json poseJson(const sim::GraspPose& p) {
  return {{"position", {p.position.x(), p.position.y(), p.position.z()}},
          {"approach", {p.approach.x(), p.approach.y(), p.approach.z()}},
          {"yaw", p.yaw},
          {"opening", p.opening}};
}

void writeJsonAtomically(const fs::path& file, const json& j) { writeFileAtomically(file, j.dump(2) + "\n"); }

/// Failure counts keyed by reason code, as shard.json stores them.
json reasonCounts(const std::map<sim::FailureReason, long>& counts) {
  json j = json::object();
  for (const auto& [reason, count] : counts) j[sim::toString(reason)] = count;
  return j;
}

}  // namespace

void validateDatagenOptions(const DatagenOptions& o, bool has_test_scene) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("datagen: " + what); };
  if (o.images < 0 || o.test_images < 0 || o.images + o.test_images <= 0)
    fail("expected images + test_images > 0, got " + std::to_string(o.images) + " + " + std::to_string(o.test_images));
  if (o.images + o.test_images > 10000)
    fail("Cornell numbering holds at most 10000 images, asked for " + std::to_string(o.images + o.test_images));
  if (o.test_images > 0 && !has_test_scene) fail("test_images > 0 needs a test scene");
  if (o.grasps_per_object < 1) fail("grasps_per_object: expected >= 1, got " + std::to_string(o.grasps_per_object));
  if (o.test_grasps_per_object < 0)
    fail("test_grasps_per_object: expected >= 0 (0 = grasps_per_object), got " +
         std::to_string(o.test_grasps_per_object));
  if (!(o.perturbed_fraction >= 0 && o.perturbed_fraction <= 1))
    fail("perturbed_fraction: expected in [0, 1], got " + std::to_string(o.perturbed_fraction));
  if (!(o.val_fraction >= 0 && o.val_fraction <= 1))
    fail("val_fraction: expected in [0, 1], got " + std::to_string(o.val_fraction));
  if (o.shard_count < 1 || o.shard_index < 0 || o.shard_index >= o.shard_count)
    fail("shard: expected 0 <= index < count, got " + std::to_string(o.shard_index) + "/" +
         std::to_string(o.shard_count));
  if (o.jobs < 1) fail("jobs: expected >= 1, got " + std::to_string(o.jobs));
  if (!o.scene_images.empty()) {
    long sum = 0;
    for (int n : o.scene_images) {
      if (n < 0) fail("scene_images: expected counts >= 0, got " + std::to_string(n));
      sum += n;
    }
    if (sum != o.images)
      fail("scene_images: the training scenes' counts sum to " + std::to_string(sum) +
           ", expected images = " + std::to_string(o.images));
  }
}

int datagenTrainingScene(const DatagenOptions& o, int number) {
  int first = 0;
  for (std::size_t k = 0; k < o.scene_images.size(); ++k) {
    first += o.scene_images[k];
    if (number < first) return static_cast<int>(k);
  }
  return 0;
}

std::string TestedGrasp::reasonCode() const {
  return executable ? sim::toString(reason) : "not_executable: " + toString(rejection);
}

int GeneratedImage::tested() const {
  return static_cast<int>(
      std::count_if(grasps.begin(), grasps.end(), [](const TestedGrasp& g) { return g.executable; }));
}
int GeneratedImage::positives() const {
  return static_cast<int>(std::count_if(grasps.begin(), grasps.end(), [](const TestedGrasp& g) { return g.success; }));
}

std::string datagenSplit(const DatagenOptions& o, int number) {
  if (number >= o.images) return "test";
  auto rng = sim::trialRng(o.seed, static_cast<std::uint64_t>(number), "datagen.split");
  return sim::uniform(rng, 0.0, 1.0) < o.val_fraction ? "val" : "train";
}

GeneratedImage generateImage(const sim::Scene& scene, const sim::FreeGripper& gripper, sim::WorldRenderer& renderer,
                             const DatagenOptions& o, int number) {
  const auto t0 = Clock::now();
  const auto n = static_cast<std::uint64_t>(number);
  auto placement_rng = sim::trialRng(o.seed, n, "datagen.placement");
  auto noise_rng = sim::trialRng(o.seed, n, "datagen.noise");
  auto candidate_rng = sim::trialRng(o.seed, n, "datagen.candidates");

  GeneratedImage img;
  img.number = number;
  img.split = datagenSplit(o, number);
  sim::TrialWorld world(scene);
  world.placeObjects(placement_rng);
  img.frame = renderer.render(world, noise_rng);
  // The objects still in the world: placement may remove some (a piled object that rolled off the table), and
  // img.objects, img.object_names and TestedGrasp::object all count only those that stayed.
  img.objects = sim::objectStates(world);
  std::vector<int> world_index;
  for (int i = 0; i < world.objectCount(); ++i)
    if (!world.object(i).removed) world_index.push_back(i), img.object_names.push_back(world.objectAsset(i).spec.name);
  const sim::PinholeCamera& camera = img.frame.camera;

  const int per_object = o.graspsPerObject(number);
  const int perturbed = static_cast<int>(std::lround(per_object * o.perturbed_fraction));
  for (int target = 0; target < static_cast<int>(world_index.size()); ++target) {
    std::vector<sim::GraspPose> pool = distinctInImage(
        sim::geometricGraspCandidates(world, world_index[static_cast<std::size_t>(target)], o.candidates), camera,
        o.pose.opening_margin);
    if (pool.empty()) continue;
    // Antipodal candidates drawn without replacement (a partial Fisher–Yates shuffle), then perturbed copies.
    std::vector<std::pair<sim::GraspPose, bool>> drawn;
    const int antipodal = std::min<int>(per_object - perturbed, static_cast<int>(pool.size()));
    for (int k = 0; k < antipodal; ++k) {
      std::swap(pool[static_cast<std::size_t>(k)],
                pool[static_cast<std::size_t>(k) + uniformIndex(candidate_rng, pool.size() - k)]);
      drawn.emplace_back(pool[static_cast<std::size_t>(k)], false);
    }
    for (int k = 0; k < per_object - antipodal; ++k)
      drawn.emplace_back(perturb(pool[uniformIndex(candidate_rng, pool.size())], candidate_rng), true);

    for (const auto& [candidate, is_perturbed] : drawn) {
      TestedGrasp t;
      t.object = target;
      t.perturbed = is_perturbed;
      const auto rect = projectGrasp(candidate, camera, o.pose.opening_margin, scene.gripper.pad_length);
      if (!rect) continue;
      t.rect = *rect;
      t.rect.branch = "datagen";
      const RectPose rp = rectToPose(t.rect, camera, img.frame.depth, scene.table.topZ(), scene.workspace,
                                     withGripper(o.pose, scene.gripper));
      if (!rp.pose) {
        t.rejection = rp.rejection;
      } else {
        t.executable = true;
        t.pose = *rp.pose;
        const sim::FreeGripperResult res = gripper.test(img.objects, target, t.pose, o.gripper);
        t.success = res.success;
        t.reason = res.reason;
      }
      img.grasps.push_back(std::move(t));
    }
  }
  img.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return img;
}

DatagenSummary runDatagen(const sim::Scene& train_scene, const sim::Scene* test_scene, const fs::path& out,
                          const DatagenOptions& o, std::ostream* progress, bool progress_tty) {
  return runDatagen(std::vector<const sim::Scene*>{&train_scene}, test_scene, out, o, progress, progress_tty);
}

namespace {

/// One training scene per scene_images count, all with the first one's camera (one camera.json describes the
/// dataset).
void checkTrainingScenes(const std::vector<const sim::Scene*>& train_scenes, const std::vector<int>& scene_counts) {
  if (train_scenes.size() != scene_counts.size() || std::count(train_scenes.begin(), train_scenes.end(), nullptr) > 0)
    throw std::invalid_argument("datagen: expected " + std::to_string(scene_counts.size()) +
                                " training scene(s), one per scene_images count, got " +
                                std::to_string(train_scenes.size()));
  const sim::Scene& train_scene = *train_scenes.front();
  for (const sim::Scene* s : train_scenes) {
    const auto& a = train_scene.camera;
    const auto& b = s->camera;
    if (cameraJson(a) != cameraJson(b))
      throw std::invalid_argument("datagen: " + s->path + ": camera intrinsics " + std::to_string(b.width) + "x" +
                                  std::to_string(b.height) + " fx " + std::to_string(b.fx) + " differ from " +
                                  train_scene.path + "'s (" + std::to_string(a.width) + "x" + std::to_string(a.height) +
                                  " fx " + std::to_string(a.fx) + "); one dataset has one camera");
  }
}

/// This shard's image numbers in an order that interleaves the scenes (each image at its relative position
/// within its scene, the test scene last in the list), so that the progress bar's estimate, which assumes the
/// images made so far are typical, holds when a pile image costs 15 times a single-object one. The images and
/// files do not depend on it.
std::vector<int> interleavedImageNumbers(const std::vector<int>& scene_counts, const DatagenOptions& o) {
  std::vector<int> counts = scene_counts;
  counts.push_back(o.test_images);
  std::vector<std::pair<double, int>> ordered;  // (position within its scene, image number)
  for (std::size_t k = 0, first = 0; k < counts.size(); first += static_cast<std::size_t>(counts[k]), ++k)
    for (int i = 0; i < counts[k]; ++i) {
      const int n = static_cast<int>(first) + i;
      if (n % o.shard_count == o.shard_index) ordered.emplace_back((i + 0.5) / counts[k], n);
    }
  std::stable_sort(ordered.begin(), ordered.end());
  std::vector<int> numbers;
  for (const auto& [position, n] : ordered) numbers.push_back(n);
  return numbers;
}

/// What an image's files and grasps.jsonl line hold, made before the writer's lock is taken.
struct ImageOutput {
  std::vector<GraspRect> positives, negatives;
  json grasps, objects;
  std::string object;  // the Cornell object name: the first object's, or "none"
  cv::Mat mask;        // 255 on the objects
};

ImageOutput imageOutput(const GeneratedImage& img, const sim::Scene& scene) {
  ImageOutput out;
  out.grasps = json::array();
  for (const TestedGrasp& g : img.grasps) {
    (g.success ? out.positives : out.negatives).push_back(g.rect);
    json jg = {{"rect", graspRectToJson(g.rect)}, {"object", img.object_names.at(static_cast<std::size_t>(g.object))},
               {"object_index", g.object},        {"perturbed", g.perturbed},
               {"executable", g.executable},      {"success", g.success},
               {"reason", g.reasonCode()}};
    if (g.executable) jg["pose"] = poseJson(g.pose);
    out.grasps.push_back(std::move(jg));
  }
  out.objects = json::array();
  for (std::size_t k = 0; k < img.objects.size(); ++k) {
    const Eigen::Isometry3d& p = img.objects[k].pose;
    const Eigen::Quaterniond q(p.linear());
    out.objects.push_back({{"name", img.object_names[k]},
                           {"asset", scene.object_files.at(static_cast<std::size_t>(img.objects[k].asset_index))},
                           {"position", {p.translation().x(), p.translation().y(), p.translation().z()}},
                           {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}});
  }
  out.object = img.object_names.empty() ? "none" : img.object_names.front();
  out.mask = cv::Mat(img.frame.mask.size(), CV_8UC1, cv::Scalar(0));
  if (!img.frame.mask.empty()) out.mask.setTo(255, img.frame.mask >= sim::mask_id::kFirstObject);
  return out;
}

/// Beside the Cornell files (which readers ignore): the objects' mask, for the RGN's segmentation loss.
void writeMask(const fs::path& shard_dir, int number, const cv::Mat& mask) {
  char folder[8];
  std::snprintf(folder, sizeof folder, "%02d", number / 100);
  const fs::path mask_file = shard_dir / folder / (sampleId(number) + "mask.png");
  if (!cv::imwrite(mask_file.string(), mask)) throw std::runtime_error(mask_file.string() + ": cannot write");
}

/// The image's line of grasps.jsonl.
json imageRecord(const GeneratedImage& img, const sim::Scene& scene, const ImageOutput& out) {
  return {{"id", sampleId(img.number)},
          {"number", img.number},
          {"split", img.split},
          {"scene", scene.path},
          {"objects", out.objects},
          {"grasps", out.grasps},
          {"positives", out.positives.size()},
          {"negatives", out.negatives.size()},
          {"tested", img.tested()},
          {"wall_seconds", img.wall_seconds}};
}

void countImage(const GeneratedImage& img, DatagenSummary& summary) {
  summary.images++;
  summary.tested += img.tested();
  summary.positives += img.positives();
  for (const TestedGrasp& g : img.grasps) {
    if (!g.executable)
      summary.not_executable++;
    else if (!g.success)
      summary.reasons[g.reason]++;
  }
}

/// grasps.jsonl: one line per image, in image number order.
void writeGraspLines(const fs::path& shard_dir, const std::map<int, json>& records) {
  std::ofstream lines(shard_dir / "grasps.jsonl");
  for (const auto& [number, record] : records) lines << record.dump() << "\n";
  if (!lines) throw std::runtime_error((shard_dir / "grasps.jsonl").string() + ": write failed");
}

/// shard.json: the options, the scenes, this shard's totals and its images by split.
json shardJson(const std::vector<const sim::Scene*>& train_scenes, const std::vector<int>& scene_counts,
               const sim::Scene* test_scene, const DatagenOptions& o, const DatagenSummary& summary,
               const std::map<int, json>& records) {
  const sim::Scene& train_scene = *train_scenes.front();
  json scenes = json::array();
  for (std::size_t k = 0; k < train_scenes.size(); ++k)
    scenes.push_back(
        {{"path", train_scenes[k]->path}, {"hash", train_scenes[k]->contentHash()}, {"images", scene_counts[k]}});
  json shard = {{"shard_index", o.shard_index},
                {"shard_count", o.shard_count},
                {"seed", o.seed},
                {"images", o.images},
                {"test_images", o.test_images},
                {"grasps_per_object", o.grasps_per_object},
                {"test_grasps_per_object", o.graspsPerObject(o.images)},
                {"perturbed_fraction", o.perturbed_fraction},
                {"val_fraction", o.val_fraction},
                {"jobs", o.jobs},
                {"train_scene", train_scene.path},
                {"train_scene_hash", train_scene.contentHash()},
                {"train_scenes", scenes},
                {"test_scene", test_scene ? test_scene->path : ""},
                {"test_scene_hash", test_scene ? test_scene->contentHash() : ""},
                {"git_commit", buildGitDescription()},
                {"made", summary.images},
                {"tested", summary.tested},
                {"positives", summary.positives},
                {"not_executable", summary.not_executable},
                {"failure_reasons", reasonCounts(summary.reasons)},
                {"wall_seconds", summary.wall_seconds},
                {"tested_per_second", summary.tested_per_second},
                {"camera", cameraJson(train_scene.camera)}};
  json splits = json::object();
  for (const auto& [number, record] : records) splits[record["split"].get<std::string>()].push_back(sampleId(number));
  shard["splits"] = splits;
  return shard;
}

}  // namespace

DatagenSummary runDatagen(const std::vector<const sim::Scene*>& train_scenes, const sim::Scene* test_scene,
                          const fs::path& out, const DatagenOptions& o, std::ostream* progress, bool progress_tty) {
  validateDatagenOptions(o, test_scene != nullptr);
  const std::vector<int> scene_counts = trainingSceneCounts(o);
  checkTrainingScenes(train_scenes, scene_counts);
  const fs::path shard_dir = out / shardFolder(o.shard_index, o.shard_count);
  fs::create_directories(shard_dir);
  const std::vector<int> numbers = interleavedImageNumbers(scene_counts, o);

  std::vector<std::unique_ptr<sim::FreeGripper>> train_grippers;
  for (const sim::Scene* s : train_scenes) train_grippers.push_back(std::make_unique<sim::FreeGripper>(*s));
  std::unique_ptr<sim::FreeGripper> test_gripper;
  if (test_scene && o.test_images > 0) test_gripper = std::make_unique<sim::FreeGripper>(*test_scene);

  CornellWriter writer(shard_dir, CornellWriteOptions{o.write_point_cloud});
  std::mutex mutex;
  std::map<int, json> records;  // written sorted by image number, so the file does not depend on --jobs
  DatagenSummary summary;
  cli::ProgressBar bar(progress, progress_tty, "images", static_cast<int>(numbers.size()));
  const auto t0 = Clock::now();

  // One OSMesa context per thread and scene, made when the thread first renders that scene.
  struct Renderers {
    std::vector<std::unique_ptr<sim::WorldRenderer>> train;
    std::unique_ptr<sim::WorldRenderer> test;
  };
  forEachOnWorkers(
      o.jobs, numbers.size(),
      [&](int) {
        return Renderers{std::vector<std::unique_ptr<sim::WorldRenderer>>(train_scenes.size()), nullptr};
      },
      [&](Renderers& renderers, int, std::size_t i) {
        const int number = numbers[i];
        const bool is_test = number >= o.images;
        const auto k = static_cast<std::size_t>(is_test ? 0 : datagenTrainingScene(o, number));
        const sim::Scene& scene = is_test ? *test_scene : *train_scenes[k];
        auto& renderer = is_test ? renderers.test : renderers.train[k];
        if (!renderer) renderer = std::make_unique<sim::WorldRenderer>(scene);
        const GeneratedImage img =
            generateImage(scene, is_test ? *test_gripper : *train_grippers[k], *renderer, o, number);
        const ImageOutput image_out = imageOutput(img, scene);

        std::lock_guard<std::mutex> lock(mutex);
        const sim::PinholeCamera& c = img.frame.camera;
        writer.add(number, img.frame.rgb, img.frame.depth, CameraIntrinsics{c.width, c.height, c.fx, c.fy, c.cx, c.cy},
                   image_out.positives, image_out.negatives, image_out.object);
        writeMask(shard_dir, number, image_out.mask);
        records[number] = imageRecord(img, scene, image_out);
        countImage(img, summary);
        bar.update("grasps tested " + std::to_string(summary.tested) + ", positive " +
                   std::to_string(summary.positives));
      });
  writer.finish();

  summary.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  summary.tested_per_second = summary.wall_seconds > 0 ? summary.tested / summary.wall_seconds : 0;
  writeGraspLines(shard_dir, records);
  writeJsonAtomically(shard_dir / "shard.json", shardJson(train_scenes, scene_counts, test_scene, o, summary, records));
  summary.combined = combineDatagenShards(out, o.shard_count);
  return summary;
}

bool combineDatagenShards(const fs::path& out, int shard_count) {
  std::vector<json> shards;
  for (int i = 0; i < shard_count; ++i) {
    const fs::path file = out / shardFolder(i, shard_count) / "shard.json";
    if (!fs::exists(file)) return false;
    std::ifstream in(file);
    try {
      shards.push_back(json::parse(in));
    } catch (const json::exception& e) {
      throw std::runtime_error(file.string() + ": not a shard summary: " + e.what());
    }
  }
  json objects = json::object();
  std::map<std::string, std::vector<std::string>> split_ids;
  long tested = 0, positives = 0, not_executable = 0, made = 0;
  double wall_max = 0, wall_sum = 0;
  std::map<std::string, long> reasons;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const fs::path folder = out / shardFolder(static_cast<int>(i), shard_count);
    std::ifstream in(folder / "objects.json");
    if (in) {
      const json o = json::parse(in, nullptr, false);
      if (o.is_object())
        for (const auto& [id, name] : o.items()) objects[id] = name;
    }
    for (const auto& [split, ids] : shards[i]["splits"].items())
      for (const auto& id : ids) split_ids[split].push_back(id.get<std::string>());
    tested += shards[i]["tested"].get<long>();
    positives += shards[i]["positives"].get<long>();
    not_executable += shards[i]["not_executable"].get<long>();
    made += shards[i]["made"].get<long>();
    wall_max = std::max(wall_max, shards[i]["wall_seconds"].get<double>());
    wall_sum += shards[i]["wall_seconds"].get<double>();
    for (const auto& [reason, count] : shards[i]["failure_reasons"].items()) reasons[reason] += count.get<long>();
  }
  writeJsonAtomically(out / "objects.json", objects);
  Splits splits;
  splits.options.kind = SplitKind::kObject;
  splits.options.seed = shards.front()["seed"].get<std::uint64_t>();
  splits.options.fractions.clear();
  for (auto& [name, ids] : split_ids) {
    std::sort(ids.begin(), ids.end());
    splits.options.fractions.emplace_back(name, double(ids.size()) / double(std::max(1L, made)));
    splits.ids[name] = ids;
  }
  writeSplits(out / "splits.json", splits);
  writeJsonAtomically(out / "camera.json", shards.front()["camera"]);
  json summary = shards.front();
  for (const char* key : {"shard_index", "made", "tested", "positives", "not_executable", "failure_reasons",
                          "wall_seconds", "tested_per_second", "splits", "jobs"})
    summary.erase(key);
  summary["images_made"] = made;
  summary["grasps_tested"] = tested;
  summary["positives"] = positives;
  summary["not_executable"] = not_executable;
  summary["failure_reasons"] = reasons;
  summary["wall_seconds_longest_shard"] = wall_max;
  summary["wall_seconds_sum"] = wall_sum;
  summary["grasps_tested_per_second"] = wall_max > 0 ? tested / wall_max : 0;
  summary["split_sizes"] = json::object();
  for (const auto& [name, ids] : split_ids) summary["split_sizes"][name] = ids.size();
  writeJsonAtomically(out / "datagen.json", summary);
  return true;
}

}  // namespace graspbench::trials
