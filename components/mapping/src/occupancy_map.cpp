#include "tabv/mapping/occupancy_map.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tabv::mapping {

namespace {
octomap::point3d to_om(const Eigen::Vector3d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}
octomap::point3d to_om(const Eigen::Vector3f& p) { return {p.x(), p.y(), p.z()}; }

std::uint64_t pack(const octomap::OcTreeKey& k) {
  return (static_cast<std::uint64_t>(k[0]) << 32) | (static_cast<std::uint64_t>(k[1]) << 16) | k[2];
}
octomap::OcTreeKey unpack(std::uint64_t p) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(p >> 32), static_cast<octomap::key_type>(p >> 16),
                            static_cast<octomap::key_type>(p));
}

// The voxels of one scan, each once, with what the scan does to it (hit, or passed by a ray):
// open addressing on the packed 48-bit key, one probe per voxel of a ray, a slot holding key,
// generation and kind in one cache line (octomap::KeySet, an unordered_set, allocates a node per
// key: a third of the insertion time; two tables, hits and passed, took four cache misses per ray
// voxel). Cleared in O(1) by a generation counter and reused from scan to scan. The hits and the
// free voxels (passed, not hit) are listed in the order they were first added.
class ScanKeys {
 public:
  void clear() {
    hits_.clear();
    free_.clear();
    if (++generation_ == 0) {  // wrapped: forget every slot
      for (Slot& s : slots_) s.generation = 0;
      generation_ = 1;
    }
  }
  void add_hit(std::uint64_t key) { add(key, kHit); }
  /// A voxel a ray passes: free, unless it is (or was already) a hit.
  void add_passed(std::uint64_t key) { add(key, kFree); }
  const std::vector<std::uint64_t>& hits() const { return hits_; }
  const std::vector<std::uint64_t>& free() const { return free_; }

 private:
  enum Kind : std::uint32_t { kHit, kFree };
  struct Slot {
    std::uint64_t key = 0;
    std::uint32_t generation = 0;
    std::uint32_t kind = kHit;
  };
  void add(std::uint64_t key, Kind kind) {
    if (2 * (hits_.size() + free_.size() + 1) > slots_.size()) grow();
    for (std::size_t i = hash(key) & mask_;; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.generation != generation_) {
        s = {key, generation_, kind};
        (kind == kHit ? hits_ : free_).push_back(key);
        return;
      }
      if (s.key == key) return;  // hits come first: a passed voxel that is a hit stays one
    }
  }
  static std::size_t hash(std::uint64_t k) {
    k ^= k >> 29;
    k *= 0xbf58476d1ce4e5b9ull;
    k ^= k >> 32;
    return static_cast<std::size_t>(k);
  }
  void grow() {
    const std::size_t size = std::max<std::size_t>(1u << 12, 2 * slots_.size());
    slots_.assign(size, Slot{});
    mask_ = size - 1;
    generation_ = 1;
    const std::vector<std::uint64_t> hits = std::move(hits_);
    const std::vector<std::uint64_t> free = std::move(free_);
    hits_.clear();
    free_.clear();
    for (std::uint64_t k : hits) add(k, kHit);
    for (std::uint64_t k : free) add(k, kFree);
  }
  std::vector<Slot> slots_;
  std::vector<std::uint64_t> hits_;
  std::vector<std::uint64_t> free_;
  std::size_t mask_ = 0;
  std::uint32_t generation_ = 1;
};

// OcTree::search(key) (the same steps and result) that starts where the previous key's path and
// this key's part: the voxels of a scan come ray by ray, so consecutive keys share most of their
// 16 levels. Valid while the tree is unchanged: reset() after every update.
class PathSearch {
 public:
  void reset() { valid_ = false; }
  const octomap::OcTreeNode* find(const octomap::OcTree& tree, const octomap::OcTreeKey& key) {
    const int depth_max = static_cast<int>(tree.getTreeDepth());
    int depth = 0;
    if (valid_) {
      const unsigned diff =
          static_cast<unsigned>((key[0] ^ last_key_[0]) | (key[1] ^ last_key_[1]) | (key[2] ^ last_key_[2]));
      if (diff == 0) return last_;
      int level = 0;  // the highest level (bit) at which the keys choose different children
      while ((diff >> (level + 1)) != 0) ++level;
      depth = depth_max - 1 - level;  // the node of that level
      last_key_ = key;
      // The previous search ended on a level the keys share: so does this one, the same way.
      if (end_depth_ < depth) return last_;
    } else {
      if (tree.getRoot() == nullptr) return nullptr;
      path_[0] = tree.getRoot();
      last_key_ = key;
      valid_ = true;
    }
    const octomap::OcTreeNode* node = path_[depth];
    for (int level = depth_max - 1 - depth; level >= 0; --level, ++depth) {
      const unsigned pos = octomap::computeChildIdx(key, level);
      if (!tree.nodeChildExists(node, pos)) {
        end_depth_ = depth;  // as OcTree::search: a leaf (pruned) covers the key, else unknown
        last_ = tree.nodeHasChildren(node) ? nullptr : node;
        return last_;
      }
      node = tree.getNodeChild(node, pos);
      path_[depth + 1] = node;
    }
    end_depth_ = depth;
    last_ = node;
    return last_;
  }

