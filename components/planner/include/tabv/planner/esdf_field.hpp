#pragma once
/// @file
/// The planner's view of a mapping ESDF (tabv::mapping::Esdf): the one-class adapter that lets the
/// planner plan on the sensed map (navigation) or on a world's ground-truth ESDF (benchmarks).
#include <memory>

#include "tabv/mapping/esdf.hpp"
#include "tabv/planner/distance_field.hpp"

namespace tabv::planner {

class EsdfField final : public DistanceField {
 public:
  /// Shares the ESDF (built by the caller).
  explicit EsdfField(std::shared_ptr<const mapping::Esdf> esdf) : esdf_(std::move(esdf)) {}

  double distance(const Eigen::Vector3d& p_W) const override { return esdf_->distance(p_W); }
  double distance_and_gradient(const Eigen::Vector3d& p_W, Eigen::Vector3d* grad_W) const override {
    return esdf_->distance_and_gradient(p_W, grad_W);
  }
  /// The ESDF's box (empty before it is built).
  Eigen::AlignedBox3d bounds() const override {
    if (!esdf_->built()) return Eigen::AlignedBox3d();
    return Eigen::AlignedBox3d(esdf_->min_W(), esdf_->max_W());
  }
  const mapping::Esdf& esdf() const { return *esdf_; }

 private:
  std::shared_ptr<const mapping::Esdf> esdf_;
};

}  // namespace tabv::planner
