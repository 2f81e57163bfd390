#pragma once
/// @file
/// Planning on the sensed map: the ESDF of the planning window from the occupancy map, with or
/// without the margin around what the camera saw (unknown voxels near occupied ones are taken as
/// obstacles, planner param unknown_near_occupied_m), and the plan that falls back to the map as
/// seen when the margin closes every way. The navigation planner component is this plus DDS.
#include <array>
#include <cstddef>
#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "tabv/mapping/esdf.hpp"
#include "tabv/mapping/occupancy_grid.hpp"
#include "tabv/mapping/occupancy_map.hpp"
#include "tabv/planner/esdf_field.hpp"
#include "tabv/planner/planner.hpp"

namespace tabv::planner {

/// Builds ESDF fields over planning windows, reusing its buffers from build to build.
class MapFields {
 public:
  /// `unknown_near_occupied_m`: the unseen-side margin (0: none). `options`: the ESDF's.
  MapFields(double resolution_m, double unknown_near_occupied_m, const mapping::EsdfOptions& options);

  /// The ESDF over `window` from `map` (free space everywhere when map is null); with
  /// `unseen_margin`, unknown voxels within unknown_near_occupied_m of an occupied one are obstacles
  /// (mapping::occupy_unknown_near_occupied). Two ESDFs are used in turn: a build overwrites the one
  /// before the field returned last, unless that one is still held, so holding the last field
  /// while building the next is safe.
  std::shared_ptr<EsdfField> build(const mapping::PackedOccupancyMap* map, const Eigen::AlignedBox3d& window,
                                   bool unseen_margin);

  bool has_margin() const { return unknown_near_occupied_m_ > 0.0; }
  double last_build_ms() const { return last_build_ms_; }
  std::size_t last_occupied_voxels() const { return last_occupied_voxels_; }

 private:
  double resolution_m_;
  double unknown_near_occupied_m_;
  mapping::EsdfOptions options_;
  mapping::OccupancyGrid grid_;  ///< kept for its storage
  std::array<std::shared_ptr<mapping::Esdf>, 2> esdfs_;
  int next_ = 0;
  double last_build_ms_ = 0.0;
  std::size_t last_occupied_voxels_ = 0;
};

/// What plan_on_map did.
struct MapPlanResult {
  PlanResult plan;                   ///< frontend_s and backend_s: both attempts when it fell back
  std::shared_ptr<EsdfField> field;  ///< the field the plan was made on (the margin's if both failed)
  bool unseen_margin = false;        ///< `field` has the unseen-side margin
  bool fell_back = false;            ///< no plan with the margin, one on the map as seen
  std::string margin_failure;        ///< when it fell back: why the plan with the margin failed
  double field_ms = 0.0;             ///< building the field(s)
};

/// Plans from start to goal on the ESDF of `window`, with the unseen-side margin when `fields` has
/// one. The margin is a guess about unseen space: a vehicle at rest sees no more, so if it closed
/// every way it would wait for ever. When no plan is found with it, this plans on the map as seen;
/// if that fails too, the result is the first failure, on the margin's field.
MapPlanResult plan_on_map(const Planner& planner, const StartState& start, const Goal& goal,
                          const mapping::PackedOccupancyMap* map, const Eigen::AlignedBox3d& window, MapFields* fields);

}  // namespace tabv::planner
