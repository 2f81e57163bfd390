#include "tabv/planner/map_planning.hpp"

#include <chrono>
#include <utility>

namespace tabv::planner {

MapFields::MapFields(double resolution_m, double unknown_near_occupied_m, const mapping::EsdfOptions& options)
    : resolution_m_(resolution_m), unknown_near_occupied_m_(unknown_near_occupied_m), options_(options) {}

std::shared_ptr<EsdfField> MapFields::build(const mapping::PackedOccupancyMap* map, const Eigen::AlignedBox3d& window,
                                            bool unseen_margin) {
  const auto t0 = std::chrono::steady_clock::now();
  grid_.reset_aligned(window.min(), window.max(), resolution_m_,
                      map != nullptr ? mapping::CellState::kUnknown : mapping::CellState::kFree);
  if (map != nullptr) {
    map->rasterise(&grid_);
    if (unseen_margin) mapping::occupy_unknown_near_occupied(unknown_near_occupied_m_, &grid_);
  }
  last_occupied_voxels_ = grid_.count(mapping::CellState::kOccupied);
  // Esdf::build overwrites all its buffers, so reusing them saves allocating and faulting in some
  // 10 MB per build (four a second on-line).
  std::shared_ptr<mapping::Esdf>& esdf = esdfs_[static_cast<std::size_t>(next_)];
  next_ = 1 - next_;
  if (!esdf || esdf.use_count() > 1) esdf = std::make_shared<mapping::Esdf>(options_);
  esdf->build(grid_);
  last_build_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return std::make_shared<EsdfField>(esdf);
}

MapPlanResult plan_on_map(const Planner& planner, const StartState& start, const Goal& goal,
                          const mapping::PackedOccupancyMap* map, const Eigen::AlignedBox3d& window,
                          MapFields* fields) {
  MapPlanResult r;
  r.unseen_margin = fields->has_margin() && map != nullptr;
  r.field = fields->build(map, window, r.unseen_margin);
  r.field_ms = fields->last_build_ms();
  r.plan = planner.Plan(start, goal, r.field.get());
  if (r.plan.ok() || !r.unseen_margin) return r;
  std::shared_ptr<EsdfField> seen = fields->build(map, window, false);
  r.field_ms += fields->last_build_ms();
  PlanResult without = planner.Plan(start, goal, seen.get());
  if (!without.ok()) return r;
  without.frontend_s += r.plan.frontend_s;
  without.backend_s += r.plan.backend_s;
  r.margin_failure = std::string(ToString(r.plan.status)) + ": " + r.plan.message;
  r.plan = std::move(without);
  r.field = std::move(seen);
  r.unseen_margin = false;
  r.fell_back = true;
  return r;
}

}  // namespace tabv::planner
