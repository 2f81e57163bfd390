#include "tabv/mapping/occupancy_map.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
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

// The voxels of one scan, each once, with what the scan does to it (hit, or passed by a ray),
// cleared in O(1) and reused from scan to scan (octomap::KeySet, an unordered_set, allocates a
// node per key: a third of the insertion time). Voxels are kept in bricks of 4 x 4 x 4, a brick
// one cache line of 64 one-byte kinds; bricks are found by open addressing on their packed key
// (generation-tagged slots). The voxels of a ray come in a row, so most of them fall in the brick
// of the voxel before: no lookup, and the byte is in cache (a table of single voxels took a cache
// miss per ray voxel). The hits and the free voxels (passed, not hit) are listed in the order they
// were first added.
class ScanKeys {
 public:
  void clear() {
    hits_.clear();
    free_.clear();
    used_ = 0;
    last_brick_ = kNone;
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
  enum Kind : std::uint8_t { kAbsent = 0, kHit = 1, kFree = 2 };
  struct Brick {
    std::uint8_t kind[64];
  };
  struct Slot {
    std::uint64_t brick_key = 0;
    std::uint32_t generation = 0;
    std::uint32_t brick = 0;  ///< index into bricks_
  };
  static constexpr std::uint64_t kNone = ~std::uint64_t{0};
  // pack(key) holds the three 16-bit coordinates at bits 32, 16 and 0.
  static std::uint64_t brick_key(std::uint64_t k) { return (k >> 2) & 0x3fff3fff3fffull; }
  static unsigned cell(std::uint64_t k) {
    return static_cast<unsigned>((k & 3u) | ((k >> 14) & 0xcu) | ((k >> 28) & 0x30u));
  }
  void add(std::uint64_t key, Kind kind) {
    const std::uint64_t bk = brick_key(key);
    if (bk != last_brick_) {
      last_index_ = find_or_add(bk);
      last_brick_ = bk;
    }
    std::uint8_t& k = bricks_[last_index_].kind[cell(key)];
    if (k != kAbsent) return;  // hits come first: a passed voxel that is a hit stays one
    k = kind;
    (kind == kHit ? hits_ : free_).push_back(key);
  }
  std::uint32_t find_or_add(std::uint64_t bk) {
    if (2 * (used_ + 1) > slots_.size()) grow();
    for (std::size_t i = hash(bk) & mask_;; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.generation == generation_) {
        if (s.brick_key == bk) return s.brick;
        continue;
      }
      if (used_ == bricks_.size()) {
        bricks_.emplace_back();
        brick_keys_.emplace_back();
      }
      std::memset(bricks_[used_].kind, 0, sizeof(Brick::kind));
      brick_keys_[used_] = bk;
      s = {bk, generation_, static_cast<std::uint32_t>(used_)};
      return static_cast<std::uint32_t>(used_++);
    }
  }
  static std::size_t hash(std::uint64_t k) {
    k ^= k >> 29;
    k *= 0xbf58476d1ce4e5b9ull;
    k ^= k >> 32;
    return static_cast<std::size_t>(k);
  }
  void grow() {  // the bricks stay; only the slots are rebuilt
    const std::size_t size = std::max<std::size_t>(1u << 12, 2 * slots_.size());
    slots_.assign(size, Slot{});
    mask_ = size - 1;
    generation_ = 1;
    for (std::size_t b = 0; b < used_; ++b) {
      std::size_t i = hash(brick_keys_[b]) & mask_;
      while (slots_[i].generation == generation_) i = (i + 1) & mask_;
      slots_[i] = {brick_keys_[b], generation_, static_cast<std::uint32_t>(b)};
    }
  }
  std::vector<Slot> slots_;
  std::vector<Brick> bricks_;  ///< the first used_ are this scan's
  std::vector<std::uint64_t> brick_keys_;
  std::size_t used_ = 0;
  std::size_t mask_ = 0;
  std::uint32_t generation_ = 1;
  std::uint64_t last_brick_ = kNone;  ///< the brick of the last voxel added, and its index
  std::uint32_t last_index_ = 0;
  std::vector<std::uint64_t> hits_;
  std::vector<std::uint64_t> free_;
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

// The box rasterise() asks OctoMap for: slightly inside the grid's, so that the bounding keys are
// those of the box's own voxels.
void rasterise_box(const OccupancyGrid& grid, octomap::point3d* bmin, octomap::point3d* bmax) {
  const double eps = 1e-4 * grid.resolution_m();
  *bmin = to_om(Eigen::Vector3d(grid.min_W().array() + eps));
  *bmax = to_om(Eigen::Vector3d(grid.max_W().array() - eps));
}

// Sets the grid voxels whose centre lies in the leaf's cube [c - half, c + half) to st.
void fill_leaf(const octomap::point3d& c, double half, CellState st, OccupancyGrid* grid) {
  const double h = grid->resolution_m();
  const Eigen::Vector3d& lo = grid->min_W();
  const Eigen::Vector3i n = grid->size();
  int r0[3], r1[3];
  for (int a = 0; a < 3; ++a) {
    r0[a] = std::max(0, static_cast<int>(std::ceil((c(a) - half - lo[a]) / h - 0.5 - 1e-6)));
    r1[a] = std::min(n[a] - 1, static_cast<int>(std::ceil((c(a) + half - lo[a]) / h - 0.5 - 1e-6)) - 1);
    if (r0[a] > r1[a]) return;
  }
  for (int k = r0[2]; k <= r1[2]; ++k) {
    for (int j = r0[1]; j <= r1[1]; ++j) {
      for (int i = r0[0]; i <= r1[0]; ++i) grid->set(i, j, k, st);
    }
  }
}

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
  octomap::point3d bmin, bmax;
  rasterise_box(*grid, &bmin, &bmax);
  // A box beyond the octree's keys (about 3.3 km at 0.1 m): OctoMap's box iterator then has no tree
  // and crashed on the first leaf; the map has nothing there.
  octomap::OcTreeKey kmin, kmax;
  if (!tree_->coordToKeyChecked(bmin, kmin) || !tree_->coordToKeyChecked(bmax, kmax)) return;
  for (auto it = tree_->begin_leafs_bbx(bmin, bmax), end = tree_->end_leafs_bbx(); it != end; ++it) {
    fill_leaf(it.getCoordinate(), 0.5 * it.getSize(),
              tree_->isNodeOccupied(*it) ? CellState::kOccupied : CellState::kFree, grid);
  }
}

