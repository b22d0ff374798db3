#pragma once

// The cnn extractor's own convolution kernels inside OpenCV DNN (private to
// the features module). OpenCV 4.6 runs Yolo-Fastest's depthwise convolutions
// on a generic path (5x5 at a third of a GFLOP/s) and its small 1x1
// convolutions (4 to 224 channels) far below what the CPU does; together they
// were about 90 % of the forward pass (docs/benchmarks.md, "Where the ConvNet
// profile spends its time"). These layers compute the same convolutions, with
// the following batch normalisation and leaky/linear activation folded in as
// OpenCV folds them, and add every product in a fixed order per output value
// (bias, then channel by channel and tap by tap, each by one exactly rounded
// fused multiply-add), so the map is bitwise the same for any thread count
// and any SIMD width.
// Other convolutions (the first, 3x3 over RGB at stride 2) stay OpenCV's.

#include <string>
#include <vector>

#include <opencv2/dnn.hpp>

namespace odamot::features::detail {

// The instruction set the own kernels run on. Each one adds every product
// with one fused multiply-add (the baseline through std::fma) in the same
// order, so all of them give the same map; kBest is the fastest this CPU has.
enum class KernelIsa { kBest, kAvx512, kAvx2, kBaseline };

// Whether this CPU can run `isa` (kBest and kBaseline: always).
bool kernelIsaAvailable(KernelIsa isa);

// cv::dnn::readNetFromDarknet with the depthwise and the 1x1 (stride 1, no
// padding) convolutions replaced by the kernels above. Every layer is
// created before returning, so the replacement is registered only while this
// runs: another network read later in the process gets OpenCV's layers.
// `cfg` and `weights` are the files' bytes. Throws std::invalid_argument if
// the CPU cannot run `isa`.
cv::dnn::Net readDarknetWithOwnConvolutions(const std::vector<uchar>& cfg, const std::vector<uchar>& weights,
                                            KernelIsa isa = KernelIsa::kBest);

// Makes the own convolution `name` of `net` write nothing in the forward
// pass, for a layer whose output no output asked for needs: OpenCV runs every
// layer before the last output asked for. False if `name` is not an own
// convolution (then it still runs).
bool leaveUncomputed(cv::dnn::Net& net, const std::string& name);

// Has the own convolution `name` of `net` keep (a header of) the input blob
// it reads in each forward pass, for keptInput. False if `name` is not an
// own convolution.
bool keepInput(cv::dnn::Net& net, const std::string& name);

// The input blob the own convolution `name` read in the last forward pass
// (after keepInput; empty before the first pass or without keepInput).
cv::Mat keptInput(cv::dnn::Net& net, const std::string& name);

// Lets each block of own convolutions 1x1 -> depthwise (stride 1) -> 1x1
// run as one over stripes of rows, its two intermediate maps kept in cache
// (the same floats as layer by layer). A block qualifies when nothing but
// the next layer reads either intermediate map, none of `outputs` (the
// layers to be asked for) is one, and a layer after the block also reads the
// block's input (the residual blocks of Yolo-Fastest), so that OpenCV keeps
// that input until the block has run. Returns the number of blocks.
int fuseBlocks(cv::dnn::Net& net, const std::vector<std::string>& outputs);

}  // namespace odamot::features::detail
