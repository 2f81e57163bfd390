// Signed Euclidean distance transform, separable as in Felzenszwalb & Huttenlocher, "Distance
// Transforms of Sampled Functions", Theory of Computing 8 (2012): exact squared EDT by 1-D passes,
// z by two sweeps, x by the lower envelope of parabolas, y by a bounded SIMD search. See esdf.hpp
// for the conventions.
#include "tabv/mapping/esdf.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__GNUC__) && defined(__x86_64__) && defined(__SSE2__)
#include <immintrin.h>
// AVX2 versions of the hot loops, chosen at run time where the CPU has them (the default build
// targets plain x86-64). Same IEEE operations, so the same field bit for bit.
#define TABV_ESDF_AVX2 1
#endif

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

// Lanes of the y pass's bounded search (consecutive voxels of a row); rows of its workspace are
// padded to a multiple of it.
constexpr int kLanes = 8;

// Workspace of the lower envelope of one line (n + 2 sites: the line and a zero at each end).
struct Envelope {
  int* v;            // sites (positions relative to the run's origin)
  std::int64_t* h;   // g[v] + v^2
  std::int64_t* zn;  // left end of the site's interval: zn / zd (zd > 0; site 0: -infinity)
  std::int64_t* zd;
};

// One run [a, b] of voxels of one kind in a contiguous line g of whole squared voxel distances
// (values >= cap are no site): out[q] <- min(cap, min_p g[p] + (q - p)^2) for q in [a, b], over
// the sites p in [a, b] and a zero at a - 1 (if left) and at b + 1 (if right), the other kind's
// voxels at the run's ends (a zero there bounds every value in the run better than any site
// beyond it); zero[q] <- 0. With many sites, Felzenszwalb & Huttenlocher's lower envelope of
// parabolas in exact integer arithmetic without divisions: interval ends are fractions compared
// by cross-multiplying, positions relative to a - 1 to keep the products small.
inline void envelope_run(const float* g, int a, int b, bool left, bool right, float cap, int reach, float* out,
                         float* zero, const Envelope& w) {
  std::fill(zero + a, zero + b + 1, 0.0f);
  int q = a;
#if defined(__SSE2__)
  const __m128 cap4 = _mm_set1_ps(cap);
  while (q + 4 <= b + 1 && _mm_movemask_ps(_mm_cmplt_ps(_mm_loadu_ps(g + q), cap4)) == 0) q += 4;
#endif
  while (q <= b && !(g[q] < cap)) ++q;
  // The run's ends first (all there is without a site inside: the common case after z).
  if (left && right) {
    for (int i = a; i <= b; ++i) {
      const auto dl = static_cast<float>(i - a + 1), dr = static_cast<float>(b + 1 - i);
      out[i] = std::min(cap, std::min(dl * dl, dr * dr));
    }
  } else if (left) {
    for (int i = a; i <= b; ++i) {
      const auto dl = static_cast<float>(i - a + 1);
      out[i] = std::min(cap, dl * dl);
    }
  } else if (right) {
    for (int i = a; i <= b; ++i) {
      const auto dr = static_cast<float>(b + 1 - i);
      out[i] = std::min(cap, dr * dr);
    }
  } else {
    std::fill(out + a, out + b + 1, cap);
  }
  if (q > b) return;
  // Few sites (an obstacle run's depths, the columns above a low obstacle): each site lowers the
  // voxels within the truncation of it (reach: a site farther than sqrt(cap) gives cap or more),
  // vectorised. Many sites: the lower envelope, whose cost does not grow with the reach.
  const int len = b - a + 1;
  int sites = 0;
  for (int i = q; i <= b; ++i) sites += g[i] < cap ? 1 : 0;
  if (static_cast<long>(sites) * std::min(len, 2 * reach + 1) <= 16L * (len + sites)) {
    for (int p = q; p <= b; ++p) {
      const float gp = g[p];
      if (!(gp < cap)) continue;
      const int lo = std::max(a, p - reach), hi = std::min(b, p + reach);
      for (int i = lo; i <= hi; ++i) {
        const auto d = static_cast<float>(i - p);
        const float c = gp + d * d;
        out[i] = c < out[i] ? c : out[i];
      }
    }
    return;
  }
  int* v = w.v;
  std::int64_t* hh = w.h;
  std::int64_t* zn = w.zn;
  std::int64_t* zd = w.zd;
  const int o = a - 1;
  int k = -1;
  if (left) {
    k = 0;
    v[0] = 0;
    hh[0] = 0;
  }
  const int last = right ? b + 1 : b;
  for (; q <= last; ++q) {
    const std::int64_t lq = q - o;
    std::int64_t hq = lq * lq;
    if (q <= b) {
      const float gq = g[q];
      if (!(gq < cap)) continue;
      hq += static_cast<std::int64_t>(gq);
    }
    if (k < 0) {  // the first site covers the start (only the interval ends of later sites are compared)
      k = 0;
      v[0] = static_cast<int>(lq);
      hh[0] = hq;
      continue;
    }
    // Intersection with site k at s = sn / sd; pop k while s <= its interval's left end.
    std::int64_t sn = hq - hh[k], sd = 2 * (lq - v[k]);
    while (k > 0 && sn * zd[k] <= zn[k] * sd) {
      --k;
      sn = hq - hh[k];
      sd = 2 * (lq - v[k]);
    }
    ++k;
    v[k] = static_cast<int>(lq);
    hh[k] = hq;
    zn[k] = sn;
    zd[k] = sd;
  }
  int j = 0;
  for (int i = a; i <= b; ++i) {
    const std::int64_t lq = i - o;
    while (j < k && zn[j + 1] < lq * zd[j + 1]) ++j;
    const std::int64_t vj = v[j];
    const std::int64_t dq = lq - vj;
    out[i] = std::min(cap, static_cast<float>(hh[j] - vj * vj + dq * dq));
  }
}

