#include "odamot/pipeline/sequential_pipeline.hpp"

namespace odamot::pipeline {

SequentialPipeline::SequentialPipeline(const PipelineParams& params)
    : params_(params),
      extractor_(createExtractor(params.features)),
      features_(params, extractor_),
      flow_(params.flow),
      tracker_(params, extractor_),
      learner_(params, extractor_) {}

int SequentialPipeline::run(io::SequenceSource& source, const FrameCallback& on_frame) {
  ModelFrame models = initialModels(params_, *extractor_, source.name());
  io::Frame frame;
  int count = 0;
  while (source.next(frame)) {
    const FrameHeader header{frame.utime, source.name(), frame.index};
    const FeatureFrame features = features_.process(header, frame.image);
    const FlowFrame flow = flow_.process(header, frame.image);
    const TrackFrame tracks = tracker_.process(features, flow, models);
    models = learner_.process(features, tracks);
    on_frame(features, tracks, models);
    ++count;
  }
  return count;
}

}  // namespace odamot::pipeline
