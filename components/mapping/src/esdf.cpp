// Signed Euclidean distance transform: Felzenszwalb & Huttenlocher, "Distance Transforms of
// Sampled Functions", Theory of Computing 8 (2012) - the separable exact squared EDT, one 1-D
// lower envelope of parabolas per axis. See esdf.hpp for the conventions.
#include "tabv/mapping/esdf.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tabv/sim/world.hpp"

namespace tabv::mapping {

const char* to_string(UnknownPolicy policy) {
  switch (policy) {
    case UnknownPolicy::kFree:
      return "free";
    case UnknownPolicy::kOccupied:
      return "occupied";
  }
  return "?";
}

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// In place, f read and written with `stride`: f[q] <- min(cap, min_{j : f[j] < cap} f[j] + (q - j)^2).
// Values >= cap are no parabola (they cannot give anything below cap). The values are whole squared
// voxel distances, so the envelope is computed in exact integer arithmetic and without divisions:
// the left end of parabola k is the fraction zn[k] / zd[k] (zd > 0), compared by cross-multiplying.
// v, h, zn, zd: scratch of n + 1. The hull pass reads f before the output pass writes it, so in
// place is safe.
void edt_1d(float* f, std::ptrdiff_t stride, int n, float cap, int* v, std::int64_t* h, std::int64_t* zn,
            std::int64_t* zd) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const float fq = f[q * stride];
    if (fq >= cap) continue;
    const std::int64_t hq = static_cast<std::int64_t>(fq) + static_cast<std::int64_t>(q) * q;
    // Intersection with parabola k at s = (hq - h[k]) / (2 (q - v[k])); pop while s <= z[k].
    std::int64_t sn = 0, sd = 1;
    while (k >= 0) {
      sn = hq - h[k];
      sd = 2 * static_cast<std::int64_t>(q - v[k]);
      if (k > 0 && sn * zd[k] <= zn[k] * sd) {
        --k;
      } else {
        break;
      }
    }
    ++k;
    v[k] = q;
    h[k] = hq;
    if (k == 0) {
      zn[k] = -1;  // -infinity: parabola 0 covers the start (only z[j + 1] is ever compared)
      zd[k] = 0;
    } else {
      zn[k] = sn;
      zd[k] = sd;
    }
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) f[q * stride] = cap;
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (j < k && zn[j + 1] < static_cast<std::int64_t>(q) * zd[j + 1]) ++j;
    const std::int64_t vj = v[j];
    const std::int64_t dq = q - vj;
    f[q * stride] = std::min(cap, static_cast<float>(h[j] - vj * vj + dq * dq));
  }
}

}  // namespace

Esdf::Esdf(const EsdfOptions& options) : options_(options) {
  if (options.threads < 1 || options.threads > 64) {
    throw std::invalid_argument("EsdfOptions: threads must be in [1, 64] (got " + std::to_string(options.threads) +
                                ")");
  }
  if (!(options.max_distance_m > 0.0) || !std::isfinite(options.max_distance_m)) {
    throw std::invalid_argument("EsdfOptions: max_distance_m must be > 0 and finite (got " +
                                std::to_string(options.max_distance_m) + ")");
  }
}

