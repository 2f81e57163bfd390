#pragma once
/// @file
/// The occupancy map: an octomap::OcTree (log-odds per voxel, ray-cast updates) behind a small
/// interface. OctoMap stays out of this header (pimpl), so that users of the map - the planner
/// turning the occupancy message into an ESDF - do not compile it.
#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "tabv/mapping/mapping_params.hpp"
#include "tabv/mapping/occupancy_grid.hpp"

namespace octomap {
class OcTree;
}  // namespace octomap

namespace tabv::mapping {

/// What one insert() did.
struct InsertSummary {
  std::size_t occupied_updates = 0;  ///< voxels updated as hits (those already clamped are skipped)
  std::size_t free_updates = 0;      ///< voxels updated as misses (rays passing; clamped ones skipped)
  double insert_ms = 0.0;
};

/// Log-odds parameters of the map (from MappingParams).
struct OccupancyMapOptions {
  double resolution_m = 0.1;
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  double clamping_min = 0.12;
  double clamping_max = 0.97;
  double occupancy_threshold = 0.5;
  static OccupancyMapOptions from(const MappingParams& p);
};

class OccupancyMap {
 public:
  explicit OccupancyMap(const OccupancyMapOptions& options = {});
  ~OccupancyMap();
  OccupancyMap(OccupancyMap&&) noexcept;
  OccupancyMap& operator=(OccupancyMap&&) noexcept;

  /// One scan from origin_W. Every voxel a ray passes is updated once as a miss (hits win over
  /// misses within one scan, as in OctoMap's insertPointCloud). The voxel of each hit is updated
  /// as a hit; a ray in `free_rays_W` (floor points, rays truncated at the max range) ends with
  /// no hit: its end voxel is not updated. Points must be finite (the filter guarantees it).
  InsertSummary insert(const Eigen::Vector3d& origin_W, const std::vector<Eigen::Vector3f>& hits_W,
                       const std::vector<Eigen::Vector3f>& free_rays_W);

  /// State of the voxel at p_W (occupied above the occupancy threshold).
  CellState state(const Eigen::Vector3d& p_W) const;
  /// Occupancy probability at p_W; NaN if unknown.
  double probability(const Eigen::Vector3d& p_W) const;

  /// Overwrites grid's cells with the map's states over the grid's box (unknown where the map
  /// has nothing). Exact when the grid is aligned to the map's resolution (OccupancyGrid::aligned).
  void rasterise(OccupancyGrid* grid) const;

  /// Volume of the known (free or occupied) space, m^3. Walks every leaf: call it at the publish
  /// rate, not per cloud.
  double known_volume_m3() const;
  std::size_t leaf_count() const;
  /// Centres of the occupied leaves at the finest resolution (pruned leaves are expanded).
  std::vector<Eigen::Vector3d> occupied_voxels() const;
  double resolution_m() const;
  const OccupancyMapOptions& options() const { return options_; }

  /// The octree as OctoMap's binary stream (octomap::OcTree::writeBinaryData: max-likelihood
  /// free/occupied, as octomap_msgs' binary maps).
  std::vector<std::uint8_t> to_binary() const;
  /// The same into *out (its storage reused).
  void write_binary(std::vector<std::uint8_t>* out) const;
  /// Reads such a stream; throws std::runtime_error naming what is wrong if it is not one.
  static OccupancyMap from_binary(const std::uint8_t* data, std::size_t size, const OccupancyMapOptions& options);

  const octomap::OcTree& octree() const;

 private:
  struct Scratch;  // per-scan key sets, reused
  OccupancyMapOptions options_;
  std::unique_ptr<octomap::OcTree> tree_;
  std::unique_ptr<Scratch> scratch_;
};

/// An OccupancyMap's binary stream (to_binary: the occupancy message) used where it is: rasterise()
/// writes the grid that from_binary(...).rasterise() writes, without building the octree (which
/// allocates every node, and frees the previous map's: about 9 ms per map in the planner). The
/// constructor walks the stream once, checks it as from_binary does and notes where each subtree
/// ends, so that rasterise() skips the subtrees outside the grid's box as OctoMap's box iterator
/// does.
class PackedOccupancyMap {
 public:
  /// Copies the stream; throws std::runtime_error with from_binary's message if it is not one.
  PackedOccupancyMap(const std::uint8_t* data, std::size_t size, const OccupancyMapOptions& options);
  ~PackedOccupancyMap();
  PackedOccupancyMap(PackedOccupancyMap&&) noexcept;
  PackedOccupancyMap& operator=(PackedOccupancyMap&&) noexcept;

  /// As OccupancyMap::rasterise on the map the stream holds.
  void rasterise(OccupancyGrid* grid) const;
  std::size_t size_bytes() const { return data_.size(); }

 private:
  /// Per inner node below the root, in stream order: where its subtree ends, and what a leaf at
  /// the tree's full depth makes of its children (OctoMap keeps their largest log-odds there).
  struct Inner {
    std::uint32_t end_offset = 0;  ///< byte after its subtree
    std::uint32_t end_inner = 0;   ///< index of the first inner node after its subtree
    bool any_occupied = false;
    bool any_free = false;
  };
  struct Walk;
  OccupancyMapOptions options_;
  std::unique_ptr<octomap::OcTree> tree_;  ///< empty: the key and coordinate arithmetic
  std::vector<std::uint8_t> data_;
  std::vector<Inner> inner_;
};

}  // namespace tabv::mapping
