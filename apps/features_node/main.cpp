// odamot-features: IMAGE(t) -> FEATURES(t), the proposals and the dense
// feature map of each frame (pipeline::FeatureStage).
#include <iostream>
#include <optional>
#include <string>

#include "odamot/nodes/conversions.hpp"
#include "odamot/nodes/image_codec.hpp"
#include "odamot/nodes/node_main.hpp"
#include "odamot/nodes/stage_cpu.hpp"
#include "odamot/pipeline/stages.hpp"
#include "odamot/transport/frame_stage.hpp"

int main(int argc, char** argv) {
  using namespace odamot;
  namespace channels = transport::channels;
  return nodes::runNode(
      argc, argv, "features", "IMAGE(t) -> FEATURES(t): proposals and the dense feature map",
      [](transport::Node& node, const nodes::NodeSetup& setup) {
        const pipeline::FeatureStage stage(setup.pipeline, pipeline::createExtractor(setup.pipeline.features));
        std::optional<features_t> last;
        nodes::StageCpuMeter cpu;
        using Stage = transport::FrameStage<image_t>;
        Stage frames(node, {{{channels::kImage, 0, {}}}}, setup.inputs, [&](const Stage::Frame& frame) {
          const image_t& image = *std::get<0>(frame.inputs);
          std::string damage;
          // The stage only reads the frame while the message is held.
          const cv::Mat bgr = nodes::viewOrDecodeImage(image, &damage);
          if (!damage.empty()) node.countCorruptFrame(image.header, "IMAGE " + damage + "; processed as decoded");
          cpu.start();
          pipeline::FeatureFrame features = stage.process(nodes::toFrameHeader(image.header), bgr);
          cpu.stop();
          last = nodes::toMessage(std::move(features));
          node.publish(channels::kFeatures, *last);
        });
        if (transport::Node::restartCount() > 0) frames.resumeWithoutState();
        frames.onRepeat([&](int frame) {
          if (last && last->header.frame == frame) node.publish(channels::kFeatures, *last);
        });
        const int code = node.run();
        const std::string split = cpu.summary("features", nodes::processCpuSeconds());
        if (!split.empty()) std::cerr << split << "\n";
        return code;
      });
}