namespace {
// The sum over the leaves below `node` in the order of OctoMap's leaf iterator (children 0..7,
// depth first; a node at the tree's depth is a leaf), so that the sum is the same to the bit. A
// recursion over the nodes instead of the iterator's stack: about 4 times faster.
void add_leaf_volumes(const octomap::OcTree& tree, const octomap::OcTreeNode* node, unsigned depth, double* v) {
  if (depth == tree.getTreeDepth() || !tree.nodeHasChildren(node)) {
    const double s = tree.getNodeSize(depth);
    *v += s * s * s;
    return;
  }
  for (unsigned i = 0; i < 8; ++i) {
    if (tree.nodeChildExists(node, i)) add_leaf_volumes(tree, tree.getNodeChild(node, i), depth + 1, v);
  }
}

// OccupancyOcTreeBase::writeBinaryNode's bytes (see PackedOccupancyMap below for the format),
// straight into a byte vector: it wrote each byte through std::ostream::write.
void write_binary_node(const octomap::OcTree& tree, const octomap::OcTreeNode* node, std::vector<std::uint8_t>* out) {
  unsigned bits = 0;
  bool inner[8] = {};
  for (unsigned i = 0; i < 8; ++i) {
    if (!tree.nodeChildExists(node, i)) continue;
    const octomap::OcTreeNode* child = tree.getNodeChild(node, i);
    inner[i] = tree.nodeHasChildren(child);
    const unsigned code = inner[i] ? 3u : tree.isNodeOccupied(child) ? 2u : 1u;
    bits |= code << (2 * i);
  }
  out->push_back(static_cast<std::uint8_t>(bits & 0xffu));
  out->push_back(static_cast<std::uint8_t>(bits >> 8));
  for (unsigned i = 0; i < 8; ++i) {
    if (inner[i]) write_binary_node(tree, tree.getNodeChild(node, i), out);
  }
}
}  // namespace

