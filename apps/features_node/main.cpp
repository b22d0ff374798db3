// odamot-features: IMAGE(t) -> FEATURES(t), the proposals and the dense
// feature map of each frame (pipeline::FeatureStage).
#include <optional>
#include <string>

#include "odamot/nodes/conversions.hpp"
#include "odamot/nodes/image_codec.hpp"
#include "odamot/nodes/node_main.hpp"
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
        using Stage = transport::FrameStage<image_t>;
        Stage frames(node, {{{channels::kImage, 0, {}}}}, setup.inputs, [&](const Stage::Frame& frame) {
          const image_t& image = *std::get<0>(frame.inputs);
          std::string damage;
          const cv::Mat bgr = nodes::decodeImage(image, &damage);
          if (!damage.empty()) node.countCorruptFrame(image.header, "IMAGE " + damage + "; processed as decoded");
          last = nodes::toMessage(stage.process(nodes::toFrameHeader(image.header), bgr));
          node.publish(channels::kFeatures, *last);
        });
        if (transport::Node::restartCount() > 0) frames.resumeWithoutState();
        frames.onRepeat([&](int frame) {
          if (last && last->header.frame == frame) node.publish(channels::kFeatures, *last);
        });
        return node.run();
      });
}