// One contiguous line (values g, obstacle flags ob, length n) cut into runs of one kind, each
// through envelope_run: the result at the non-obstacle voxels into same (0 at the others), at
// the obstacle voxels into other (0 at the others).
void envelope_line(const float* g, const std::uint8_t* ob, int n, float cap, int reach, float* same, float* other,
                   const Envelope& w) {
  int a = 0;
  while (a < n) {
    const std::uint8_t kind = ob[a];
    int b = a;
#if defined(__SSE2__)
    // 16 flags at a time to the end of the run.
    const __m128i kinds = _mm_set1_epi8(static_cast<char>(kind));
    while (b + 17 <= n) {
      const auto same_kind = static_cast<unsigned>(
          _mm_movemask_epi8(_mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(ob + b + 1)), kinds)));
      if (same_kind != 0xFFFFu) {
        b += __builtin_ctz(~same_kind);
        break;
      }
      b += 16;
    }
#endif
    while (b + 1 < n && ob[b + 1] == kind) ++b;
    if (kind != 0) {
      envelope_run(g, a, b, a > 0, b + 1 < n, cap, reach, other, same, w);
    } else {
      envelope_run(g, a, b, a > 0, b + 1 < n, cap, reach, same, other, w);
    }
    a = b + 1;
  }
}

// Second pass, kLanes consecutive voxels of a row at once: b[l] <- min_d G[l + d s], G[l - d s]
// + d^2 (G[l] for d = 0), d = 1, 2, ... while d^2 < the largest b of the lanes. Exact: a voxel
// at d^2 >= b cannot lower b (G >= 0). G holds whole squared distances (and cap), so the float
// arithmetic is exact. Rows d and d + 1 are taken in one step (two independent minima, so that the
// chain through b is half as long); row d + 1 past the stop changes nothing for the same reason.
// The rows above and below the plane hold cap (at least sqrt(cap) + 1 of them: the last step
// starts at d^2 < cap and reads row d + 1 <= ceil(sqrt(cap)) < pad).
#if defined(__SSE2__)
inline void min_plus_lanes(const float* G, std::ptrdiff_t s, __m128* b0_out, __m128* b1_out) {
  __m128 b0 = _mm_loadu_ps(G), b1 = _mm_loadu_ps(G + 4);
  const float* up = G;
  const float* down = G;
  const auto step = [](__m128 b, const float* u, const float* w, std::ptrdiff_t s2, __m128 dd, __m128 dd1) {
    const __m128 near = _mm_add_ps(_mm_min_ps(_mm_loadu_ps(u - s2), _mm_loadu_ps(w + s2)), dd);
    const __m128 far = _mm_add_ps(_mm_min_ps(_mm_loadu_ps(u - 2 * s2), _mm_loadu_ps(w + 2 * s2)), dd1);
    return _mm_min_ps(b, _mm_min_ps(near, far));
  };
  for (int d = 1;; d += 2) {
    const __m128 dd = _mm_set1_ps(static_cast<float>(d * d));
    if (_mm_movemask_ps(_mm_or_ps(_mm_cmpgt_ps(b0, dd), _mm_cmpgt_ps(b1, dd))) == 0) break;
    const __m128 dd1 = _mm_set1_ps(static_cast<float>((d + 1) * (d + 1)));
    b0 = step(b0, up, down, s, dd, dd1);
    b1 = step(b1, up + 4, down + 4, s, dd, dd1);
    up -= 2 * s;
    down += 2 * s;
  }
  *b0_out = b0;
  *b1_out = b1;
}
#endif

