// RANSAC planes with PCL (the only PCL templates outside pcd_io.cpp).
#include "perception/planes.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "perception/frame.hpp"

namespace knowbot {
namespace perception {

namespace {
// Neighbours farther apart than kJumpAbs + kJumpRel z^2 per pixel are across a depth jump (as SegmentParams).
constexpr double kJumpAbs = 0.01, kJumpRel = 0.015;
}  // namespace

PlaneSet extractPlanes(const Frame& f, const PlaneParams& p) {
  if (!f.consistent()) throw PerceptionError("frame buffers do not match its size", "", "frame");
  if (p.max_planes < 0 || p.max_planes > 16) throw PerceptionError("max_planes must be in 0..16", "", "planes.max_planes");
  if (p.stride < 1 || p.stride > 16) throw PerceptionError("stride must be in 1..16", "", "planes.stride");
  if (!(p.distance > 0)) throw PerceptionError("distance must be positive", "", "planes.distance");
  const int W = f.width, H = f.height;
  PlaneSet out;
  out.pixel_plane.assign(size_t(W) * H, -1);

  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  std::vector<Eigen::Vector3f> normals;  // per sampled point; zero when undefined
  for (int r = p.stride / 2; r < H; r += p.stride)
    for (int c = p.stride / 2; c < W; c += p.stride) {
      const int k = r * W + c;
      if (!f.valid(k)) continue;
      cloud->push_back(pcl::PointXYZ(f.xyz[3 * k], f.xyz[3 * k + 1], f.xyz[3 * k + 2]));
      Eigen::Vector3f n;
      normals.push_back(normalAt(f, k, p.normal_step, kJumpAbs, kJumpRel, n) ? n : Eigen::Vector3f::Zero());
    }
  const size_t total = cloud->size();
  if (total < 10) return out;
  const size_t need = std::max<size_t>(10, static_cast<size_t>(p.min_fraction * total));

  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(p.distance);
  seg.setMaxIterations(p.iterations);
  seg.setOptimizeCoefficients(true);
  const float cos_agree = static_cast<float>(std::cos(p.normal_angle * 3.14159265358979323846 / 180.0));
  // Largest first; a fit that is no real plane counts as a failure, and the second failure ends the search.
  for (int failures = 0; failures < 2 && int(out.planes.size()) < p.max_planes && cloud->size() >= need;) {
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coef;
    seg.setInputCloud(cloud);
    seg.segment(inliers, coef);
    if (inliers.indices.size() < need || coef.values.size() != 4) break;
    Plane pl;
    pl.normal = Eigen::Vector3f(coef.values[0], coef.values[1], coef.values[2]);
    const float norm = pl.normal.norm();
    if (!(norm > 0)) break;
    pl.normal /= norm;
    pl.d = coef.values[3] / norm;
    if (pl.d < 0) {  // the sensor (origin) is on the positive side: signedDistance(0) = d > 0
      pl.normal = -pl.normal;
      pl.d = -pl.d;
    }
    // A real plane: most inliers have a local normal along the plane's (not a slice through several objects).
    int with_normal = 0, agree = 0;
    for (int i : inliers.indices) {
      if (normals[i].isZero()) continue;
      ++with_normal;
      if (std::abs(normals[i].dot(pl.normal)) >= cos_agree) ++agree;
    }
    if (with_normal > 0 && agree >= p.normal_agreement * with_normal) out.planes.push_back(pl);
    else ++failures;
    // Remove the inliers from the working cloud either way.
    std::vector<char> is_in(cloud->size(), 0);
    for (int i : inliers.indices) is_in[i] = 1;
    pcl::PointCloud<pcl::PointXYZ>::Ptr rest(new pcl::PointCloud<pcl::PointXYZ>);
    std::vector<Eigen::Vector3f> rest_normals;
    rest->reserve(cloud->size() - inliers.indices.size());
    for (size_t i = 0; i < cloud->size(); ++i)
      if (!is_in[i]) {
        rest->push_back((*cloud)[i]);
        rest_normals.push_back(normals[i]);
      }
    cloud = rest;
    normals.swap(rest_normals);
  }
  // Full-resolution classification: the first (largest) plane within distance wins.
  const float dist = static_cast<float>(p.distance);
  for (int k = 0; k < W * H; ++k) {
    if (!f.valid(k)) continue;
    const Eigen::Vector3f pt = f.point(k);
    for (size_t q = 0; q < out.planes.size(); ++q)
      if (std::abs(out.planes[q].signedDistance(pt)) <= dist) {
        out.pixel_plane[k] = static_cast<int8_t>(q);
        ++out.planes[q].inliers;
        break;
      }
  }
  return out;
}

}  // namespace perception
}  // namespace knowbot
