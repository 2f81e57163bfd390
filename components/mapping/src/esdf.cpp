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
    case UnknownPolicy::kFree: return "free";
    case UnknownPolicy::kOccupied: return "occupied";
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

// Same, but only over the runs of f > 0 (each with its zero neighbours): valid when f is 0 at every
// voxel outside the set whose depth is wanted, because a zero at the run's end already bounds
// every value inside the run better than anything beyond it.
void edt_1d_runs(float* f, std::ptrdiff_t stride, int n, float cap, int* v, std::int64_t* h, std::int64_t* zn,
                 std::int64_t* zd) {
  int q = 0;
  while (q < n) {
    if (f[q * stride] <= 0.0f) {
      ++q;
      continue;
    }
    const int a = q;
    while (q < n && f[q * stride] > 0.0f) ++q;
    const int s0 = std::max(a - 1, 0);
    const int s1 = std::min(q, n - 1);
    edt_1d(f + s0 * stride, stride, s1 - s0 + 1, cap, v, h, zn, zd);
  }
}

}  // namespace

Esdf::Esdf(const EsdfOptions& options) : options_(options) {
  if (options.threads < 1 || options.threads > 64) {
    throw std::invalid_argument("EsdfOptions: threads must be in [1, 64] (got " + std::to_string(options.threads) + ")");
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
    throw std::invalid_argument("Esdf::build: the grid needs at least 2 voxels per axis (got " +
                                std::to_string(n.x()) + " x " + std::to_string(n.y()) + " x " +
                                std::to_string(n.z()) + ")");
  }
  min_W_ = grid.min_W();
  size_ = n;
  resolution_m_ = grid.resolution_m();
  const std::size_t count = grid.cell_count();
  const std::size_t plane = static_cast<std::size_t>(n.x()) * static_cast<std::size_t>(n.y());
  dist_.resize(count);
  work_.resize(count);
  states_ = grid.cells();
  const int longest = n.maxCoeff() + 1;

  const bool unknown_is_obstacle = options_.unknown_policy == UnknownPolicy::kOccupied;
  const CellState* s = states_.data();
  const auto obstacle = [s, unknown_is_obstacle](std::size_t i) {
    return s[i] == CellState::kOccupied || (unknown_is_obstacle && s[i] == CellState::kUnknown);
  };
  const double h = resolution_m_;
  // Truncation (voxels). Below it every value is a whole squared voxel distance (the envelope's
  // integer arithmetic relies on that); at and above it the value is cap.
  const float cap_lin = static_cast<float>(options_.max_distance_m / h);
  const float cap = cap_lin * cap_lin;
  constexpr float kFar = 1.0e7f;  // "no obstacle in this column yet" (voxels), > any cap_lin
  float* pos = dist_.data();      // squared distance of non-obstacle voxels to the obstacles
  float* neg = work_.data();      // squared depth of obstacle voxels

  // 1. z: exact 1-D distance by a forward and a backward sweep over whole xy planes (streaming).
  lin_above_pos_.resize(plane);
  lin_above_neg_.resize(plane);
  float* lin_above_pos = lin_above_pos_.data();
  float* lin_above_neg = lin_above_neg_.data();
  std::size_t obstacles = 0;
  for (std::size_t c = 0; c < plane; ++c) {
    const bool o = obstacle(c);
    obstacles += o ? 1 : 0;
    pos[c] = o ? 0.0f : kFar;
    neg[c] = o ? kFar : 0.0f;
  }
  for (int k = 1; k < n.z(); ++k) {
    const std::size_t base = static_cast<std::size_t>(k) * plane;
    for (std::size_t c = 0; c < plane; ++c) {
      const std::size_t i = base + c;
      const bool o = obstacle(i);
      obstacles += o ? 1 : 0;
      pos[i] = o ? 0.0f : pos[i - plane] + 1.0f;
      neg[i] = o ? neg[i - plane] + 1.0f : 0.0f;
    }
  }
  // Backward sweep, squaring (and truncating) each plane once it is final.
  const auto finish = [cap_lin, cap](float x) { return x >= cap_lin ? cap : x * x; };
  for (int k = n.z() - 1; k >= 0; --k) {
    const std::size_t base = static_cast<std::size_t>(k) * plane;
    if (k + 1 < n.z()) {
      for (std::size_t c = 0; c < plane; ++c) {
        const std::size_t i = base + c;
        // The plane above is squared already: compare against its linear value.
        pos[i] = std::min(pos[i], lin_above_pos[c] + 1.0f);
        neg[i] = std::min(neg[i], lin_above_neg[c] + 1.0f);
      }
    }
    for (std::size_t c = 0; c < plane; ++c) {
      const std::size_t i = base + c;
      lin_above_pos[c] = pos[i];
      lin_above_neg[c] = neg[i];
      pos[i] = finish(pos[i]);
      neg[i] = finish(neg[i]);
    }
  }

  // 2. y (stride nx), 3. x (contiguous), plane by plane (planes are independent: split over
  // threads, each with its own line scratch). The depth field only over runs of obstacle voxels.
  const auto nx = static_cast<std::ptrdiff_t>(n.x());
  const int threads = std::max(1, std::min(options_.threads, n.z()));
  const std::size_t line = static_cast<std::size_t>(longest);
  line_v_.resize(line * static_cast<std::size_t>(threads));
  line_h_.resize(line * static_cast<std::size_t>(threads));
  line_zn_.resize(line * static_cast<std::size_t>(threads));
  line_zd_.resize(line * static_cast<std::size_t>(threads));
  const auto planes = [&](int t, int k0, int k1) {
    int* v = line_v_.data() + line * static_cast<std::size_t>(t);
    std::int64_t* hh = line_h_.data() + line * static_cast<std::size_t>(t);
    std::int64_t* zn = line_zn_.data() + line * static_cast<std::size_t>(t);
    std::int64_t* zd = line_zd_.data() + line * static_cast<std::size_t>(t);
    for (int k = k0; k < k1; ++k) {
      float* pp = pos + static_cast<std::size_t>(k) * plane;
      float* np = neg + static_cast<std::size_t>(k) * plane;
      for (int i = 0; i < n.x(); ++i) {
        edt_1d(pp + i, nx, n.y(), cap, v, hh, zn, zd);
        if (obstacles > 0) edt_1d_runs(np + i, nx, n.y(), cap, v, hh, zn, zd);
      }
      for (int j = 0; j < n.y(); ++j) {
        edt_1d(pp + j * nx, 1, n.x(), cap, v, hh, zn, zd);
        if (obstacles > 0) edt_1d_runs(np + j * nx, 1, n.x(), cap, v, hh, zn, zd);
      }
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

  // 4. Signed metres, zero level on the faces between obstacle and non-obstacle voxels.
  const float hf = static_cast<float>(h);
  const float half = 0.5f * hf;
  for (std::size_t i = 0; i < count; ++i) {
    dist_[i] = obstacle(i) ? half - std::sqrt(neg[i]) * hf : std::sqrt(pos[i]) * hf - half;
  }

  if (options_.smooth) smooth_field();

  EsdfBuildSummary summary;
  summary.voxels = count;
  summary.obstacle_voxels = obstacles;
  summary.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

// [1 2 1] / 4 along x, y and z (borders replicated), ping-ponging between dist_ and work_.
void Esdf::smooth_field() {
  const auto nx = static_cast<std::size_t>(size_.x());
  const auto ny = static_cast<std::size_t>(size_.y());
  const auto nz = static_cast<std::size_t>(size_.z());
  const std::size_t plane = nx * ny;
  float* a = dist_.data();
  float* b = work_.data();
  // x: a -> b
  for (std::size_t line = 0; line < ny * nz; ++line) {
    const float* in = a + line * nx;
    float* out = b + line * nx;
    out[0] = 0.25f * (3.0f * in[0] + in[1]);
    for (std::size_t i = 1; i + 1 < nx; ++i) out[i] = 0.25f * (in[i - 1] + 2.0f * in[i] + in[i + 1]);
    out[nx - 1] = 0.25f * (in[nx - 2] + 3.0f * in[nx - 1]);
  }
  // y: b -> a
  for (std::size_t k = 0; k < nz; ++k) {
    const float* in = b + k * plane;
    float* out = a + k * plane;
    for (std::size_t j = 0; j < ny; ++j) {
      const float* prev = in + (j == 0 ? 0 : j - 1) * nx;
      const float* cur = in + j * nx;
      const float* next = in + (j + 1 == ny ? j : j + 1) * nx;
      float* o = out + j * nx;
      for (std::size_t i = 0; i < nx; ++i) o[i] = 0.25f * (prev[i] + 2.0f * cur[i] + next[i]);
    }
  }
  // z: a -> b
  for (std::size_t k = 0; k < nz; ++k) {
    const float* prev = a + (k == 0 ? 0 : k - 1) * plane;
    const float* cur = a + k * plane;
    const float* next = a + (k + 1 == nz ? k : k + 1) * plane;
    float* o = b + k * plane;
    for (std::size_t c = 0; c < plane; ++c) o[c] = 0.25f * (prev[c] + 2.0f * cur[c] + next[c]);
  }
  dist_.swap(work_);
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
  return dist_.capacity() * sizeof(float) + work_.capacity() * sizeof(float) + states_.capacity() +
         (line_h_.capacity() + line_zn_.capacity() + line_zd_.capacity()) * sizeof(std::int64_t) +
         line_v_.capacity() * sizeof(int) + (lin_above_pos_.capacity() + lin_above_neg_.capacity()) * sizeof(float);
}

}  // namespace tabv::mapping