// The signed metres of kLanes consecutive voxels of a row (flags ob, 0 or 1 each): at a
// non-obstacle voxel sqrt(min_plus over same) h - h/2, at an obstacle voxel -(sqrt(min_plus over
// other) h - h/2). A run of lanes of one kind searches one array only.
inline void signed_lanes(const float* same, const float* other, std::ptrdiff_t s, const std::uint8_t* ob, float hf,
                         float half, float* out) {
  std::uint64_t kinds = 0;
  static_assert(kLanes == sizeof(kinds), "one flag byte per lane");
  std::memcpy(&kinds, ob, sizeof(kinds));
  constexpr std::uint64_t kAllObstacle = 0x0101010101010101ull;
#if defined(__SSE2__)
  const __m128 h4 = _mm_set1_ps(hf), half4 = _mm_set1_ps(half), sign = _mm_set1_ps(-0.0f);
  const auto metres = [&](__m128 sq) { return _mm_sub_ps(_mm_mul_ps(_mm_sqrt_ps(sq), h4), half4); };
  __m128 f0, f1, o0, o1;
  if (kinds == 0) {
    min_plus_lanes(same, s, &f0, &f1);
    _mm_storeu_ps(out, metres(f0));
    _mm_storeu_ps(out + 4, metres(f1));
  } else if (kinds == kAllObstacle) {
    min_plus_lanes(other, s, &o0, &o1);
    _mm_storeu_ps(out, _mm_xor_ps(metres(o0), sign));
    _mm_storeu_ps(out + 4, _mm_xor_ps(metres(o1), sign));
  } else {
    min_plus_lanes(same, s, &f0, &f1);
    min_plus_lanes(other, s, &o0, &o1);
    // Lane masks from the flag bytes: all ones where the voxel is an obstacle.
    const __m128i zero = _mm_setzero_si128();
    const __m128i bytes = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(ob)), zero);
    const __m128 m0 = _mm_castsi128_ps(_mm_cmpgt_epi32(_mm_unpacklo_epi16(bytes, zero), zero));
    const __m128 m1 = _mm_castsi128_ps(_mm_cmpgt_epi32(_mm_unpackhi_epi16(bytes, zero), zero));
    const __m128 r0 = _mm_or_ps(_mm_and_ps(m0, _mm_xor_ps(metres(o0), sign)), _mm_andnot_ps(m0, metres(f0)));
    const __m128 r1 = _mm_or_ps(_mm_and_ps(m1, _mm_xor_ps(metres(o1), sign)), _mm_andnot_ps(m1, metres(f1)));
    _mm_storeu_ps(out, r0);
    _mm_storeu_ps(out + 4, r1);
  }
#else
  const auto search = [s](const float* G, float* b) {
    float m = 0.0f;
    for (int l = 0; l < kLanes; ++l) {
      b[l] = G[l];
      m = std::max(m, b[l]);
    }
    for (int d = 1; static_cast<float>(d * d) < m; ++d) {
      const auto dd = static_cast<float>(d * d);
      m = 0.0f;
      for (int l = 0; l < kLanes; ++l) {
        b[l] = std::min(b[l], std::min(G[l - d * s], G[l + d * s]) + dd);
        m = std::max(m, b[l]);
      }
    }
  };
  float f[kLanes], o[kLanes];
  if (kinds != kAllObstacle) search(same, f);
  if (kinds != 0) search(other, o);
  for (int l = 0; l < kLanes; ++l) out[l] = ob[l] != 0 ? -(std::sqrt(o[l]) * hf - half) : std::sqrt(f[l]) * hf - half;
