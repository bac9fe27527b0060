#pragma once
// Render and detect frames on several threads, handed back in frame order.
// One thread renders frames first, first
// + 1, ... in turn (the renderer's own workers trace each frame); `detectors`
// threads, each with its own AprilTagDetector (AprilTag's nthreads stays as
// the options say: its internal pool races in its union-find,
// AprilRobotics/apriltag#387), detect whichever rendered frame is next.
// Next() returns frame first, then first + 1, ...: a frame's detections
// depend only on its image and the detector options, never on which
// instance found them, so the results are the serial pipeline's for any
// number of detectors. At most `detectors` + 2 frames are held at once.
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "geoloc/harness/imaging/apriltag_detector.h"
#include "geoloc/renderer/frame_setup.h"

namespace geoloc::harness {

// The detections of one rendered frame: the whole image for region full,
// the tag windows' pixels for region tags (none when it has no window).
std::vector<AprilTagDetection> DetectInFrame(AprilTagDetector& detector,
                                             const renderer::RenderedFrame& frame);

struct DetectedFrame {
  renderer::RenderedFrame frame;
  std::vector<AprilTagDetection> detections;
  double detect_ms = 0.0;  // on the detector's thread
};

class FramePipeline {
 public:
  using RenderFn = std::function<renderer::RenderedFrame(int frame)>;
  // Frames first .. end - 1; `render` is called from one thread, in order.
  // Throws std::invalid_argument for bad detector options or detectors < 1.
  FramePipeline(RenderFn render, const AprilTagDetectorOptions& detector, int detectors, int first,
                int end);
  ~FramePipeline();  // stops and joins its threads
  FramePipeline(const FramePipeline&) = delete;
  FramePipeline& operator=(const FramePipeline&) = delete;

  // The next frame in order; waits for it. Rethrows what rendering or
  // detection of that frame threw (frames before a failed one are still
  // returned, whatever the threads' timing). Throws std::out_of_range past
  // the last frame.
  DetectedFrame Next();
  int next_index() const { return next_; }

 private:
  void RenderLoop();
  void DetectLoop(AprilTagDetector& detector);
  // Keeps the failure of the earliest frame (called in a catch block).
  void Fail(int frame, std::exception_ptr error);

  RenderFn render_;
  int end_;
  int next_;           // the frame Next() returns
  int rendered_next_;  // the frame RenderLoop renders next
  size_t capacity_;    // frames rendered and not yet taken by Next()
  std::vector<std::unique_ptr<AprilTagDetector>> detectors_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::pair<int, renderer::RenderedFrame>> to_detect_;
  std::map<int, DetectedFrame> done_;
  std::exception_ptr error_;  // of the earliest frame that failed, error_frame_
  int error_frame_ = 0;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace geoloc::harness
