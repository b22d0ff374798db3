#pragma once

// A Darknet YOLO model (a .cfg, its .weights and the class names), read
// without a DNN runtime: the cfg is parsed layer by layer to know every
// layer's channels and stride, which fixes where each layer's parameters sit
// in the .weights file. What ODAMOT needs from it are the detection heads:
// each is a 1x1 convolution with linear activation over one dense map, so its
// objectness and class logits are linear models over that map (the generic
// linear detector of the CNN profiles, docs/architecture.md).
//
// The files are checked against a list of SHA-256 digests (`sha256sum`
// format) before anything else is read, so a profile only ever runs the model
// it was made for.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "odamot/common/box.hpp"
#include "odamot/features/feature_map.hpp"

namespace odamot::features {

struct DarknetFiles {
  std::string cfg;
  std::string weights;
  std::string names;  // class names, one a line (coco.names)
  // The digest list naming the three files by their base names; empty: the
  // file SHA256SUMS in the cfg's folder.
  std::string digests;
};

// Entries of one head's output channels for anchor a: channel a * (5 + classes) + entry.
enum YoloEntry { kYoloTx = 0, kYoloTy = 1, kYoloTw = 2, kYoloTh = 3, kYoloObjectness = 4, kYoloFirstClass = 5 };

// One detection head: outputs = weights * map(cell) + bias at every cell of
// its input map. A box of anchor a at cell (row, col) is centred at
// ((col + sigmoid(tx)) * stride, (row + sigmoid(ty)) * stride) with size
// (anchor_w * exp(tw), anchor_h * exp(th)), in network input pixels.
struct YoloHead {
  int stride = 0;                             // network input pixels per cell of its map
  int channels = 0;                           // channels of the input map
  int classes = 0;                            // class logits per anchor
  std::vector<std::array<float, 2>> anchors;  // (w, h), network input pixels, in mask order
  std::vector<int> mask;                      // indices of the anchors in the cfg's anchor list
  Eigen::MatrixXf weights;                    // anchors * (5 + classes) rows, `channels` columns
  Eigen::VectorXf bias;
  // The OpenCV layer whose output is the head's input map (e.g. "bn_128"),
  // and the darknet layer index of the head's convolution.
  std::string input_layer;
  int conv_layer = 0;
  int cfg_line = 0;  // line of the [yolo] section

  int outputsPerAnchor() const { return 5 + classes; }
  int row(int anchor, int entry) const { return anchor * outputsPerAnchor() + entry; }
};

// The logistic function of the heads' outputs, written for both signs so
// that exp never overflows.
double sigmoid(double x);

// The box anchor `anchor` of `head` decodes at cell (row, col) of `level`
// (the head's input map) from its outputs tx, ty, tw, th there, in image
// pixels and unclipped, as darknet's [yolo] layer: centre ((col +
// sigmoid(tx)), (row + sigmoid(ty))) cells, size anchor * exp(tw, th) /
// scale. The one decoding of proposals::HeadProposals and the tracker's
// scale term (tracking::headBoxAt).
Box decodeYoloBox(const YoloHead& head, const FeatureLevel& level, int anchor, int row, int col, double tx,
                  double ty, double tw, double th);

struct DarknetModel {
  DarknetFiles files;
  std::string cfg_sha256;
  std::string weights_sha256;
  std::string names_sha256;
  std::vector<std::string> class_names;
  std::vector<YoloHead> heads;  // finest stride first
  int max_stride = 0;           // the network input must be a multiple of it

  // Index of a class name in the names file; throws InputError naming the
  // file and listing a few names when it is not there.
  int classIndex(const std::string& name) const;
};

// Checks the digests, parses the cfg, reads the weights and the names.
// Throws InputError naming the file (and the line for the cfg) for: a missing
// file or digest entry, a digest mismatch, a layer type or option the reader
// does not know, a weights file whose size is not what the cfg needs
// (truncated or for another cfg), a head that is not a 1x1 linear convolution
// with anchors x (5 + classes) filters over a convolutional layer, or a names
// file whose count differs from the heads' classes.
DarknetModel loadDarknetModel(const DarknetFiles& files);

// The digest list in `sha256sum` format: "<64 hex>  <name>" per line (a "*"
// before the name, for binary mode, is accepted). Returns the digest of
// `file_name`; throws InputError naming the list when it has no such entry or
// a malformed line.
std::string expectedDigest(const std::string& digest_list, const std::string& file_name);

}  // namespace odamot::features