#endif
}

#if defined(TABV_ESDF_AVX2)
// The same search and signed metres with AVX2 (kLanes in one register), for a whole row of
// `width` voxels (a multiple of kLanes); chosen at run time where the CPU has it.
__attribute__((target("avx2"))) inline __m256 min_plus_lanes_avx2(const float* G, std::ptrdiff_t s) {
  __m256 b = _mm256_loadu_ps(G);
  const float* up = G;
  const float* down = G;
  for (int d = 1;; d += 2) {  // rows d and d + 1 per step (see min_plus_lanes)
    const __m256 dd = _mm256_set1_ps(static_cast<float>(d * d));
    if (_mm256_movemask_ps(_mm256_cmp_ps(b, dd, _CMP_GT_OQ)) == 0) break;
    const __m256 dd1 = _mm256_set1_ps(static_cast<float>((d + 1) * (d + 1)));
    const __m256 near = _mm256_add_ps(_mm256_min_ps(_mm256_loadu_ps(up - s), _mm256_loadu_ps(down + s)), dd);
    const __m256 far = _mm256_add_ps(_mm256_min_ps(_mm256_loadu_ps(up - 2 * s), _mm256_loadu_ps(down + 2 * s)), dd1);
    b = _mm256_min_ps(b, _mm256_min_ps(near, far));
    up -= 2 * s;
    down += 2 * s;
  }
  return b;
}

__attribute__((target("avx2"))) void signed_row_avx2(const float* same, const float* other, std::ptrdiff_t s,
                                                     const std::uint8_t* ob, std::size_t width, float hf, float half,
                                                     float* out) {
  static_assert(kLanes == 8, "one AVX register per block");
  constexpr std::uint64_t kAllObstacle = 0x0101010101010101ull;
  const __m256 h8 = _mm256_set1_ps(hf), half8 = _mm256_set1_ps(half), sign = _mm256_set1_ps(-0.0f);
  for (std::size_t i0 = 0; i0 < width; i0 += kLanes) {
    std::uint64_t kinds = 0;
    std::memcpy(&kinds, ob + i0, sizeof(kinds));
    __m256 r;
    if (kinds == 0) {
      r = _mm256_sub_ps(_mm256_mul_ps(_mm256_sqrt_ps(min_plus_lanes_avx2(same + i0, s)), h8), half8);
    } else if (kinds == kAllObstacle) {
      r = _mm256_xor_ps(_mm256_sub_ps(_mm256_mul_ps(_mm256_sqrt_ps(min_plus_lanes_avx2(other + i0, s)), h8), half8),
                        sign);
    } else {
      const __m256 f = _mm256_sub_ps(_mm256_mul_ps(_mm256_sqrt_ps(min_plus_lanes_avx2(same + i0, s)), h8), half8);
      const __m256 o = _mm256_xor_ps(
          _mm256_sub_ps(_mm256_mul_ps(_mm256_sqrt_ps(min_plus_lanes_avx2(other + i0, s)), h8), half8), sign);
      const __m256i lanes =
          _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(ob + i0)));  // 0 or 1 per lane
      r = _mm256_blendv_ps(f, o, _mm256_castsi256_ps(_mm256_cmpgt_epi32(lanes, _mm256_setzero_si256())));
    }
    _mm256_storeu_ps(out + i0, r);
  }
}
#endif

