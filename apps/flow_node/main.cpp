// odamot-flow: IMAGE(t-1), IMAGE(t) -> FLOW(t), the dense optical flow of each
// frame from the previous one (pipeline::FlowStage keeps the previous image).
#include <optional>
#include <string>
#include <utility>

#include "odamot/nodes/conversions.hpp"
#include "odamot/nodes/image_codec.hpp"
#include "odamot/nodes/node_main.hpp"
#include "odamot/pipeline/stages.hpp"
#include "odamot/transport/frame_stage.hpp"

int main(int argc, char** argv) {
  using namespace odamot;
  namespace channels = transport::channels;
  return nodes::runNode(
      argc, argv, "flow", "IMAGE(t-1), IMAGE(t) -> FLOW(t): dense optical flow",
      [](transport::Node& node, const nodes::NodeSetup& setup) {
        pipeline::FlowStage stage(setup.pipeline.flow);
        std::optional<flow_t> last;
        using Stage = transport::FrameStage<image_t>;
        // Frames come in order; after a skipped frame (real rate) the stage has
        // no previous image of t-1 and sends an empty flow, as for a first frame.
        // Restarted in order (lockstep), an image without its predecessor only
        // becomes the previous image. It is the player's re-sent IMAGE(t-1),
        // and FLOW(t) follows with the re-sent IMAGE(t), as an uninterrupted run
        // computes it; or it is the player's newest IMAGE(t), published before
        // the re-sent ones arrived, and the stage takes the earlier image
        // again and asks for IMAGE(t-1) on (resumeAgainFrom), without which no
        // FLOW(t) would ever go out and the run would stall.
        bool warming_up = transport::Node::restartCount() > 0 && setup.inputs.delivery == transport::Delivery::kInOrder;
        Stage frames(node, {{{channels::kImage, 0, {}}}}, setup.inputs, [&](const Stage::Frame& frame) {
          const image_t& image = *std::get<0>(frame.inputs);
          std::string damage;
          const cv::Mat bgr = nodes::decodeImage(image, &damage);
          if (!damage.empty()) node.countCorruptFrame(image.header, "IMAGE " + damage + "; processed as decoded");
          const pipeline::FlowFrame flow = stage.process(nodes::toFrameHeader(image.header), bgr);
          if (warming_up && flow.previous_frame < 0 && frame.frame > setup.inputs.first_frame) {
            frames.resumeAgainFrom(frame.frame);
            return;
          }
          warming_up = false;
          last = nodes::toMessage(flow, bgr.size());
          node.publish(channels::kFlow, *last);
        });
        if (transport::Node::restartCount() > 0) frames.resumeWithoutState();
        frames.onRepeat([&](int frame) {
          if (last && last->header.frame == frame) node.publish(channels::kFlow, *last);
        });
        return node.run();
      });
}