EsdfBuildSummary Esdf::build(const OccupancyGrid& grid) {
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::Vector3i n = grid.size();
  if ((n.array() < 2).any()) {
    throw std::invalid_argument("Esdf::build: the grid needs at least 2 voxels per axis (got " + std::to_string(n.x()) +
                                " x " + std::to_string(n.y()) + " x " + std::to_string(n.z()) + ")");
  }
  min_W_ = grid.min_W();
  size_ = n;
  resolution_m_ = grid.resolution_m();
  const std::size_t count = grid.cell_count();
  const std::size_t plane = static_cast<std::size_t>(n.x()) * static_cast<std::size_t>(n.y());
  dist_.resize(count);
  const bool unknown_is_obstacle = options_.unknown_policy == UnknownPolicy::kOccupied;
  // One byte per voxel: 1 where the policy makes it an obstacle.
  obstacle_.resize(count);
  std::size_t obstacles = 0;
  {
    const CellState* s = grid.cells().data();
    for (std::size_t i = 0; i < count; ++i) {
      const bool o = s[i] == CellState::kOccupied || (unknown_is_obstacle && s[i] == CellState::kUnknown);
      obstacle_[i] = o ? 1 : 0;
      obstacles += o ? 1 : 0;
    }
  }
  states_ = grid.cells();
  const std::uint8_t* ob = obstacle_.data();
  const double h = resolution_m_;
  // Truncation (voxels). Below it every value is a whole squared voxel distance (the envelope's
  // integer arithmetic relies on that); at and above it the value is cap.
  const float cap_lin = static_cast<float>(options_.max_distance_m / h);
  const float cap = cap_lin * cap_lin;
  constexpr float kFar = 1.0e7f;  // "no voxel of the other set in this column yet", > any cap_lin
  // One field for both sets: for every voxel the squared distance to the nearest voxel of the
  // other set (obstacle voxels: their depth; the others: their distance to the obstacles).
  float* sq = dist_.data();

  // 1. z: exact 1-D distance by a forward and a backward sweep over whole xy planes (streaming).
  plane_buffer_.resize(plane);
  float* lin_above = plane_buffer_.data();
  for (std::size_t c = 0; c < plane; ++c) sq[c] = kFar;
  for (int k = 1; k < n.z(); ++k) {
    const std::size_t base = static_cast<std::size_t>(k) * plane;
    for (std::size_t c = 0; c < plane; ++c) {
      const std::size_t i = base + c;
      sq[i] = ob[i] != ob[i - plane] ? 1.0f : sq[i - plane] + 1.0f;
    }
  }
  // Backward sweep, squaring (and truncating) each plane once it is final.
  for (int k = n.z() - 1; k >= 0; --k) {
    const std::size_t base = static_cast<std::size_t>(k) * plane;
    for (std::size_t c = 0; c < plane; ++c) {
      const std::size_t i = base + c;
      float x = sq[i];
      if (k + 1 < n.z()) x = std::min(x, ob[i] != ob[i + plane] ? 1.0f : lin_above[c] + 1.0f);
      lin_above[c] = x;
      sq[i] = x >= cap_lin ? cap : x * x;
    }
  }

  // 2. y (stride nx), 3. x (contiguous), plane by plane (planes are independent: split over
  // threads, each with its own line scratch). Each line is cut into runs of one set; a run is
  // transformed with the voxels of the other set at its two ends as zeros: a zero there bounds
  // every value inside the run better than anything beyond it, so the runs are independent and
  // both fields come out of one pass over every voxel.
  const int threads = std::max(1, std::min(options_.threads, n.z()));
  const std::size_t line = static_cast<std::size_t>(n.maxCoeff() + 2);
  const auto T = static_cast<std::size_t>(threads);
  line_v_.resize(line * T);
  line_h_.resize(line * T);
  line_zn_.resize(line * T);
  line_zd_.resize(line * T);
  line_o_.resize(line * T);
  const auto planes = [&](int t, int k0, int k1) {
    const std::size_t off = line * static_cast<std::size_t>(t);
    int* v = line_v_.data() + off;
    std::int64_t* hh = line_h_.data() + off;
    std::int64_t* zn = line_zn_.data() + off;
    std::int64_t* zd = line_zd_.data() + off;
    std::uint8_t* o = line_o_.data() + off;
    // One line of length len, element e at base + e * stride. In place: the two end voxels of
    // the other kind are set to 0 for the run's transform and restored afterwards.
    const auto transform = [&](std::size_t base, std::ptrdiff_t stride, int len) {
      float* data = sq + base;
      const std::uint8_t* obl = ob + base;
      for (int e = 0; e < len; ++e) o[e] = obl[e * stride];
      int a = 0;
      while (a < len) {
        int b = a;
        while (b + 1 < len && o[b + 1] == o[a]) ++b;
        const int s0 = a > 0 ? a - 1 : a;
        const int s1 = b + 1 < len ? b + 1 : b;
        const float keep0 = data[s0 * stride], keep1 = data[s1 * stride];
        if (s0 < a) data[s0 * stride] = 0.0f;
        if (s1 > b) data[s1 * stride] = 0.0f;
        edt_1d(data + s0 * stride, stride, s1 - s0 + 1, cap, v, hh, zn, zd);
        if (s0 < a) data[s0 * stride] = keep0;
        if (s1 > b) data[s1 * stride] = keep1;
        a = b + 1;
      }
    };
    const auto nx = static_cast<std::ptrdiff_t>(n.x());
    for (int k = k0; k < k1; ++k) {
      const std::size_t pbase = static_cast<std::size_t>(k) * plane;
      for (int i = 0; i < n.x(); ++i) transform(pbase + static_cast<std::size_t>(i), nx, n.y());
      for (int j = 0; j < n.y(); ++j) transform(pbase + static_cast<std::size_t>(j) * n.x(), 1, n.x());
    }
  };
  if (threads == 1) {
    planes(0, 0, n.z());
  } else {
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) {
      pool.emplace_back(planes, t, n.z() * t / threads, n.z() * (t + 1) / threads);
    }
    planes(0, 0, n.z() / threads);
    for (std::thread& th : pool) th.join();
  }

  // 4. Signed metres in place, zero level on the faces between obstacle and non-obstacle voxels.
  const float hf = static_cast<float>(h);
  const float half = 0.5f * hf;
  const auto to_signed = [ob, hf, half](const float* in, std::size_t first, std::size_t n_values, float* out) {
    for (std::size_t i = 0; i < n_values; ++i) {
      const float d = std::sqrt(in[i]) * hf - half;
      out[i] = ob[first + i] != 0 ? -d : d;
    }
  };
  if (options_.smooth) {
    smooth_field(to_signed);  // converts each line on its first (x) pass
  } else {
    to_signed(sq, 0, count, dist_.data());
  }

  EsdfBuildSummary summary;
  summary.voxels = count;
  summary.obstacle_voxels = obstacles;
  summary.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