// Runs f(t, first, last) on [0, count) split into `threads` contiguous parts, t = 0 on the caller.
template <class F>
void parallel_for(int threads, std::size_t count, const F& f) {
  const auto T = static_cast<std::size_t>(std::max(1, threads));
  if (T == 1 || count < 2) {
    f(0, std::size_t{0}, count);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(T - 1);
  for (std::size_t t = 1; t < T; ++t) pool.emplace_back(f, static_cast<int>(t), count * t / T, count * (t + 1) / T);
  f(0, std::size_t{0}, count / T);
  for (std::thread& th : pool) th.join();
}

// Runs f(t, item) for every item of [0, count) on `threads` threads, handing out items one at a
// time (planes do not cost the same: dynamic is balanced where halves are not).
template <class F>
void parallel_items(int threads, std::size_t count, const F& f) {
  std::atomic<std::size_t> next{0};
  const auto worker = [&](int t) {
    for (std::size_t item = next++; item < count; item = next++) f(t, item);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (std::thread& th : pool) th.join();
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
  const double h = grid.resolution_m();
  // Truncation (voxels). Below it every value is a whole squared voxel distance (the envelope's
  // integer arithmetic and the exact float sums of the second pass rely on that: floats hold
  // such integers exactly below 2^24); at and above it the value is cap.
  const double cap_voxels = options_.max_distance_m / h;
  if (!(cap_voxels < 2048.0)) {
    throw std::invalid_argument("Esdf::build: max_distance_m / resolution_m must be below 2048 (got " +
                                std::to_string(cap_voxels) + ")");
  }
  min_W_ = grid.min_W();
  size_ = n;
  resolution_m_ = h;
  const auto cap_lin = static_cast<float>(cap_voxels);
  const float cap = cap_lin * cap_lin;
  constexpr float kFar = 1.0e7f;  // "no voxel of the other set in this column yet", > any cap_lin
  const std::size_t count = grid.cell_count();
  const auto nx = static_cast<std::size_t>(n.x());
  const auto ny = static_cast<std::size_t>(n.y());
  const auto nz = static_cast<std::size_t>(n.z());
  const std::size_t plane = nx * ny;
  const int threads = std::max(1, std::min(options_.threads, n.z()));
  // Obstacle flag (1 where the policy makes the voxel an obstacle), computed where needed, not stored.
  const std::uint8_t unknown_flag = options_.unknown_policy == UnknownPolicy::kOccupied ? 1 : 0;
  // Per-plane workspace: rows of sx (nx rounded up to whole lanes, the extra columns 0 and free)
  // and, for the second pass, `pad` rows of cap above and below the plane.
  const std::size_t sx = (nx + kLanes - 1) / kLanes * kLanes;
  const auto pad = static_cast<std::size_t>(std::ceil(cap_lin)) + 1;
  const int reach = static_cast<int>(pad);  // first pass: farther than this a site gives cap or more
  const std::size_t padded = (ny + 2 * pad) * sx;
  dist_.resize(count);
  states_ = grid.cells();
  plane_buffer_.resize(plane);
  scratch_.resize(static_cast<std::size_t>(threads));
  for (Scratch& s : scratch_) {
    s.v.resize(nx + 2);
    s.h.resize(nx + 2);
    s.zn.resize(nx + 2);
    s.zd.resize(nx + 2);
    s.line.resize(sx + 3 * nx);
    s.flags.assign(ny * sx, 0);
    s.same.assign(padded, 0.0f);
    s.other.assign(padded, 0.0f);
    std::fill(s.same.begin(), s.same.begin() + static_cast<std::ptrdiff_t>(pad * sx), cap);
    std::fill(s.other.begin(), s.other.begin() + static_cast<std::ptrdiff_t>(pad * sx), cap);
    std::fill(s.same.end() - static_cast<std::ptrdiff_t>(pad * sx), s.same.end(), cap);
    std::fill(s.other.end() - static_cast<std::ptrdiff_t>(pad * sx), s.other.end(), cap);
  }
  std::vector<std::size_t> obstacles_of(static_cast<std::size_t>(threads), 0);
  // One field for both sets: for every voxel the squared distance to the nearest voxel of the
  // other set (obstacle voxels: their depth; the others: their distance to the obstacles).
  float* sq = dist_.data();
  const CellState* st = states_.data();

  // 1. z: exact 1-D distance by a forward and a backward sweep along the columns, streaming over
  // whole planes (columns split over threads).
  // The flag as arithmetic on the state's byte (kUnknown 0, kFree 1, kOccupied 2), so that the
  // sweeps vectorise.
  static_assert(static_cast<int>(CellState::kUnknown) == 0 && static_cast<int>(CellState::kFree) == 1 &&
                    static_cast<int>(CellState::kOccupied) == 2,
                "the sweeps' flag arithmetic");
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(st);
  const auto flag = [unknown_flag](std::uint8_t s) -> std::uint8_t {
    return static_cast<std::uint8_t>((s >> 1) | (unknown_flag & static_cast<std::uint8_t>(s == 0)));
  };
  parallel_for(threads, plane, [&](int t, std::size_t c0, std::size_t c1) {
    std::size_t obstacles = 0;
    for (std::size_t c = c0; c < c1; ++c) {
      sq[c] = kFar;
      obstacles += flag(bytes[c]);
    }
    for (std::size_t k = 1; k < nz; ++k) {
      const std::uint8_t* s1 = bytes + k * plane;
      const std::uint8_t* s0 = s1 - plane;
      float* cur = sq + k * plane;
      const float* below = cur - plane;
      unsigned plane_obstacles = 0;
      for (std::size_t c = c0; c < c1; ++c) {
        const std::uint8_t o = flag(s1[c]);
        plane_obstacles += o;
        // 1 at a change of kind, else one more than below (branch-free, exact on whole floats)
        const auto change = static_cast<float>(o ^ flag(s0[c]));
        cur[c] = (below[c] + 1.0f) * (1.0f - change) + change;
      }
      obstacles += plane_obstacles;
    }
    obstacles_of[static_cast<std::size_t>(t)] = obstacles;
    // Backward sweep, squaring (and truncating) each plane once it is final.
    float* lin_above = plane_buffer_.data();
    {
      float* cur = sq + (nz - 1) * plane;
      for (std::size_t c = c0; c < c1; ++c) {
        const float x = cur[c];
        const auto far = static_cast<float>(x >= cap_lin);
        lin_above[c] = x;
        cur[c] = far * cap + (1.0f - far) * (x * x);
      }
    }
    for (std::size_t k = nz - 1; k-- > 0;) {
      const std::uint8_t* s0 = bytes + k * plane;
      const std::uint8_t* s1 = s0 + plane;
      float* cur = sq + k * plane;
      for (std::size_t c = c0; c < c1; ++c) {
        const auto change = static_cast<float>(flag(s0[c]) ^ flag(s1[c]));
        const float x = std::min(cur[c], (lin_above[c] + 1.0f) * (1.0f - change) + change);
        const auto far = static_cast<float>(x >= cap_lin);
        lin_above[c] = x;
        cur[c] = far * cap + (1.0f - far) * (x * x);
      }
    }
  });

  // 2. x and 3. y, plane by plane (planes are independent: handed out to the threads one at a
  // time, each thread with its own workspace). Both fields come out of one pass over every voxel:
  // what is wanted at a voxel is its nearest voxel of the other set, so the other kind's voxels
  // are zeros.
  //  x: few sites are left after z (mostly the other kind's voxels), so each contiguous row goes
  //     through the lower envelope (envelope_line), which costs little per site. The result is
  //     written as seen from each kind: `same` holds it at non-obstacle voxels and 0 at obstacle
  //     voxels, `other` the reverse.
  //  y: after x nearly every voxel is a site, where the envelope's branches cost most. Instead a
  //     bounded search (min_plus_lanes) over kLanes consecutive voxels of a row at once, over the
  //     rows above and below (contiguous loads), in the array of the lanes' kind. It stops at the
  //     distance found, so it costs little near obstacles.
  // The y pass ends each row with the signed metres (zero level on the faces between obstacle and
  // non-obstacle voxels) and, if smoothing, the x and y passes of the [1 2 1] / 4 filter.
  const auto hf = static_cast<float>(h);
  const float half = 0.5f * hf;
  const bool smooth = options_.smooth;
#if defined(TABV_ESDF_AVX2)
  static const bool avx2 = __builtin_cpu_supports("avx2") != 0;
#endif
  parallel_items(threads, nz, [&](int t, std::size_t k) {
    Scratch& s = scratch_[static_cast<std::size_t>(t)];
    const Envelope w{s.v.data(), s.h.data(), s.zn.data(), s.zd.data()};
    float* line = s.line.data();
    std::uint8_t* flags = s.flags.data();
    float* same = s.same.data() + pad * sx;  // row j at same + j * sx
    float* other = s.other.data() + pad * sx;
    const auto s_row = static_cast<std::ptrdiff_t>(sx);
    float* p = sq + k * plane;
    const std::uint8_t* pst = bytes + k * plane;
    for (std::size_t j = 0; j < ny; ++j) {
      std::uint8_t* fl = flags + j * sx;
      const std::uint8_t* row_states = pst + j * nx;
      const std::uint8_t unknown = unknown_flag;  // a local, so that the loop vectorises
      for (std::size_t i = 0; i < nx; ++i) {
        const std::uint8_t b = row_states[i];
        fl[i] = static_cast<std::uint8_t>((b >> 1) | (unknown & static_cast<std::uint8_t>(b == 0)));
      }
      envelope_line(p + j * nx, fl, n.x(), cap, reach, same + j * sx, other + j * sx, w);
    }
    // Each row's signed metres into `line`; with smoothing, the row's x filter into a ring of
    // three rows, and row j - 1's y filter written once row j is in the ring (row -1 and row ny
    // replicate rows 0 and ny - 1).
    float* ring[3] = {line + sx, line + sx + nx, line + sx + 2 * nx};
    for (std::size_t j = 0; j < ny; ++j) {
#if defined(TABV_ESDF_AVX2)
      if (avx2) {
        signed_row_avx2(same + j * sx, other + j * sx, s_row, flags + j * sx, sx, hf, half, line);
      } else
#endif
      {
        for (std::size_t i0 = 0; i0 < nx; i0 += kLanes) {
          signed_lanes(same + j * sx + i0, other + j * sx + i0, s_row, flags + j * sx + i0, hf, half, line + i0);
        }
      }
      if (!smooth) {
        std::copy(line, line + nx, p + j * nx);
        continue;
      }
      float* xr = ring[j % 3];
      xr[0] = 0.25f * (3.0f * line[0] + line[1]);
      for (std::size_t i = 1; i + 1 < nx; ++i) xr[i] = 0.25f * (line[i - 1] + 2.0f * line[i] + line[i + 1]);
      xr[nx - 1] = 0.25f * (line[nx - 2] + 3.0f * line[nx - 1]);
      if (j == 0) continue;
      const float* above = ring[(j - 1) % 3];
      const float* below = j >= 2 ? ring[(j - 2) % 3] : above;
      float* out = p + (j - 1) * nx;
      for (std::size_t i = 0; i < nx; ++i) out[i] = 0.25f * (below[i] + 2.0f * above[i] + xr[i]);
    }
    if (smooth) {
      const float* last = ring[(ny - 1) % 3];
      const float* before = ring[(ny - 2) % 3];  // ny >= 2
      float* out = p + (ny - 1) * nx;
      for (std::size_t i = 0; i < nx; ++i) out[i] = 0.25f * (before[i] + 2.0f * last[i] + last[i]);
    }
  });

  // 4. z pass of the filter: columns split over threads, the previous plane's unfiltered values
  // kept aside.
  if (smooth) {
    parallel_for(threads, plane, [&](int, std::size_t c0, std::size_t c1) {
      float* keep = plane_buffer_.data();
      std::copy(sq + c0, sq + c1, keep + c0);
      for (std::size_t k = 0; k < nz; ++k) {
        float* p = sq + k * plane;
        const float* next = k + 1 < nz ? p + plane : p;
        for (std::size_t c = c0; c < c1; ++c) {
          const float cur = p[c];
          p[c] = 0.25f * (keep[c] + 2.0f * cur + next[c]);
          keep[c] = cur;
        }
      }
    });
  }

  EsdfBuildSummary summary;
  summary.voxels = count;
  for (std::size_t o : obstacles_of) summary.obstacle_voxels += o;
  summary.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return summary;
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
  std::size_t bytes = dist_.capacity() * sizeof(float) + states_.capacity() + plane_buffer_.capacity() * sizeof(float);
  for (const Scratch& s : scratch_) {
    bytes += (s.line.capacity() + s.same.capacity() + s.other.capacity()) * sizeof(float) + s.flags.capacity() +
             (s.h.capacity() + s.zn.capacity() + s.zd.capacity()) * sizeof(std::int64_t) + s.v.capacity() * sizeof(int);
  }
  return bytes;
}

}  // namespace tabv::mapping