 private:
  bool valid_ = false;
  octomap::OcTreeKey last_key_;
  const octomap::OcTreeNode* last_ = nullptr;
  int end_depth_ = 0;                                  ///< depth at which the previous search ended
  std::array<const octomap::OcTreeNode*, 17> path_{};  ///< its nodes from the root (16 levels)
};

std::unique_ptr<octomap::OcTree> make_tree(const OccupancyMapOptions& o) {
  if (!(o.resolution_m > 0.0)) throw std::invalid_argument("OccupancyMap: resolution_m must be > 0");
  auto tree = std::make_unique<octomap::OcTree>(o.resolution_m);
  tree->setProbHit(o.prob_hit);
  tree->setProbMiss(o.prob_miss);
  tree->setClampingThresMin(o.clamping_min);
  tree->setClampingThresMax(o.clamping_max);
  tree->setOccupancyThres(o.occupancy_threshold);
  return tree;
}
}  // namespace

struct OccupancyMap::Scratch {
  ScanKeys keys;
  PathSearch search;
  octomap::KeyRay ray;
};

OccupancyMapOptions OccupancyMapOptions::from(const MappingParams& p) {
  OccupancyMapOptions o;
  o.resolution_m = p.voxel_size_m;
  o.prob_hit = p.prob_hit;
  o.prob_miss = p.prob_miss;
  o.clamping_min = p.clamping_min;
  o.clamping_max = p.clamping_max;
  o.occupancy_threshold = p.occupancy_threshold;
  return o;
}

OccupancyMap::OccupancyMap(const OccupancyMapOptions& options)
    : options_(options), tree_(make_tree(options)), scratch_(std::make_unique<Scratch>()) {}
OccupancyMap::~OccupancyMap() = default;
OccupancyMap::OccupancyMap(OccupancyMap&&) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&&) noexcept = default;

InsertSummary OccupancyMap::insert(const Eigen::Vector3d& origin_W, const std::vector<Eigen::Vector3f>& hits_W,
                                   const std::vector<Eigen::Vector3f>& free_rays_W) {
  const auto t0 = std::chrono::steady_clock::now();
  // Keys are collected first so that each voxel is updated once per scan, and a voxel both hit
  // and passed is a hit (a ray grazing an obstacle's surface voxel must not erase it).
  ScanKeys& keys = scratch_->keys;
  keys.clear();
  octomap::KeyRay& ray = scratch_->ray;
  const octomap::point3d origin = to_om(origin_W);
  for (const Eigen::Vector3f& p : hits_W) {
    octomap::OcTreeKey key;
    if (tree_->coordToKeyChecked(to_om(p), key)) keys.add_hit(pack(key));
  }
  const auto add_ray = [&](const Eigen::Vector3f& p) {
    if (!tree_->computeRayKeys(origin, to_om(p), ray)) return;
    for (const octomap::OcTreeKey& key : ray) keys.add_passed(pack(key));
  };
  for (const Eigen::Vector3f& p : hits_W) add_ray(p);
  for (const Eigen::Vector3f& p : free_rays_W) add_ray(p);
  InsertSummary s;
  // A voxel already at its clamping bound would not change: a read-only search skips the update
  // (which would also walk back up the tree and re-prune). A driving vehicle sees mostly the
  // same free space again, so this is most of the rays.
  const float min_log = tree_->getClampingThresMinLog();
  const float max_log = tree_->getClampingThresMaxLog();
  PathSearch& search = scratch_->search;
  search.reset();
  for (std::uint64_t k : keys.free()) {
    const octomap::OcTreeKey key = unpack(k);
    const octomap::OcTreeNode* node = search.find(*tree_, key);
    if (node != nullptr && node->getLogOdds() <= min_log) continue;
    tree_->updateNode(key, false, false);
    search.reset();
    ++s.free_updates;
  }
  for (std::uint64_t k : keys.hits()) {
    const octomap::OcTreeKey key = unpack(k);
    const octomap::OcTreeNode* node = search.find(*tree_, key);
    if (node != nullptr && node->getLogOdds() >= max_log) continue;
    tree_->updateNode(key, true, false);
    search.reset();
    ++s.occupied_updates;
  }
  s.insert_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

CellState OccupancyMap::state(const Eigen::Vector3d& p_W) const {
  const octomap::OcTreeNode* node = tree_->search(to_om(p_W));
  if (node == nullptr) return CellState::kUnknown;
  return tree_->isNodeOccupied(node) ? CellState::kOccupied : CellState::kFree;
}

double OccupancyMap::probability(const Eigen::Vector3d& p_W) const {
  const octomap::OcTreeNode* node = tree_->search(to_om(p_W));
  return node == nullptr ? std::numeric_limits<double>::quiet_NaN() : node->getOccupancy();
}

void OccupancyMap::rasterise(OccupancyGrid* grid) const {
  std::fill(grid->cells().begin(), grid->cells().end(), CellState::kUnknown);
  if (tree_->getRoot() == nullptr) return;
  const double h = grid->resolution_m();
  const Eigen::Vector3d lo = grid->min_W();
  const Eigen::Vector3i n = grid->size();
  // Slightly inside the box, so that the bounding keys are those of the box's own voxels.
  const double eps = 1e-4 * h;
  const octomap::point3d bmin = to_om(Eigen::Vector3d(lo.array() + eps));
  const octomap::point3d bmax = to_om(Eigen::Vector3d(grid->max_W().array() - eps));
  for (auto it = tree_->begin_leafs_bbx(bmin, bmax), end = tree_->end_leafs_bbx(); it != end; ++it) {
    const CellState st = tree_->isNodeOccupied(*it) ? CellState::kOccupied : CellState::kFree;
    const double half = 0.5 * it.getSize();
    const octomap::point3d c = it.getCoordinate();
    int r0[3], r1[3];
    bool empty = false;
    for (int a = 0; a < 3; ++a) {
      // Grid voxels whose centre lies in [c - half, c + half).
      r0[a] = std::max(0, static_cast<int>(std::ceil((c(a) - half - lo[a]) / h - 0.5 - 1e-6)));
      r1[a] = std::min(n[a] - 1, static_cast<int>(std::ceil((c(a) + half - lo[a]) / h - 0.5 - 1e-6)) - 1);
      empty = empty || r0[a] > r1[a];
    }
    if (empty) continue;
    for (int k = r0[2]; k <= r1[2]; ++k) {
      for (int j = r0[1]; j <= r1[1]; ++j) {
        for (int i = r0[0]; i <= r1[0]; ++i) grid->set(i, j, k, st);
      }
    }
  }
}

double OccupancyMap::known_volume_m3() const {
  double v = 0.0;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    const double s = it.getSize();
    v += s * s * s;
  }
  return v;
}

