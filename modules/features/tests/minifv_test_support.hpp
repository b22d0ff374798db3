#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "odamot/common/random.hpp"
#include "odamot/features/minifv_model.hpp"

namespace odamot::features::testing {

// A deterministic BGR texture with blobs and edges at several scales.
inline cv::Mat texture(int width, int height, uint64_t seed) {
  Rng rng(seed);
  std::vector<cv::Mat> channels;
  for (int ch = 0; ch < 3; ++ch) {
    cv::Mat sum(height, width, CV_32F, cv::Scalar(0));
    for (double sigma : {1.0, 3.0, 8.0}) {
      cv::Mat noise(height, width, CV_32F);
      for (int r = 0; r < height; ++r)
        for (int c = 0; c < width; ++c) noise.at<float>(r, c) = static_cast<float>(rng.normal());
      cv::GaussianBlur(noise, noise, cv::Size(), sigma);
      cv::normalize(noise, noise, -1, 1, cv::NORM_MINMAX);
      sum += noise;
    }
    cv::normalize(sum, sum, 0, 255, cv::NORM_MINMAX);
    cv::Mat plane;
    sum.convertTo(plane, CV_8U);
    channels.push_back(plane);
  }
  cv::Mat image;
  cv::merge(channels, image);
  return image;
}

// A model fitted on the descriptors of a few textures.
inline MiniFvModel textureModel(const DenseDescriptorParams& params = {}, int components = 64) {
  DescriptorRows all;
  for (uint64_t seed = 100; seed < 103; ++seed) {
    const DescriptorRows d = computeDenseDescriptors(texture(160, 120, seed), 4, params).values;
    DescriptorRows grown(all.rows() + d.rows(), d.cols());
    if (all.rows() > 0) grown.topRows(all.rows()) = all;
    grown.bottomRows(d.rows()) = d;
    all.swap(grown);
  }
  return MiniFvModel::fit(all, params, components);
}

}  // namespace odamot::features::testing