double OccupancyMap::known_volume_m3() const {
  double v = 0.0;
  if (tree_->getRoot() != nullptr) add_leaf_volumes(*tree_, tree_->getRoot(), 0, &v);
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
  std::vector<std::uint8_t> out;
  write_binary(&out);
  return out;
}

void OccupancyMap::write_binary(std::vector<std::uint8_t>* out) const {
  out->clear();
  if (tree_->getRoot() != nullptr) write_binary_node(*tree_, tree_->getRoot(), out);
}

// ---- PackedOccupancyMap -------------------------------------------------------------------------
//
// The stream (OctoMap's binary format, as OccupancyOcTreeBase::writeBinaryData writes it): a node
// is two bytes, two bits per child 0..7 (children 0-3 in the first byte, 4-7 in the second, child
// i at bits 2i and 2i + 1): 00 none, 01 (bit 2i set) a free leaf, 10 an occupied leaf, 11 a node
// with children, whose own node follows, depth first, children in order. Read back by OctoMap, a
// leaf holds the clamping bound of its kind, a node with children the largest log-odds below it
// (the root: the upper clamping bound), a node "with children" that has none the lowest float.

namespace {
[[noreturn]] void throw_not_a_stream(std::size_t size, double resolution_m, const char* why) {
  throw std::runtime_error("OccupancyMap::from_binary: " + std::to_string(size) +
                           " bytes are not an OctoMap binary stream at resolution " + std::to_string(resolution_m) +
                           " m (" + why + ")");
}
unsigned child_code(const std::uint8_t* node, unsigned i) { return (node[i / 4] >> (2 * (i % 4))) & 3u; }
constexpr unsigned kFreeLeaf = 1, kOccupiedLeaf = 2, kInner = 3;
}  // namespace

PackedOccupancyMap::PackedOccupancyMap(const std::uint8_t* data, std::size_t size, const OccupancyMapOptions& options)
    : options_(options), tree_(make_tree(options)) {
  if (size == 0) return;  // an empty tree writes nothing
  if (data == nullptr)
    throw std::runtime_error("OccupancyMap::from_binary: null data with size " + std::to_string(size));
  if (size > std::numeric_limits<std::uint32_t>::max()) throw_not_a_stream(size, options.resolution_m, "too large");
  data_.assign(data, data + size);
  // Depth first with an explicit stack (a stream may nest deeper than the tree). A frame is a node
  // whose children are being read: its inner children still to come, and its inner_ entry.
  struct Frame {
    int pending;
    std::size_t inner;
    bool any_occupied, any_free;
  };
  std::vector<Frame> stack;
  std::size_t pos = 0;
  const auto read_node = [&](std::size_t inner_index) {
    if (pos + 2 > size) throw_not_a_stream(size, options.resolution_m, "stream ended early");
    const std::uint8_t* node = data_.data() + pos;
    pos += 2;
    Frame f{0, inner_index, false, false};
    for (unsigned i = 0; i < 8; ++i) {
      const unsigned code = child_code(node, i);
      f.pending += code == kInner;
      f.any_occupied = f.any_occupied || code == kOccupiedLeaf;
      f.any_free = f.any_free || code == kFreeLeaf;
    }
    stack.push_back(f);
  };
  read_node(std::numeric_limits<std::size_t>::max());  // the root
  while (!stack.empty()) {
    Frame& top = stack.back();
    if (top.pending > 0) {
      --top.pending;
      inner_.emplace_back();
      read_node(inner_.size() - 1);
      continue;
    }
    const Frame done = top;
    stack.pop_back();
    if (done.inner == std::numeric_limits<std::size_t>::max()) break;  // the root's subtree
    Inner& in = inner_[done.inner];
    in.end_offset = static_cast<std::uint32_t>(pos);
    in.end_inner = static_cast<std::uint32_t>(inner_.size());
    in.any_occupied = done.any_occupied;
    in.any_free = done.any_free;
    Frame& parent = stack.back();
    parent.any_occupied = parent.any_occupied || done.any_occupied;
    parent.any_free = parent.any_free || done.any_free;
  }
  if (pos != size) {
    throw std::runtime_error("OccupancyMap::from_binary: trailing bytes after the octree (" + std::to_string(size) +
                             " bytes; wrong resolution or not an OctoMap binary stream)");
  }
}