std::size_t OccupancyMap::leaf_count() const { return tree_->getRoot() == nullptr ? 0 : tree_->getNumLeafNodes(); }

std::vector<Eigen::Vector3d> OccupancyMap::occupied_voxels() const {
  std::vector<Eigen::Vector3d> out;
  const double h = tree_->getResolution();
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    const octomap::point3d c = it.getCoordinate();
    const int m = std::max(1, static_cast<int>(std::lround(size / h)));
    for (int k = 0; k < m; ++k) {
      for (int j = 0; j < m; ++j) {
        for (int i = 0; i < m; ++i) {
          out.emplace_back(c.x() - 0.5 * size + (i + 0.5) * h, c.y() - 0.5 * size + (j + 0.5) * h,
                           c.z() - 0.5 * size + (k + 0.5) * h);
        }
      }
    }
  }
  return out;
}

double OccupancyMap::resolution_m() const { return tree_->getResolution(); }

std::vector<std::uint8_t> OccupancyMap::to_binary() const {
  std::stringstream ss(std::ios::out | std::ios::in | std::ios::binary);
  tree_->writeBinaryData(ss);
  const std::string s = ss.str();
  return std::vector<std::uint8_t>(s.begin(), s.end());
}

OccupancyMap OccupancyMap::from_binary(const std::uint8_t* data, std::size_t size, const OccupancyMapOptions& options) {
  OccupancyMap map(options);
  if (size == 0) return map;  // an empty tree writes nothing
  if (data == nullptr)
    throw std::runtime_error("OccupancyMap::from_binary: null data with size " + std::to_string(size));
  std::stringstream ss(std::string(reinterpret_cast<const char*>(data), size), std::ios::in | std::ios::binary);
  map.tree_->readBinaryData(ss);
  if (ss.fail()) {
    throw std::runtime_error("OccupancyMap::from_binary: " + std::to_string(size) +
                             " bytes are not an OctoMap binary stream at resolution " +
                             std::to_string(options.resolution_m) + " m (stream ended early)");
  }
  if (ss.peek() != std::char_traits<char>::eof()) {
    throw std::runtime_error("OccupancyMap::from_binary: trailing bytes after the octree (" + std::to_string(size) +
                             " bytes; wrong resolution or not an OctoMap binary stream)");
  }
  return map;
}

const octomap::OcTree& OccupancyMap::octree() const { return *tree_; }

}  // namespace tabv::mapping
