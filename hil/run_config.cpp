#include "hil/run_config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "core/config.h"
#include "scenes/ground_texture.h"

namespace heli::hil {
namespace {

namespace fs = std::filesystem;

bool Divides(int base_hz, int rate_hz) { return rate_hz > 0 && rate_hz <= base_hz && base_hz % rate_hz == 0; }

}  // namespace

std::vector<std::string> Rates::Validate() const {
  config::Problems p;
  p.Require(dynamics_hz > 0 && kUsPerSecond % dynamics_hz == 0, "dynamics_hz",
            "must divide 1000000 (a whole number of microseconds per tick)");
  const std::pair<const char*, int> rates[] = {{"imu_hz", imu_hz}, {"ahrs_hz", ahrs_hz},
                                               {"altimeter_hz", altimeter_hz},
                                               {"camera_fields_hz", camera_fields_hz},
                                               {"vision_hz", vision_hz}, {"control_hz", control_hz}};
  for (const auto& [key, hz] : rates) {
    p.Require(Divides(dynamics_hz, hz), key, "must divide dynamics_hz (a whole number of ticks per period)");
  }
  p.Require(vision_hz <= camera_fields_hz, "vision_hz", "must not exceed camera_fields_hz");
  p.Require(vision_latency_ms >= 0 && vision_latency_ms < 1000, "vision_latency_ms", "must be in 0..1000 ms");
  p.Require(exposure_ms > 0 && exposure_ms * camera_fields_hz < 1000, "exposure_ms",
            "must be > 0 and shorter than a field period");
  return p.Take();
}

std::vector<std::string> CameraParams::Validate() const {
  config::Problems p;
  p.Nest("geometry", geometry.Validate());
  p.Nest("effects", effects.Validate());
  return p.Take();
}

std::vector<std::string> Event::Validate() const {
  config::Problems p;
  p.Require(at_s >= 0, "at_s", "must be >= 0");
  p.Require(north_m || east_m || altitude_m || heading_deg || follow_target || offset_from_target_ne_m || takeoff || land,
            "(event)",
            "must set at least one of north_m, east_m, altitude_m, heading_deg, follow_target, offset_from_target_ne_m, "
            "takeoff, land");
  p.Require(!takeoff || *takeoff, "takeoff", "must be true (an event to take off; land to come down)");
  p.Require(!land || *land, "land", "must be true (an event to land; takeoff to fly again)");
  p.Require(!(takeoff && land), "land", "cannot be in the same event as takeoff");
  p.Require(!offset_from_target_ne_m || offset_from_target_ne_m->norm() < 50, "offset_from_target_ne_m",
            "must be within 50 m of the target");
  p.Require(!altitude_m || (*altitude_m >= 2 && *altitude_m <= 500), "altitude_m", "must be in 2..500 m");
  p.Require(!north_m || std::isfinite(*north_m), "north_m", "must be finite");
  p.Require(!east_m || std::isfinite(*east_m), "east_m", "must be finite");
  p.Require(!heading_deg || std::isfinite(*heading_deg), "heading_deg", "must be finite");
  return p.Take();
}

namespace {

constexpr const char* kServoNames[] = {"collective", "lon_cyclic", "lat_cyclic", "pedal"};  // Command order

// Each kind's key and whether an entry sets it.
std::vector<std::pair<const char*, bool>> FaultKinds(const SensorFaultEvent& f) {
  return {{"imu_gyro_bias_dps", f.imu_gyro_bias_dps.has_value()},
          {"imu_accel_bias_mps2", f.imu_accel_bias_mps2.has_value()},
          {"ahrs_heading_jump_deg", f.ahrs_heading_jump_deg.has_value()},
          {"ahrs_heading_freeze", f.ahrs_heading_freeze.has_value()},
          {"altimeter_dropout", f.altimeter_dropout.has_value()},
          {"altimeter_stuck", f.altimeter_stuck.has_value()},
          {"camera_fields_dropped", f.camera_fields_dropped.has_value()},
          {"camera_frozen", f.camera_frozen.has_value()},
          {"camera_brightness_step", f.camera_brightness_step.has_value()},
          {"servo_rate_limit_share", f.servo_rate_limit_share.has_value()},
          {"servo_stuck", f.servo_stuck.has_value()}};
}

// A hover height the sensors cannot hold at: the camera above its far limit (its pixels' footprint
// there, and where the limit comes from), or the radio altimeter past its range.
void CheckHoverHeight(const RunConfig& c, const std::string& key, double altitude_m, config::Problems& p) {
  const CameraGeometry& g = c.camera.geometry;
  const double camera_height_m = altitude_m - g.p_cam_in_body.z();
  if (camera_height_m > g.far_limit_m) {
    const FieldIntrinsics k = MakeFieldIntrinsics(g, FieldParity::kEven);
    const double across_m = camera_height_m / k.fx_px, along_m = camera_height_m / k.fy_px;
    char what[320];
    std::snprintf(what, sizeof what,
                  "%.0f m puts the camera %.0f m over the ground, above its far limit (scenes/camera.yaml "
                  "geometry.far_limit_m: %.0f m): a field pixel covers %.2f x %.2f m there, and the vision "
                  "estimate's protection level passes the hold's alert limit",
                  altitude_m, camera_height_m, g.far_limit_m, across_m, along_m);
    p.Require(false, key, what);
  }
  p.Require(altitude_m <= c.plant.altimeter.max_range_m, key,
            "is beyond the radio altimeter's range (sim/bo105.yaml altimeter.max_range_m: " +
                std::to_string(static_cast<int>(c.plant.altimeter.max_range_m)) + " m)");
}

}  // namespace

std::vector<std::string> SensorFaultEvent::Validate() const {
  config::Problems p;
  p.Require(std::isfinite(at_s) && at_s >= 0, "at_s", "must be >= 0");
  p.Require(!until_s || (std::isfinite(*until_s) && *until_s > at_s), "until_s", "must be after at_s");
  std::string names;
  int kinds = 0;
  for (const auto& [key, set] : FaultKinds(*this)) {
    names += (names.empty() ? "" : ", ") + std::string(key);
    kinds += set ? 1 : 0;
  }
  p.Require(kinds == 1, "(fault)", "must set exactly one of " + names);
  p.Require(!imu_gyro_bias_dps || (imu_gyro_bias_dps->allFinite() && imu_gyro_bias_dps->cwiseAbs().maxCoeff() <= 100),
            "imu_gyro_bias_dps", "must be within 100 deg/s on each axis");
  p.Require(!imu_accel_bias_mps2 || (imu_accel_bias_mps2->allFinite() && imu_accel_bias_mps2->cwiseAbs().maxCoeff() <= 20),
            "imu_accel_bias_mps2", "must be within 20 m/s^2 on each axis");
  p.Require(!ahrs_heading_jump_deg || (std::isfinite(*ahrs_heading_jump_deg) && std::abs(*ahrs_heading_jump_deg) <= 180),
            "ahrs_heading_jump_deg", "must be within 180 deg");
  p.Require(!camera_fields_dropped || (*camera_fields_dropped > 0 && *camera_fields_dropped <= 1), "camera_fields_dropped",
            "must be a share in (0, 1]");
  p.Require(!camera_brightness_step || (*camera_brightness_step >= 0.1 && *camera_brightness_step <= 10 &&
                                        *camera_brightness_step != 1),
            "camera_brightness_step", "must be a factor in 0.1..10 other than 1");
  p.Require(!servo_rate_limit_share || (*servo_rate_limit_share > 0 && *servo_rate_limit_share < 1),
            "servo_rate_limit_share", "must be a share in (0, 1)");
  for (const auto& [flag, key] : {std::pair{&ahrs_heading_freeze, "ahrs_heading_freeze"},
                                  {&altimeter_dropout, "altimeter_dropout"}, {&altimeter_stuck, "altimeter_stuck"},
                                  {&camera_frozen, "camera_frozen"}, {&servo_stuck, "servo_stuck"}}) {
    p.Require(!*flag || **flag, key, "must be true (a fault is scheduled by setting it)");
  }
  const bool servo_kind = servo_rate_limit_share || servo_stuck;
  p.Require(servo_kind || !servo, "servo", "names the servo of servo_rate_limit_share or servo_stuck only");
  p.Require(!servo_kind || (servo && ServoIndex() >= 0), "servo", "must be one of collective, lon_cyclic, lat_cyclic, pedal");
  return p.Take();
}

std::string SensorFaultEvent::Kind() const {
  for (const auto& [key, set] : FaultKinds(*this)) {
    if (set) return key;
  }
  return "";
}

int SensorFaultEvent::ServoIndex() const {
  if (!servo || !(servo_rate_limit_share || servo_stuck)) return -1;
  for (int i = 0; i < 4; ++i) {
    if (*servo == kServoNames[i]) return i;
  }
  return -1;
}

std::uint32_t SensorFaultEvent::DetectedBy() const {
  if (imu_gyro_bias_dps) return kGyroBias;
  if (ahrs_heading_jump_deg) return kHeadingInconsistent;
  if (ahrs_heading_freeze) return kHeadingFrozen;
  if (altimeter_dropout) return kAltimeterSilent;
  if (altimeter_stuck) return kAltimeterStuck;
  if (camera_fields_dropped) return kCameraSilent;
  if (camera_frozen) return kCameraFrozen;
  if (camera_brightness_step) return kCameraBrightness;
  if (ServoIndex() >= 0) return kServoCollective << ServoIndex();
  return kAccelBias;
}

std::vector<std::string> Criterion::Validate() const {
  config::Problems p;
  p.Require(!metric.empty(), "metric", "must name a metric of metrics.json");
  p.Require(max || min, "(criterion)", "must set max or min");
  p.Require(!max || std::isfinite(*max), "max", "must be a finite number");
  p.Require(!min || std::isfinite(*min), "min", "must be a finite number");
  p.Require(!max || !min || *min <= *max, "min", "must not exceed max (no value could pass)");
  return p.Take();
}

std::vector<std::string> Ads33Box::Validate() const {
  config::Problems p;
  p.Require(position_m > 0, "position_m", "must be > 0");
  p.Require(height_m > 0, "height_m", "must be > 0");
  p.Require(heading_deg > 0 && heading_deg < 180, "heading_deg", "must be in (0, 180) deg");
  p.Require(stabilize_s >= 0, "stabilize_s", "must be >= 0");
  return p.Take();
}

std::vector<std::string> Ads33Hover::Validate() const {
  config::Problems p;
  p.Require(min_hover_s > 0, "min_hover_s", "must be > 0");
  p.Require(model_at_rest_m > 0, "model_at_rest_m", "must be > 0");
  p.Require(model_at_rest_deg > 0, "model_at_rest_deg", "must be > 0");
  p.Nest("desired", desired.Validate());
  p.Nest("adequate", adequate.Validate());
  const bool nested = adequate.position_m >= desired.position_m && adequate.height_m >= desired.height_m &&
                      adequate.heading_deg >= desired.heading_deg && adequate.stabilize_s >= desired.stabilize_s;
  p.Require(nested, "adequate", "must be at least as wide and as slow as desired");
  return p.Take();
}

std::vector<std::string> MetricsParams::Validate() const {
  config::Problems p;
  p.Require(settle_s >= 0, "settle_s", "must be >= 0");
  p.Nest("ads33_hover", ads33_hover.Validate());
  return p.Take();
}

std::vector<size_t> EventOrder(const std::vector<Event>& events) {
  std::vector<size_t> order(events.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&events](size_t a, size_t b) { return events[a].at_s < events[b].at_s; });
  return order;
}

