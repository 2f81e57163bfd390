#pragma once
/// World files (config/worlds/*.yaml) and the seeded `forest` generator.
///
/// File format (strict: unknown keys and impossible values are errors naming the file and key):
///
///     name: forest50                      # optional, default: file stem
///     bounds_m: {min_xy: [-25, -25], max_xy: [25, 25]}
///     ceiling_m: 2.5                      # flight ceiling
///     start_xy_m: [-23, -23]              # optional (required with forest)
///     goal_xy_m: [23, 23]                 # optional (required with forest)
///     grid_cell_m: 1.0                    # optional, query index cell size
///     boxes:                              # optional
///       - {center_xy_m: [1, 2], size_xy_m: [0.6, 0.4], height_m: 1.0, yaw_rad: 0.3, base_z_m: 0}
///     cylinders:                          # optional
///       - {center_xy_m: [3, 4], radius_m: 0.3, height_m: 2.0, base_z_m: 0}
///     forest:                             # optional generator, adds to the listed obstacles
///       seed: 1
///       pillar_density_per_m2: 0.2        # see ForestParams for every key
///       ...
#include "tabv/sim/world.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tabv::config {
template <class T>
struct Leaf;
}  // namespace tabv::config

namespace tabv::sim {

/// A closed interval [min, max]; YAML: a list of two numbers.
struct Range {
  double min = 0.0;
  double max = 0.0;
};

/// Seeded random forest in the world bounds (RA-L 2022 / paper Sec. VI-C style benchmark maps):
/// pillars (boxes or cylinders) of random width, a fraction low enough to fly over and the rest
/// taller than the flight ceiling, full-width fences across x that must be flown over, and clear
/// discs around start and goal.
struct ForestParams {
  std::uint64_t seed = 1;
  /// Pillars per square metre of the bounds rectangle.
  double pillar_density_per_m2 = 0.2;
  /// Full width of a pillar (box side or cylinder diameter).
  Range pillar_width_m{0.8, 1.2};
  /// Fraction of pillars that are cylinders (the rest are boxes with random yaw).
  double cylinder_fraction = 0.5;
  /// Fraction of pillars the vehicle can fly over; their height is drawn from low_height_m.
  double low_pillar_fraction = 0.3;
  Range low_height_m{0.8, 1.25};
  /// Tall pillars reach above the ceiling (min must exceed ceiling_m).
  Range tall_height_m{3.5, 5.0};
  /// Fences span the whole bounds in y, evenly spaced in x between start and goal.
  int fence_count = 1;
  double fence_height_m = 1.0;
  double fence_thickness_m = 0.2;
  /// No pillar comes within this distance of start and goal; fences must stay outside too.
  double clear_radius_m = 2.0;
  /// Minimum gap between the half-width circles of two pillars (exact for cylinders; the corners
  /// of a box may come up to 0.21 x its width closer).
  double min_gap_m = 0.5;

  /// Lists every key of a world file's `forest` map (tabv/config/config.hpp). Constraints that
  /// involve the world (ceiling, bounds, start and goal) are checked by validate().
  template <class V>
  void visit(V& v) {
    v("seed", seed, {"", {}, {}, "random seed (tabv run --seed overrides it)"});
    v("pillar_density_per_m2", pillar_density_per_m2, {"1/m^2", 0.0, 10.0, "pillars per square metre"});
    v("pillar_width_m", pillar_width_m, {"m", 1e-3, 100.0, "[min, max] full width of a pillar"});
    v("cylinder_fraction", cylinder_fraction, {"", 0.0, 1.0, "fraction of pillars that are cylinders"});
    v("low_pillar_fraction", low_pillar_fraction, {"", 0.0, 1.0, "fraction of pillars low enough to fly over"});
    v("low_height_m", low_height_m, {"m", 1e-3, 1000.0, "[min, max] height of low pillars (below ceiling_m)"});
    v("tall_height_m", tall_height_m, {"m", 1e-3, 1000.0, "[min, max] height of tall pillars (above ceiling_m)"});
    v("fence_count", fence_count, {"", 0, 100, "full-width fences between start and goal"});
    v("fence_height_m", fence_height_m, {"m", 1e-3, 1000.0, "fence height (below ceiling_m)"});
    v("fence_thickness_m", fence_thickness_m, {"m", 1e-3, 100.0, "fence thickness"});
    v("clear_radius_m", clear_radius_m, {"m", 0.0, 1000.0, "obstacle-free radius around start and goal"});
    v("min_gap_m", min_gap_m, {"m", 0.0, 100.0, "minimum gap between pillars"});
  }
};

/// Empty if params are consistent with info (which must hold start and goal), else a message
/// naming the field at fault.
std::string validate(const ForestParams& params, const WorldInfo& info);

/// Generates the forest (params.seed unless seed is given) and adds it to extra_obstacles.
/// Throws std::invalid_argument if the params are invalid or the pillars cannot be placed.
World generate_forest(const WorldInfo& info, const ForestParams& params,
                      std::optional<std::uint64_t> seed = std::nullopt, std::vector<Obstacle> extra_obstacles = {},
                      double grid_cell_m = 1.0);

/// The parsed contents of a world file.
struct WorldFile {
  std::string path;
  WorldInfo info;
  double grid_cell_m = 1.0;
  std::vector<Obstacle> obstacles;
  std::optional<ForestParams> forest;
};

/// Parses a world file strictly through the config loader. Throws tabv::Error
/// "<path>:<line>: key '<key>' <problem>".
WorldFile parse_world_file(const std::string& path);
/// Same, from YAML text; `name_for_errors` stands in for the path in messages.
WorldFile parse_world_yaml(const std::string& yaml_text, const std::string& name_for_errors);

/// Builds the World (runs the generator with the file's seed, or seed_override if given).
World build_world(const WorldFile& file, std::optional<std::uint64_t> seed_override = std::nullopt);

/// parse_world_file + build_world.
World load_world(const std::string& path, std::optional<std::uint64_t> seed_override = std::nullopt);

}  // namespace tabv::sim

/// A Range is written as a list of two numbers [min, max].
template <>
struct tabv::config::Leaf<tabv::sim::Range> {
  using Repr = Eigen::Vector2d;
  static Repr to_repr(const tabv::sim::Range& r) { return {r.min, r.max}; }
  static std::string from_repr(const Repr& v, tabv::sim::Range* r) {
    if (v.x() > v.y()) return "min must not exceed max";
    *r = {v.x(), v.y()};
    return "";
  }
};
