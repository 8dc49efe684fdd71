#include "vantage/sim/depth_camera.hpp"

#include <algorithm>

#include "vantage/parallel.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage::sim {

DepthCamera::DepthCamera(const Scene& scene, const CameraModel& camera, const DepthNoise& noise, int pixel_step,
                         int threads)
    : scene_(scene), camera_(camera), noise_(noise), step_(std::max(1, pixel_step)), threads_(std::max(1, threads)) {
  scene_.build();
}

std::vector<float> DepthCamera::depthImage(const Pose& T, std::mt19937_64* rng) const {
  const int w = camera_.width / step_, h = camera_.height / step_;
  std::vector<float> depth(static_cast<std::size_t>(w) * h, 0.f);
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d o = T.translation();
  // The rays on the threads, the noise after them in pixel order: the same draws at any count.
  std::vector<double> hit(depth.size());
  parallelFor(std::size_t(h), threads_, [&](std::size_t r0, std::size_t r1) {
    std::vector<Eigen::Vector3d> dirs(static_cast<std::size_t>(w));
    for (int r = int(r0); r < int(r1); ++r) {
      // Camera-frame rays with z = 1: the hit distance along one is its depth.
      for (int c = 0; c < w; ++c) dirs[std::size_t(c)] = R * camera_.pixelRay((c + 0.5) * step_, (r + 0.5) * step_);
      scene_.intersectFan(o, dirs.data(), dirs.size(), camera_.far_m, &hit[static_cast<std::size_t>(r) * w]);
    }
  });
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const double z = hit[i];
    if (z < camera_.near_m || z > camera_.far_m) continue;
    double zn = z;
    if (rng && noise_.enabled) zn += noise_.sigma(z) * gauss(*rng);
    depth[i] = static_cast<float>(zn);
  }
  return depth;
}

std::vector<Eigen::Vector3f> DepthCamera::capture(const Pose& T, std::mt19937_64& rng) const {
  const std::vector<float> depth = depthImage(T, &rng);
  const int w = camera_.width / step_;
  // Room for the pixels that hit, not for every pixel: a capture is kept for the whole mission,
  // and room it never fills still takes the huge pages its points touch.
  std::vector<Eigen::Vector3f> pts;
  pts.reserve(std::size_t(std::count_if(depth.begin(), depth.end(), [](float d) { return d > 0.f; })));
  for (std::size_t i = 0; i < depth.size(); ++i) {
    if (depth[i] <= 0.f) continue;
    const int r = static_cast<int>(i / w), c = static_cast<int>(i % w);
    const Eigen::Vector3d ray = camera_.pixelRay((c + 0.5) * step_, (r + 0.5) * step_);
    pts.push_back((ray * depth[i]).cast<float>());
  }
  return pts;
}

}  // namespace vantage::sim