namespace {

// The events in the order they happen (as the loop applies them): each takeoff from the
// ground, each landing from the air, a target to follow there to be seen and followed.
void CheckEventSequence(const RunConfig& c, config::Problems& p) {
  const std::vector<Event>& events = c.events;
  const bool has_target = std::any_of(c.scene_params.objects.begin(), c.scene_params.objects.end(),
                                      [](const scenes::FlatObjectParams& o) { return o.name == "target"; });
  bool flying = !c.initial.on_ground;
  for (const size_t i : EventOrder(events)) {
    const Event& e = events[i];
    const std::string key = "events." + std::to_string(i);
    const bool takeoff = e.takeoff.value_or(false), land = e.land.value_or(false);
    if (takeoff && !land) {
      p.Require(!flying, key + ".takeoff",
                "the helicopter is already flying then (takeoff is from the ground: a start on_ground, or after a land)");
      flying = true;
    }
    if (land && !takeoff) {
      p.Require(flying, key + ".land",
                "the helicopter is already on the ground then (land is from the air: a start in the air, or after a takeoff)");
      flying = false;
    }
    if (e.follow_target.value_or(false)) {
      p.Require(c.vision.target.enabled, key + ".follow_target", "needs vision.target.enabled (moving-target mode)");
      p.Require(has_target, key + ".follow_target", "the scene has no object named 'target' to follow");
    }
  }
}

}  // namespace