// [1 2 1] / 4 along x, y and z (borders replicated), in place with a row / plane of the
// unfiltered values kept aside. The x pass first turns each line into signed metres
// (to_signed(in, first index, count, out)), which saves a pass over the volume.
template <class ToSigned>
void Esdf::smooth_field(const ToSigned& to_signed) {
  const auto nx = static_cast<std::size_t>(size_.x());
  const auto ny = static_cast<std::size_t>(size_.y());
  const auto nz = static_cast<std::size_t>(size_.z());
  const std::size_t plane = nx * ny;
  float* a = dist_.data();
  plane_buffer_.resize(std::max(plane, 2 * nx));
  float* keep = plane_buffer_.data();
  // x: one line at a time.
  for (std::size_t l = 0; l < ny * nz; ++l) {
    float* d = a + l * nx;
    to_signed(d, l * nx, nx, keep);
    d[0] = 0.25f * (3.0f * keep[0] + keep[1]);
    for (std::size_t i = 1; i + 1 < nx; ++i) d[i] = 0.25f * (keep[i - 1] + 2.0f * keep[i] + keep[i + 1]);
    d[nx - 1] = 0.25f * (keep[nx - 2] + 3.0f * keep[nx - 1]);
  }
  // y: per plane, the previous row's unfiltered values in `keep`, the current one in keep + nx.
  for (std::size_t k = 0; k < nz; ++k) {
    float* p = a + k * plane;
    float* prev = keep;
    float* cur = keep + nx;
    std::copy(p, p + nx, prev);  // row -1 replicates row 0
    for (std::size_t j = 0; j < ny; ++j) {
      float* row = p + j * nx;
      const float* next = j + 1 < ny ? row + nx : row;
      std::copy(row, row + nx, cur);
      const float* nxt = j + 1 < ny ? next : cur;
      for (std::size_t i = 0; i < nx; ++i) row[i] = 0.25f * (prev[i] + 2.0f * cur[i] + nxt[i]);
      std::swap(prev, cur);
    }
  }
  // z: the previous plane's unfiltered values in `keep`.
  std::copy(a, a + plane, keep);
  for (std::size_t k = 0; k < nz; ++k) {
    float* p = a + k * plane;
    const float* next = k + 1 < nz ? p + plane : p;
    for (std::size_t c = 0; c < plane; ++c) {
      const float cur = p[c];
      const float nxt = k + 1 < nz ? next[c] : cur;
      p[c] = 0.25f * (keep[c] + 2.0f * cur + nxt);
      keep[c] = cur;
    }
  }
}

