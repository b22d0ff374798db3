#include "odamot/pipeline/in_memory_pipeline.hpp"

#include <time.h>

#include <condition_variable>
#include <deque>
#include <exception>
#include <future>
#include <mutex>
#include <thread>

namespace odamot::pipeline {
namespace {

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The features stage on the calling thread, its CPU time added to `cpu_s`.
FeatureFrame timedFeatures(const FeatureStage& stage, const FrameHeader& header, const cv::Mat& image, double& cpu_s) {
  const double start = threadCpuSeconds();
  FeatureFrame out = stage.process(header, image);
  cpu_s += threadCpuSeconds() - start;
  return out;
}

// The features stage on a thread of its own: frames are computed one at a
// time in the order they are handed in, each result (or exception) delivered
// through its future. The stage is only read (FeatureStage::process is
// const), and the extractor it shares with the tracker and the learner is
// only pooled from there, which leaves the network alone.
class FeatureWorker {
 public:
  explicit FeatureWorker(const FeatureStage& stage) : stage_(stage), thread_([this] { serve(); }) {}
  FeatureWorker(const FeatureWorker&) = delete;
  FeatureWorker& operator=(const FeatureWorker&) = delete;
  // Frames still queued are abandoned (their futures report broken_promise):
  // only an exception of the caller's leaves any.
  ~FeatureWorker() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }

  // CPU seconds of the frames computed so far; read it once the futures
  // handed out are fulfilled (each set_value follows the time's update).
  double cpuSeconds() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return cpu_s_;
  }

  std::future<FeatureFrame> submit(const FrameHeader& header, cv::Mat image) {
    Job job{header, std::move(image), {}};
    std::future<FeatureFrame> result = job.result.get_future();
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      jobs_.push_back(std::move(job));
    }
    wake_.notify_one();
    return result;
  }

 private:
  struct Job {
    FrameHeader header;
    cv::Mat image;
    std::promise<FeatureFrame> result;
  };

  void serve() {
    for (;;) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
        if (stopping_) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      try {
        double cpu_s = 0;
        FeatureFrame out = timedFeatures(stage_, job.header, job.image, cpu_s);
        {
          const std::lock_guard<std::mutex> lock(mutex_);
          cpu_s_ += cpu_s;
        }
        job.result.set_value(std::move(out));
      } catch (...) {
        job.result.set_exception(std::current_exception());
      }
    }
  }

  const FeatureStage& stage_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Job> jobs_;
  bool stopping_ = false;
  double cpu_s_ = 0;
  std::thread thread_;  // last: started once the members it uses exist
};

FrameHeader headerOf(const io::Frame& frame, const io::SequenceSource& source) {
  return {frame.utime, source.name(), frame.index};
}

}  // namespace

InMemoryPipeline::InMemoryPipeline(const PipelineParams& params)
    : params_(params),
      extractor_(createExtractor(params.features)),
      features_(params, extractor_),
      flow_(params.flow),
      tracker_(params, extractor_),
      learner_(params, extractor_) {}

int InMemoryPipeline::run(io::SequenceSource& source, const FrameCallback& on_frame) {
  cpu_ = {};
  const double start = threadCpuSeconds();
  const int frames =
      params_.runtime.pipeline_threads == 1 ? runSequential(source, on_frame) : runOverlapped(source, on_frame);
  const double caller_s = threadCpuSeconds() - start;
  // Sequentially the caller's thread ran the features too.
  cpu_.others_s = params_.runtime.pipeline_threads == 1 ? caller_s - cpu_.features_s : caller_s;
  return frames;
}

void InMemoryPipeline::finishFrame(const FeatureFrame& features, const FlowFrame& flow, ModelFrame& models,
                                   const FrameCallback& on_frame) {
  const TrackFrame tracks = tracker_.process(features, flow, models);
  models = learner_.process(features, tracks);
  on_frame(features, tracks, models);
}

int InMemoryPipeline::runSequential(io::SequenceSource& source, const FrameCallback& on_frame) {
  ModelFrame models = initialModels(params_, *extractor_, source.name());
  io::Frame frame;
  int count = 0;
  while (source.next(frame)) {
    const FrameHeader header = headerOf(frame, source);
    const FeatureFrame features = timedFeatures(features_, header, frame.image, cpu_.features_s);
    finishFrame(features, flow_.process(header, frame.image), models, on_frame);
    ++count;
  }
  return count;
}

int InMemoryPipeline::runOverlapped(io::SequenceSource& source, const FrameCallback& on_frame) {
  ModelFrame models = initialModels(params_, *extractor_, source.name());
  FeatureWorker worker(features_);
  io::Frame frame;
  if (!source.next(frame)) return 0;
  FrameHeader header = headerOf(frame, source);
  std::future<FeatureFrame> features = worker.submit(header, frame.image);
  int count = 0;
  for (;;) {
    // Frame t+1 is queued before frame t is finished, so that the worker goes
    // from the features of t straight to those of t+1 while this thread does
    // flow, tracker and learner of t. Each frame gets an io::Frame of its
    // own: the worker reads its image while the source decodes the next.
    io::Frame next;
    const bool more = source.next(next);
    std::future<FeatureFrame> next_features;
    if (more) next_features = worker.submit(headerOf(next, source), next.image);
    const FlowFrame flow = flow_.process(header, frame.image);
    finishFrame(features.get(), flow, models, on_frame);
    ++count;
    if (!more) {
      cpu_.features_s = worker.cpuSeconds();
      return count;
    }
    frame = std::move(next);
    header = headerOf(frame, source);
    features = std::move(next_features);
  }
}

}  // namespace odamot::pipeline
