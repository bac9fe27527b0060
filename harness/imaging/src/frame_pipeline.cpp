#include "geoloc/harness/imaging/frame_pipeline.h"

#include <chrono>
#include <stdexcept>
#include <string>

namespace geoloc::harness {

std::vector<AprilTagDetection> DetectInFrame(AprilTagDetector& detector,
                                             const renderer::RenderedFrame& frame) {
  const renderer::ImageU8& image = frame.image;
  std::vector<std::uint8_t> converted;  // colour frames only
  const std::uint8_t* grey = image.pixels.data();
  if (image.channels != 1) {
    converted = DetectorGrey(image);
    grey = converted.data();
  }
  if (frame.region == scenes::RenderRegion::kFull) {
    return detector.Detect(grey, image.width, image.height);
  }
  // The tag windows' pixels only (none: nothing to detect; the image's
  // border around them is not shown to the detector). Overlapping windows
  // were merged, so a tag is found once.
  std::vector<renderer::PixelWindow> windows = frame.windows;
  for (renderer::PixelWindow& w : windows) {
    w.x0 -= frame.area.x0;
    w.y0 -= frame.area.y0;
  }
  return detector.DetectInWindows(grey, image.width, image.height, windows);
}

FramePipeline::FramePipeline(RenderFn render, const AprilTagDetectorOptions& detector,
                             int detectors, int first, int end)
    : render_(std::move(render)), end_(end), next_(first), rendered_next_(first) {
  if (detectors < 1) {
    throw std::invalid_argument("FramePipeline: detectors must be >= 1 (got " +
                                std::to_string(detectors) + ")");
  }
  // One frame being rendered, one per detector, one ready for Next().
  capacity_ = static_cast<size_t>(detectors) + 2;
  for (int i = 0; i < detectors; ++i) {
    detectors_.push_back(std::make_unique<AprilTagDetector>(detector));
  }
  threads_.emplace_back([this] { RenderLoop(); });
  for (auto& d : detectors_) threads_.emplace_back([this, &d] { DetectLoop(*d); });
}

FramePipeline::~FramePipeline() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void FramePipeline::RenderLoop() {
  for (;;) {
    int k = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      // Frames rendered and not yet returned: to_detect_, being detected,
      // done_. Wait while they fill the capacity.
      changed_.wait(lock, [&] {
        return stop_ || error_ || rendered_next_ >= end_ ||
               static_cast<size_t>(rendered_next_ - next_) < capacity_ - 1;
      });
      if (stop_ || error_ || rendered_next_ >= end_) return;
      k = rendered_next_;
    }
    try {
      renderer::RenderedFrame frame = render_(k);
      std::lock_guard<std::mutex> lock(mutex_);
      to_detect_.emplace_back(k, std::move(frame));
      ++rendered_next_;
    } catch (...) {
      Fail(k, std::current_exception());
    }
    changed_.notify_all();
  }
}

void FramePipeline::Fail(int frame, std::exception_ptr error) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!error_ || frame < error_frame_) {
    error_ = std::move(error);
    error_frame_ = frame;
  }
}

void FramePipeline::DetectLoop(AprilTagDetector& detector) {
  for (;;) {
    std::pair<int, renderer::RenderedFrame> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return stop_ || error_ || !to_detect_.empty(); });
      if (stop_) return;
      // After a failure, the frames before the failed one are still
      // detected (they were rendered, in order, before it), so that Next()
      // returns them and the error surfaces at its own frame.
      while (error_ && !to_detect_.empty() && to_detect_.front().first >= error_frame_) {
        to_detect_.pop_front();
      }
      if (to_detect_.empty()) {
        if (error_) return;
        continue;
      }
      job = std::move(to_detect_.front());
      to_detect_.pop_front();
    }
    try {
      DetectedFrame out;
      const auto t0 = std::chrono::steady_clock::now();
      out.detections = DetectInFrame(detector, job.second);
      out.detect_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      out.frame = std::move(job.second);
      std::lock_guard<std::mutex> lock(mutex_);
      done_.emplace(job.first, std::move(out));
    } catch (...) {
      Fail(job.first, std::current_exception());
    }
    changed_.notify_all();
  }
}

DetectedFrame FramePipeline::Next() {
  if (next_ >= end_) throw std::out_of_range("FramePipeline::Next: past the last frame");
  DetectedFrame out;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock,
                  [&] { return done_.count(next_) != 0 || (error_ && next_ >= error_frame_); });
    // Every frame before the failed one is detected (DetectLoop), so the
    // error surfaces at the frame that caused it.
    const auto it = done_.find(next_);
    if (it == done_.end()) std::rethrow_exception(error_);
    out = std::move(it->second);
    done_.erase(it);
    ++next_;
  }
  changed_.notify_all();
  return out;
}

}  // namespace geoloc::harness