PackedOccupancyMap::~PackedOccupancyMap() = default;
PackedOccupancyMap::PackedOccupancyMap(PackedOccupancyMap&&) noexcept = default;
PackedOccupancyMap& PackedOccupancyMap::operator=(PackedOccupancyMap&&) noexcept = default;

// The leaves OctoMap's leaf_bbx_iterator visits on the tree from_binary builds: the root as it is,
// then every child whose cube overlaps the key box, down to the tree's depth (a node there is a
// leaf whatever it holds).
struct PackedOccupancyMap::Walk {
  const PackedOccupancyMap& map;
  const octomap::OcTree& tree;
  octomap::OcTreeKey min_key, max_key;
  OccupancyGrid* grid;
  CellState free_state, occupied_state, empty_state;
  std::size_t pos = 0;    // the next node's bytes
  std::size_t inner = 0;  // the next node's inner_ entry

  // OcTreeBaseImpl::tree_max_val (protected there): the root's key, 2^15 for 16 levels.
  unsigned max_key_val() const { return 1u << (tree.getTreeDepth() - 1); }
  void leaf(const octomap::OcTreeKey& key, unsigned depth, CellState st) const {
    fill_leaf(tree.keyToCoord(key, depth), 0.5 * tree.getNodeSize(depth), st, grid);
  }
  // The children of the node at `key`, `depth`, whose bytes are at pos.
  void children(const octomap::OcTreeKey& key, unsigned depth) {
    const std::uint8_t* node = map.data_.data() + pos;
    pos += 2;
    const unsigned child_depth = depth + 1;
    const auto offset = static_cast<octomap::key_type>(max_key_val() >> child_depth);
    for (unsigned i = 0; i < 8; ++i) {
      const unsigned code = child_code(node, i);
      if (code == 0) continue;
      octomap::OcTreeKey child;
      octomap::computeChildKey(i, offset, key, child);
      bool overlaps = true;
      for (int a = 0; a < 3; ++a) {
        overlaps = overlaps && min_key[a] <= child[a] + offset && max_key[a] >= child[a] - offset;
      }
      if (code != kInner) {
        if (overlaps) leaf(child, child_depth, code == kOccupiedLeaf ? occupied_state : free_state);
        continue;
      }
      const Inner& in = map.inner_[inner];
      if (!overlaps || child_depth == tree.getTreeDepth()) {
        if (overlaps) {
          leaf(child, child_depth, in.any_occupied ? occupied_state : in.any_free ? free_state : empty_state);
        }
        pos = in.end_offset;  // its subtree
        inner = in.end_inner;
        continue;
      }
      ++inner;
      const std::uint8_t* own = map.data_.data() + pos;
      if (own[0] == 0 && own[1] == 0) {  // "with children", but none: a leaf of the lowest float
        leaf(child, child_depth, empty_state);
        pos += 2;
        continue;
      }
      children(child, child_depth);
    }
  }
};

void PackedOccupancyMap::rasterise(OccupancyGrid* grid) const {
  std::fill(grid->cells().begin(), grid->cells().end(), CellState::kUnknown);
  if (data_.empty()) return;
  octomap::point3d bmin, bmax;
  rasterise_box(*grid, &bmin, &bmax);
  Walk walk{*this, *tree_, {}, {}, grid, CellState::kFree, CellState::kFree, CellState::kFree};
  if (!tree_->coordToKeyChecked(bmin, walk.min_key) || !tree_->coordToKeyChecked(bmax, walk.max_key)) return;
  const auto state = [this](float log_odds) {
    return log_odds >= tree_->getOccupancyThresLog() ? CellState::kOccupied : CellState::kFree;
  };
  walk.free_state = state(tree_->getClampingThresMinLog());
  walk.occupied_state = state(tree_->getClampingThresMaxLog());
  walk.empty_state = state(-std::numeric_limits<float>::max());
  const auto r = static_cast<octomap::key_type>(walk.max_key_val());
  const octomap::OcTreeKey root(r, r, r);
  if (data_[0] == 0 && data_[1] == 0) {  // a root without children: a leaf at the upper bound
    walk.leaf(root, 0, walk.occupied_state);
    return;
  }
  walk.children(root, 0);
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