std::vector<std::string> RunConfig::Validate() const {
  config::Problems p;
  p.Require(duration_s > 0 && duration_s <= 3600, "duration_s", "must be in (0, 3600] s");
  p.Require(render_backend == "software" || render_backend == "device", "render_backend",
            "must be 'software' or 'device'");
  p.Require(render == "windowed" || render == "full", "render", "must be 'windowed' or 'full'");
  p.Require(onboard == "in_process" || onboard == "lockstep" || onboard == "realtime", "onboard",
            "must be 'in_process', 'lockstep' or 'realtime'");
  p.Nest("link", link.Validate());
  // Lockstep gives the same results as in this process only if the controller never waits
  // out its estimate timeout where the loop here would not: at least a vision period and the
  // latency (twice, for the margin).
  const double estimate_period_ms = 1e3 / std::max(rates.vision_hz, 1) + rates.vision_latency_ms;
  p.Require(link.estimate_timeout_ms >= 2 * estimate_period_ms, "link.estimate_timeout_ms",
            "must be at least twice the vision period plus the latency (" + std::to_string(2 * estimate_period_ms) +
                " ms)");
  p.Nest("initial", initial.Validate());
  p.Nest("rates", rates.Validate());
  p.Nest("plant", plant.Validate());
  p.Nest("camera", camera.Validate());
  p.Nest("vision", vision.Validate());
  p.Nest("control", control.Validate());
  p.Nest("scene_params", scene_params.Validate());
  p.Nest("metrics", metrics.Validate());
  for (size_t i = 0; i < faults.size(); ++i) {
    p.Nest("faults." + std::to_string(i), faults[i].Validate());
    p.Require(faults[i].at_s < duration_s, "faults." + std::to_string(i) + ".at_s", "is at or after the run's end");
  }
  for (size_t i = 0; i < events.size(); ++i) {
    p.Nest("events." + std::to_string(i), events[i].Validate());
    p.Require(events[i].at_s <= duration_s, "events." + std::to_string(i) + ".at_s", "is after the run's end");
  }
  CheckEventSequence(*this, p);
  // On the ground it is the height a takeoff climbs to.
  CheckHoverHeight(*this, "initial.altitude_m", initial.altitude_m, p);
  for (size_t i = 0; i < events.size(); ++i) {
    if (events[i].altitude_m) CheckHoverHeight(*this, "events." + std::to_string(i) + ".altitude_m", *events[i].altitude_m, p);
  }
  for (size_t i = 0; i < criteria.size(); ++i) p.Nest("criteria." + std::to_string(i), criteria[i].Validate());
  return p.Take();
}

