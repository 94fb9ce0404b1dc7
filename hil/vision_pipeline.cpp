#include "hil/vision_pipeline.h"

#include <opencv2/core/utility.hpp>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <chrono>

#include "scenes/lazy_field.h"

namespace heli::hil {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

scenes::RenderBackend Backend(const std::string& name) {
  return name == "device" ? scenes::RenderBackend::kDevice : scenes::RenderBackend::kSoftware;
}

std::unique_ptr<scenes::Renderer> MakeRenderer(const RunConfig& c) {
  return scenes::Renderer::Create(c.scene_params, c.camera.geometry, c.seed, Backend(c.render_backend),
                                  c.camera.effects);
}

// A field drawn as it is asked for, its drawing timed (the wall clock is the organizer's, never
// the view simulation's).
class TimedField final : public FieldPixels {
 public:
  explicit TimedField(scenes::LazyField& field) : field_(field) {}
  const Image& image() const override { return field_.image(); }
  void Ask(const std::vector<PixelRect>& rects) override {
    const auto start = Clock::now();
    field_.Ask(rects);
    draw_s += SecondsSince(start);
  }
  double draw_s{0};

 private:
  scenes::LazyField& field_;
};

}  // namespace

VisionPipeline::VisionPipeline(const RunConfig& c, bool threaded, bool with_vision, FieldDrawing drawing,
                               int worker_nice)
    : config_(c), drawing_(with_vision ? drawing : FieldDrawing::kWhole), threaded_(threaded),
      worker_nice_(worker_nice) {
  if (with_vision) {
    vision_ = std::make_unique<vision::VisionSensor>(c.vision, c.camera.geometry,
                                                     Eigen::Vector2d(c.initial.north_m, c.initial.east_m));
  }
  if (!threaded_) {
    renderer_ = MakeRenderer(c);
    gl_renderer_ = renderer_->gl_renderer();
    return;
  }
  // The GL context is current on the thread that made it: the worker makes the renderer, and
  // the loop waits until it has (or has failed to).
  worker_ = std::thread([this] { WorkerLoop(); });
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return started_ || failure_; });
  if (failure_) {
    lock.unlock();
    worker_.join();
    std::rethrow_exception(failure_);
  }
}

VisionPipeline::~VisionPipeline() {
  if (!worker_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  worker_.join();
}

void VisionPipeline::Submit(const FieldJob& job, TimeUs cycle_us) {
  Work work{job, cycle_us, std::move(pending_)};
  pending_.clear();
  exposure_starts_us_.push_back(job.exposure_start_us);
  if (!threaded_) {
    done_.push_back(Process(work));
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    work_.push_back(std::move(work));
  }
  changed_.notify_all();
}

VisionResult VisionPipeline::Collect() {
  VisionResult result;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return !done_.empty() || failure_; });
    if (done_.empty()) std::rethrow_exception(failure_);
    result = std::move(done_.front());
    done_.pop_front();
  }
  exposure_starts_us_.pop_front();
  return result;
}

std::optional<VisionResult> VisionPipeline::TryCollect() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (done_.empty() && !failure_) return std::nullopt;
  }
  return Collect();
}

VisionResult VisionPipeline::Process(const Work& w) {
  VisionResult r;
  r.cycle_us = w.cycle_us;
  const scenes::FieldExposure exposure{w.job.motion, w.job.parity, w.job.exposure_start_us, w.job.tick_us,
                                       w.job.gain_factor};
  std::optional<scenes::LazyField> lazy;
  if (!w.job.delivered) {
    // No pixels, stamped with the time it was due (the frame grabber's timeout tells when).
    r.field.parity = w.job.parity;
    r.field.exposure_start_us = w.job.exposure_start_us, r.field.exposure_end_us = w.job.tick_us;
  } else if (drawing_ == FieldDrawing::kWhole) {
    ++fields_drawn_;
    const auto render_start = Clock::now();
    r.field = renderer_->RenderField(exposure);
    render_s_ += SecondsSince(render_start);
    pixels_drawn_ += static_cast<double>(r.field.width) * r.field.height;
    ++passes_;
    ++fields_with_pixels_;
    sub_exposures_ += renderer_->last_sub_exposures();
  } else {
    ++fields_drawn_;
    lazy.emplace(*renderer_, exposure);
  }
  if (!vision_) return r;
  const auto vision_start = Clock::now();
  for (const Sample& s : w.samples) {
    if (const auto* imu = std::get_if<ImuSample>(&s)) vision_->OnImu(*imu);
    else if (const auto* ahrs = std::get_if<AhrsSample>(&s)) vision_->OnAhrs(*ahrs);
    else vision_->OnAltimeter(std::get<AltimeterSample>(s));
  }
  if (lazy) {
    TimedField timed(*lazy);
    r.nav = vision_->ProcessField(timed);  // drawing what it asks for as it goes
    render_s_ += timed.draw_s;
    vision_s_ -= timed.draw_s;
    pixels_drawn_ += static_cast<double>(lazy->pixels_drawn());
    passes_ += lazy->passes();
    if (lazy->passes() > 0) {
      ++fields_with_pixels_;
      sub_exposures_ += renderer_->last_sub_exposures();
    }
    r.field = lazy->TakeImage();
  } else {
    r.nav = vision_->ProcessField(r.field);
  }
  r.reports = vision_->reports();
  vision_s_ += SecondsSince(vision_start);
  return r;
}

DrawStats VisionPipeline::draw_stats() const {
  const FieldIntrinsics k = MakeFieldIntrinsics(config_.camera.geometry, FieldParity::kEven);
  return {drawing_, fields_drawn_, pixels_drawn_, static_cast<double>(k.width_px) * k.height_px, passes_,
          sub_exposures_, fields_with_pixels_};
}

void VisionPipeline::WorkerLoop() {
  cv::setNumThreads(1);  // as the loop's thread: bit-exact whatever the core count
  // Before the renderer: the rasterizer's threads inherit it (Linux: nice is per thread).
  if (worker_nice_ != 0) setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), worker_nice_);
  try {
    renderer_ = MakeRenderer(config_);
    gl_renderer_ = renderer_->gl_renderer();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      started_ = true;
    }
    changed_.notify_all();
    while (true) {
      Work work;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [this] { return stop_ || !work_.empty(); });
        if (stop_) break;  // the loop ended: what is left is not wanted
        work = std::move(work_.front());
        work_.pop_front();
      }
      VisionResult result = Process(work);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        done_.push_back(std::move(result));
      }
      changed_.notify_all();
    }
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    failure_ = std::current_exception();
  }
  changed_.notify_all();
  renderer_.reset();  // its GL context goes with the thread that made it current
}

}  // namespace heli::hil