Esdf Esdf::from_world(const sim::World& world, const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W,
                      double resolution_m, const EsdfOptions& options) {
  OccupancyGrid grid = OccupancyGrid::aligned(min_W, max_W, resolution_m, CellState::kFree);
  rasterise_world(world, &grid);
  EsdfOptions exact = options;
  exact.smooth = false;
  Esdf esdf(exact);
  esdf.build(grid);  // states, geometry, buffers; the values are replaced below
  // The world is known exactly: every voxel centre gets the analytic signed distance, so that
  // the ground-truth field has no voxel staircase (its gradient follows the true surfaces).
  const auto cap = static_cast<float>(options.max_distance_m);
  for (int k = 0; k < esdf.size_.z(); ++k) {
    for (int j = 0; j < esdf.size_.y(); ++j) {
      for (int i = 0; i < esdf.size_.x(); ++i) {
        const double d = world.signed_distance(grid.center_W(i, j, k));
        esdf.dist_[esdf.index(i, j, k)] = std::clamp(static_cast<float>(d), -cap, cap);
      }
    }
  }
  esdf.options_ = options;
  return esdf;
}

double Esdf::distance(const Eigen::Vector3d& p_W) const { return distance_and_gradient(p_W, nullptr); }

double Esdf::distance_and_gradient(const Eigen::Vector3d& p_W, Eigen::Vector3d* grad_W) const {
  if (!p_W.allFinite() || dist_.empty()) {
    if (grad_W != nullptr) grad_W->setConstant(std::numeric_limits<double>::quiet_NaN());
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double h = resolution_m_;
  int i0[3];
  double t[3];
  bool clamped[3];
  for (int a = 0; a < 3; ++a) {
    double u = (p_W[a] - min_W_[a]) / h - 0.5;  // in voxel-centre coordinates
    const double hi = static_cast<double>(size_[a] - 1);
    clamped[a] = false;
    if (u <= 0.0) {
      u = 0.0;
      clamped[a] = true;
    } else if (u >= hi) {
      u = hi;
      clamped[a] = true;
    }
    const int i = std::min(static_cast<int>(u), size_[a] - 2);
    i0[a] = i;
    t[a] = u - i;
  }
  const std::size_t sx = 1;
  const std::size_t sy = static_cast<std::size_t>(size_.x());
  const std::size_t sz = sy * static_cast<std::size_t>(size_.y());
  const std::size_t b = index(i0[0], i0[1], i0[2]);
  const double c000 = dist_[b], c100 = dist_[b + sx], c010 = dist_[b + sy], c110 = dist_[b + sx + sy];
  const double c001 = dist_[b + sz], c101 = dist_[b + sx + sz], c011 = dist_[b + sy + sz],
               c111 = dist_[b + sx + sy + sz];
  const double tx = t[0], ty = t[1], tz = t[2];
  const double c00 = c000 + (c100 - c000) * tx;
  const double c10 = c010 + (c110 - c010) * tx;
  const double c01 = c001 + (c101 - c001) * tx;
  const double c11 = c011 + (c111 - c011) * tx;
  const double c0 = c00 + (c10 - c00) * ty;
  const double c1 = c01 + (c11 - c01) * ty;
  const double d = c0 + (c1 - c0) * tz;
  if (grad_W != nullptr) {
    const double dx = ((c100 - c000) * (1 - ty) + (c110 - c010) * ty) * (1 - tz) +
                      ((c101 - c001) * (1 - ty) + (c111 - c011) * ty) * tz;
    const double dy = (c10 - c00) * (1 - tz) + (c11 - c01) * tz;
    const double dz = c1 - c0;
    *grad_W = Eigen::Vector3d(clamped[0] ? 0.0 : dx / h, clamped[1] ? 0.0 : dy / h, clamped[2] ? 0.0 : dz / h);
  }
  return d;
}

CellState Esdf::state(const Eigen::Vector3d& p_W) const {
  if (!contains(p_W)) return CellState::kUnknown;
  const Eigen::Vector3i v = ((p_W - min_W_) / resolution_m_).array().floor().cast<int>().cwiseMin(size_.array() - 1);
  return states_[index(v.x(), v.y(), v.z())];
}

bool Esdf::contains(const Eigen::Vector3d& p_W) const {
  return !dist_.empty() && p_W.allFinite() && (p_W.array() >= min_W_.array()).all() &&
         (p_W.array() <= max_W().array()).all();
}

std::size_t Esdf::memory_bytes() const {
  return dist_.capacity() * sizeof(float) + states_.capacity() + obstacle_.capacity() +
         plane_buffer_.capacity() * sizeof(float) + line_o_.capacity() +
         (line_h_.capacity() + line_zn_.capacity() + line_zd_.capacity()) * sizeof(std::int64_t) +
         line_v_.capacity() * sizeof(int);
}

}  // namespace tabv::mapping