namespace {

// The image style's file is named relative to the scene file; the resolved configuration
// holds it absolute. Read here, so that a missing or unreadable image stops the run before
// anything is written, with the scene file and key in the message.
void ResolveGroundImage(const fs::path& scene_path, scenes::SceneParams& scene) {
  if (scene.ground.style != "image" || scene.ground.image.image_path.empty()) return;
  const fs::path image(scene.ground.image.image_path);
  const fs::path resolved = image.is_absolute() ? image : scene_path.parent_path() / image;
  scene.ground.image.image_path = resolved.lexically_normal().string();
  try {
    scenes::ReadGroundImage(scene.ground.image);
  } catch (const config::ConfigError& e) {
    config::ThrowIfAny(scene_path.string(), e.problems());
  }
}

// The world's tables (world/sea.yaml, world/boats.yaml).
std::string WorldDir() { return (fs::path(DataDir()) / "world").string(); }

// The modules' parameter files loaded, each over the defaults in code. Loaded once for as long
// as their text stays the same: a campaign loads every run's configuration before anything
// flies (10,000 runs, each a LoadRunConfig), the fuzzer one per input, and parsing these five
// files is most of each. The text is read every time, so an edited file is loaded again.
RunConfig ModuleDefaults(const fs::path& data) {
  static const char* const kFiles[] = {"hil/defaults.yaml", "sim/bo105.yaml", "scenes/camera.yaml",
                                       "vision/vision.yaml", "control/control.yaml"};
  std::vector<std::string> texts;
  for (const char* file : kFiles) {
    std::ifstream in(data / file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    texts.push_back(text.str());
  }
  static std::mutex mutex;
  static std::vector<std::string> cached_texts;
  static RunConfig cached;
  const std::lock_guard lock(mutex);
  if (texts == cached_texts) return cached;
  RunConfig rc;
  config::Load(config::Document::Load((data / kFiles[0]).string()), rc);
  config::Load(config::Document::Load((data / kFiles[1]).string()), rc.plant);
  config::Load(config::Document::Load((data / kFiles[2]).string()), rc.camera);
  config::Load(config::Document::Load((data / kFiles[3]).string()), rc.vision);
  config::Load(config::Document::Load((data / kFiles[4]).string()), rc.control);
  cached_texts = std::move(texts);
  cached = rc;
  return rc;
}

}  // namespace

std::string DataDir() {
  if (const char* env = std::getenv("HELI_DATA_DIR"); env && *env) return env;
  // From the program's own place, whatever the working directory: an install prefix's bin/ has
  // share/heli-hil beside it, the build tree's programs (and its tests' and benchmarks' in the
  // folders below) have it in the build folder.
  std::error_code ec;
  const fs::path program = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> looked;
  for (const fs::path& dir : {program.parent_path().parent_path(), program.parent_path()}) {
    const fs::path data = dir / "share" / "heli-hil";
    if (!ec && fs::exists(data / "hil" / "defaults.yaml")) return data.string();
    looked.push_back(data);
  }
  throw config::ConfigError({"heli-hil's data files (hil/defaults.yaml, sim/bo105.yaml, scenes/, ...) are in neither " +
                             looked[0].string() + " nor " + looked[1].string() +
                             ": set HELI_DATA_DIR to the folder that holds them"});
}

RunConfig LoadRunConfig(const std::string& scenario_path, const std::vector<std::string>& overrides) {
  return LoadRunConfig(config::Document::Load(scenario_path), fs::path(scenario_path).parent_path().string(), overrides);
}

RunConfig LoadRunConfig(config::Document scenario, const std::string& scenario_dir,
                        const std::vector<std::string>& overrides) {
  RunConfig rc = ModuleDefaults(fs::path(DataDir()));

  scenario.SetAll(overrides);
  // The scene file first: its ground style decides which sections of the scenario's inline
  // scene_params are keys, and those are read on top of it.
  const std::optional<std::string> scene_file = scenario.TopLevelScalar("scene");
  const fs::path scene_path = (fs::path(scenario_dir) / scene_file.value_or("")).lexically_normal();
  if (scene_file && !scene_file->empty()) {
    std::error_code ec;
    if (!fs::is_regular_file(scene_path, ec)) {  // named by the key that names it
      throw config::ConfigError({scenario.name() + ": scene: '" + *scene_file + "' (" + scene_path.string() +
                                 "): file not found (expected a YAML scene file)"});
    }
    // Validated as the scene file (its problems named by it), its sea and boats resolved; the
    // run's own scene is resolved once the scenario's keys are read over it (they may name another).
    const config::Document scene_doc = config::Document::Load(scene_path.string());
    config::Reader(scene_doc).ReadRoot(rc.scene_params);
    scenes::SceneParams resolved = rc.scene_params;
    config::ThrowIfAny(scene_doc.name(), scenes::ResolveWorld(resolved, WorldDir()));
    config::ThrowIfAny(scene_doc.name(), resolved.Validate());
  }
  {
    config::Reader reader(scenario);
    reader.ReadRoot(rc);
  }
  // The scene's sea state and riding boats, from world/ (read only when a scene names them), so
  // that the run's config.yaml says every figure it flew.
  {
    config::Problems world;
    world.Nest("scene_params", scenes::ResolveWorld(rc.scene_params, WorldDir()));
    config::ThrowIfAny(scenario.name(), world.Take());
  }
  if (!rc.scene.empty()) {
    ResolveGroundImage(scene_path, rc.scene_params);
  } else {
    // A scene inlined in the scenario (a run's resolved config.yaml): relative to the scenario.
    ResolveGroundImage(fs::path(scenario_dir) / fs::path(scenario.name()).filename(), rc.scene_params);
  }
  config::ThrowIfAny(scenario.name(), rc.Validate());
  return rc;
}

std::string ResolvedYaml(const RunConfig& config) {
  RunConfig resolved = config;
  resolved.scene.clear();  // inlined as scene_params
  return "# heli-hil resolved configuration: every parameter of this run; loadable as a scenario\n" +
         config::Writer::ToYaml(resolved);
}

std::filesystem::path OutputFolder(const std::string& out) {
  std::filesystem::path p = std::filesystem::path(out).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // "runs/x/" names runs/x
  return p;
}

std::filesystem::path PartialFolder(const std::filesystem::path& out) {
  return out.parent_path() / (out.filename().string() + ".partial");
}

void WriteFolderWhole(const std::filesystem::path& out, const std::string& marker, const std::string& kind,
                      const std::function<void(const std::filesystem::path& partial)>& write) {
  namespace fs = std::filesystem;
  if (fs::exists(out) && !fs::exists(out / marker)) {
    throw config::ConfigError({"--out " + out.string() + ": exists and is not a heli-hil " + kind + " folder (left untouched)"});
  }
  const fs::path partial = PartialFolder(out);
  fs::remove_all(partial);
  fs::create_directories(partial);
  try {
    write(partial);
    fs::remove_all(out);
    fs::rename(partial, out);
  } catch (...) {
    fs::remove_all(partial);
    throw;
  }
}

}  // namespace heli::hil
