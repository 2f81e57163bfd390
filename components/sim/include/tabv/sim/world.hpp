#pragma once
/// The world the vehicle moves in: a ground plane z = 0 and vertical prisms (boxes and cylinders)
/// standing on it. One description serves the simulator (the obstacles become MuJoCo geoms), the
/// planning benchmark (ground-truth map) and collision evaluation; the analytic queries here
/// (signed distance, occupancy, ray casting) need no MuJoCo.
///
/// Frames and units: world frame W, z up, metres. Box yaw is about +z_W.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace tabv::sim {

/// A vertical box or cylinder occupying z in [base_z_m, base_z_m + height_m].
struct Obstacle {
  enum class Shape { kBox, kCylinder };
  /// Why the obstacle is there; the forest generator tags its obstacles so benchmarks can count them.
  enum class Kind { kUser, kLowPillar, kTallPillar, kFence };

  Shape shape = Shape::kBox;
  Kind kind = Kind::kUser;
  Eigen::Vector2d center_xy_m = Eigen::Vector2d::Zero();
  /// Box only: half extents along the box's own x and y axes.
  Eigen::Vector2d half_size_xy_m = Eigen::Vector2d(0.5, 0.5);
  /// Cylinder only.
  double radius_m = 0.5;
  /// Box only: rotation of the box axes about +z_W.
  double yaw_rad = 0.0;
  double base_z_m = 0.0;
  double height_m = 1.0;

  static Obstacle box(const Eigen::Vector2d& center_xy_m, const Eigen::Vector2d& size_xy_m, double height_m,
                      double yaw_rad = 0.0, double base_z_m = 0.0, Kind kind = Kind::kUser);
  static Obstacle cylinder(const Eigen::Vector2d& center_xy_m, double radius_m, double height_m, double base_z_m = 0.0,
                           Kind kind = Kind::kUser);

  double top_z_m() const { return base_z_m + height_m; }
  /// Radius of the smallest circle about center_xy_m that contains the footprint.
  double footprint_radius_m() const;
  /// Axis-aligned bounding box of the footprint in the xy plane.
  Eigen::AlignedBox2d footprint_aabb() const;
};

/// Empty string if the obstacle is geometrically valid, else what is wrong (finite values,
/// positive sizes, base_z_m >= 0).
std::string validate(const Obstacle& obstacle);

const char* to_string(Obstacle::Shape shape);
const char* to_string(Obstacle::Kind kind);

/// Signed distance from p_W to the obstacle surface (negative inside), exact for both shapes.
/// If gradient is given it receives d(distance)/dp (unit length except on edges and ridges).
double obstacle_signed_distance(const Obstacle& obstacle, const Eigen::Vector3d& p_W,
                                Eigen::Vector3d* gradient = nullptr);

/// Ray-obstacle intersection: if the ray origin + t * direction hits the obstacle for some
/// t in [0, t_max], writes the smallest such t and returns true. An origin inside the obstacle
/// hits at t = 0. direction need not be unit length (t is then in units of |direction|).
bool intersect_ray(const Obstacle& obstacle, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                   double t_max, double* t_hit);

/// Rectangle of the map in the xy plane (where the planner may go and the forest is generated).
struct WorldBounds {
  Eigen::Vector2d min_xy_m = Eigen::Vector2d(-10.0, -10.0);
  Eigen::Vector2d max_xy_m = Eigen::Vector2d(10.0, 10.0);
};

/// Everything about a world except its obstacles.
struct WorldInfo {
  std::string name = "empty";
  WorldBounds bounds;
  /// Flight ceiling: the planner must stay below it; tall pillars reach above it.
  double ceiling_m = 3.0;
  std::optional<Eigen::Vector2d> start_xy_m;
  std::optional<Eigen::Vector2d> goal_xy_m;
};

/// Result of World::cast_ray.
struct RayHit {
  static constexpr int kGround = -1;
  static constexpr int kNone = -2;
  bool hit = false;
  double distance_m = std::numeric_limits<double>::infinity();
  /// Index into World::obstacles(), kGround for the plane z = 0, kNone without a hit.
  int obstacle_index = kNone;
};

/// Immutable set of obstacles with a uniform xy grid index for fast queries.
class World {
 public:
  /// Ground plane only.
  World();
  /// Validates every obstacle (throws std::invalid_argument naming the obstacle index and the
  /// field) and builds the grid index. grid_cell_m is the index cell size (queries are exact for
  /// any value; it only changes speed).
  World(WorldInfo info, std::vector<Obstacle> obstacles, double grid_cell_m = 1.0);

  const WorldInfo& info() const { return info_; }
  const std::string& name() const { return info_.name; }
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  /// Highest obstacle top, 0 for an empty world.
  double max_obstacle_top_m() const { return max_top_z_m_; }

  /// Signed distance from p_W to the nearest obstacle surface (negative inside one), exact.
  /// The ground plane is not an obstacle here (the vehicle drives on it); +inf for no obstacles.
  /// If gradient is given it receives the gradient of the nearest obstacle's distance.
  double signed_distance(const Eigen::Vector3d& p_W, Eigen::Vector3d* gradient = nullptr) const;

  /// True if p_W is under the ground (z < 0) or within inflation_m of an obstacle.
  bool is_occupied(const Eigen::Vector3d& p_W, double inflation_m = 0.0) const;

  /// First hit of the ray origin + t * direction (direction unit length), t in [0, max_range_m],
  /// against the obstacles and, if include_ground, the plane z = 0.
  RayHit cast_ray(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W, double max_range_m,
                  bool include_ground = true) const;

  /// Indices of the obstacles whose footprint comes within radius_m (in xy) of center_xy_m,
  /// appended to out (no duplicates, ascending). Does not clear out.
  void obstacles_near(const Eigen::Vector2d& center_xy_m, double radius_m, std::vector<int>* out) const;

 private:
  struct Grid {
    Eigen::Vector2d origin_xy_m = Eigen::Vector2d::Zero();
    double cell_m = 1.0;
    int nx = 0;
    int ny = 0;
    std::vector<int> offsets;  // CSR: items of cell c are items[offsets[c] .. offsets[c+1])
    std::vector<int> items;
    std::vector<double> top_z_m;  // highest obstacle top in each cell
  };

  void build_grid(double cell_m);
  std::vector<Eigen::Vector2d> yaw_cs_;  // (cos, sin) of each obstacle's yaw, for cast_ray
  // Smallest signed distance over the obstacles listed in cells overlapping the square of
  // half-width half_m about p (xy). Returns +inf if none.
  double nearest_in_square(const Eigen::Vector3d& p_W, double half_m, int* best_index) const;

  WorldInfo info_;
  std::vector<Obstacle> obstacles_;
  double max_top_z_m_ = 0.0;
  Grid grid_;
};

}  // namespace tabv::sim
