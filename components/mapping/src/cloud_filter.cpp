#include "tabv/mapping/cloud_filter.hpp"

#include <pcl/common/transforms.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "tabv/sim/pinhole.hpp"

namespace tabv::mapping {

void FilteredCloud::clear() {
  hits_W.clear();
  free_rays_W.clear();
  points_in = no_measurement = no_return = no_return_unused = no_return_skipped = invalid = too_near = beyond_range =
      ground = obstacle_points = 0;
  camera_model_mismatch = false;
}

struct CloudFilter::Impl {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cropped{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::PointCloud<pcl::PointXYZ>::Ptr world{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::PointCloud<pcl::PointXYZ>::Ptr hits{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::PointCloud<pcl::PointXYZ>::Ptr rays{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::PointCloud<pcl::PointXYZ> downsampled;
  std::vector<std::uint8_t> cut;  // per cropped point: 1 = a ray cut at max_range_m
  pcl::VoxelGrid<pcl::PointXYZ> grid;
};

CloudFilter::CloudFilter(const MappingParams& params) : params_(params), impl_(std::make_unique<Impl>()) {
  std::string error;
  if (!params.IsValid(&error)) throw std::invalid_argument("mapping params: " + error);
  const auto leaf = static_cast<float>(params.downsample_leaf_m);
  impl_->grid.setLeafSize(leaf, leaf, leaf);
  // The camera's own pixel rays (the model DepthCamera casts with), for its no-return pixels.
  const sim::PinholeModel pinhole =
      sim::PinholeModel::from_fov(params.camera_width_px, params.camera_height_px, params.camera_horizontal_fov_rad,
                                  params.camera_vertical_fov_rad);
  rays_C_.reserve(static_cast<std::size_t>(params.camera_width_px) * static_cast<std::size_t>(params.camera_height_px));
  for (int v = 0; v < params.camera_height_px; ++v) {
    for (int u = 0; u < params.camera_width_px; ++u) rays_C_.push_back(pinhole.ray_C(u, v).normalized().cast<float>());
  }
}

CloudFilter::~CloudFilter() = default;

void CloudFilter::filter(const float* xyz, std::size_t n_points, std::uint32_t width, std::uint32_t height,
                         bool in_world_frame, const Eigen::Isometry3d& T_WC, FilteredCloud* out) {
  out->clear();
  out->points_in = n_points;
  out->origin_W = T_WC.translation();
  Impl& m = *impl_;
  m.cropped->clear();
  m.cropped->reserve(n_points);
  m.cut.clear();
  // Range crop about the sensor: in C the sensor is the origin, in W it is origin_W.
  const Eigen::Vector3f o = in_world_frame ? Eigen::Vector3f(out->origin_W.cast<float>()) : Eigen::Vector3f::Zero();
  const auto r_min = static_cast<float>(params_.min_range_m);
  const auto r_max = static_cast<float>(params_.max_range_m);
  // A no-return pixel's ray, in the cloud's frame: its pixel's direction (rotated to W for a world
  // cloud) from the sensor, as long as the ray is known free and at most max_range_m.
  out->camera_model_mismatch = width != static_cast<std::uint32_t>(params_.camera_width_px) ||
                               height != static_cast<std::uint32_t>(params_.camera_height_px) ||
                               n_points != rays_C_.size();
  const bool use_no_return = !out->camera_model_mismatch && params_.no_return_range_m > 0.0;
  const auto free_length = static_cast<float>(std::min(params_.no_return_range_m, params_.max_range_m));
  const Eigen::Matrix3f R = in_world_frame ? Eigen::Matrix3f(T_WC.linear().cast<float>()) : Eigen::Matrix3f::Identity();
  const float inf = std::numeric_limits<float>::infinity();
  // This cloud's sub-grid of no-return pixels: rows v = ov, ov + stride, ..., columns likewise.
  const auto stride = static_cast<std::uint64_t>(params_.no_return_pixel_stride);
  const std::uint64_t phase = clouds_++ % (stride * stride);
  const std::uint64_t ou = phase % stride, ov = phase / stride;
  for (std::size_t i = 0; i < n_points; ++i) {
    const float* p = xyz + 3 * i;
    const bool finite = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    if (!finite) {
      if (std::isnan(p[0]) && std::isnan(p[1]) && std::isnan(p[2])) {
        ++out->no_measurement;
      } else if (p[0] == inf && p[1] == inf && p[2] == inf) {
        if (!use_no_return) {
          ++out->no_return_unused;
          continue;
        }
        if ((i % width) % stride != ou || (i / width) % stride != ov) {
          ++out->no_return_skipped;
          continue;
        }
        ++out->no_return;
        const Eigen::Vector3f e = o + free_length * (R * rays_C_[i]);
        m.cropped->push_back(pcl::PointXYZ(e.x(), e.y(), e.z()));
        m.cut.push_back(1);
      } else {
        ++out->invalid;
      }
      continue;
    }
    Eigen::Vector3f d(p[0] - o.x(), p[1] - o.y(), p[2] - o.z());
    const float r = d.norm();
    if (r < r_min) {
      ++out->too_near;
      continue;
    }
    if (r > r_max) {
      // OctoMap's maxrange: the ray tells that the first r_max metres are free.
      ++out->beyond_range;
      d *= r_max / r;
      m.cropped->push_back(pcl::PointXYZ(o.x() + d.x(), o.y() + d.y(), o.z() + d.z()));
      m.cut.push_back(1);
      continue;
    }
    m.cropped->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
    m.cut.push_back(0);
  }
  // To the world frame.
  pcl::PointCloud<pcl::PointXYZ>* world = m.cropped.get();
  if (!in_world_frame) {
    pcl::transformPointCloud(*m.cropped, *m.world, T_WC.matrix().cast<float>());  // keeps the order
    world = m.world.get();
  }
  // Floor out of the obstacle set: its rays still clear free space.
  m.hits->clear();
  m.rays->clear();
  const auto floor_z = static_cast<float>(params_.ground_height_m + params_.ground_height_tolerance_m);
  for (std::size_t i = 0; i < world->size(); ++i) {
    const pcl::PointXYZ& p = world->points[i];
    if (m.cut[i] != 0) {
      m.rays->push_back(p);
    } else if (p.z < floor_z) {
      ++out->ground;
      m.rays->push_back(p);
    } else {
      m.hits->push_back(p);
    }
  }
  out->obstacle_points = m.hits->size();
  // Voxel-grid downsampling (centroid per leaf).
  const auto downsample = [&m](const pcl::PointCloud<pcl::PointXYZ>::Ptr& in, std::vector<Eigen::Vector3f>* dst) {
    if (in->empty()) return;
    m.grid.setInputCloud(in);
    m.grid.filter(m.downsampled);
    dst->reserve(m.downsampled.size());
    for (const pcl::PointXYZ& p : m.downsampled.points) dst->emplace_back(p.x, p.y, p.z);
  };
  downsample(m.hits, &out->hits_W);
  downsample(m.rays, &out->free_rays_W);
}

}  // namespace tabv::mapping
