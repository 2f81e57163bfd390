// bench_mapping [--json FILE] [--world PATH] [--clouds N] [--repeats N] [--no-return-range M]
//               [--no-return-stride N]
// Cloud insertion (PCL filter + OctoMap ray casting) for the simulator's 160 x 120 depth camera at
// 8 m range driving through the forest, and the ESDF: a 20 x 20 x 4 m window and the full
// 50 x 50 x 5 m map at 0.1 m, by the exact Felzenszwalb-Huttenlocher transform of tabv::mapping::Esdf
// and by dynamicEDT3D (Lau et al., from the OctoMap project) on the same grids.
// `tabv bench mapping` wraps it.
#include <dynamicEDT3D/dynamicEDT3D.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tabv/mapping/esdf.hpp"
#include "tabv/mapping/mapper.hpp"
#include "tabv/sim/sensors.hpp"
#include "tabv/sim/world_file.hpp"

namespace {

using namespace tabv;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
}
double median(const std::vector<double>& v) { return percentile(v, 0.5); }
nlohmann::json stats(const std::vector<double>& v) {
  return {{"median", median(v)},
          {"p95", percentile(v, 0.95)},
          {"max", v.empty() ? 0.0 : *std::max_element(v.begin(), v.end())}};
}

// dynamicEDT3D on the same grid (free/unknown = free, occupied = obstacle, the kFree policy).
// Returns the build time; *bytes = its cell storage, *max_diff_m = largest difference to the
// exact field over the voxels closer than the truncation.
struct DynamicResult {
  double ms = 0.0;
  double mb = 0.0;
  double max_diff_m = 0.0;
};
DynamicResult run_dynamic_edt(const mapping::OccupancyGrid& grid, const mapping::Esdf& exact, double max_distance_m) {
  const Eigen::Vector3i n = grid.size();
  const double h = grid.resolution_m();
  // Its input: bool*** indexed [x][y][z], allocated with new[] per line: DynamicEDT3D takes
  // ownership and deletes it. Built outside the timing (it is the input format).
  bool*** map = new bool**[static_cast<std::size_t>(n.x())];
  for (int i = 0; i < n.x(); ++i) {
    map[i] = new bool*[static_cast<std::size_t>(n.y())];
    for (int j = 0; j < n.y(); ++j) {
      map[i][j] = new bool[static_cast<std::size_t>(n.z())];
      for (int k = 0; k < n.z(); ++k) map[i][j][k] = grid.at(i, j, k) == mapping::CellState::kOccupied;
    }
  }
  const int max_cells = static_cast<int>(std::lround(max_distance_m / h));
  DynamicResult r;
  {
    DynamicEDT3D edt(max_cells * max_cells);
    const auto t0 = Clock::now();
    edt.initializeMap(n.x(), n.y(), n.z(), map);
    edt.update(true);
    r.ms = ms_since(t0);
    // Its storage: one dataCell (float dist, int obstX/Y/Z, int sqdist, char, bool = 24 bytes)
    // per cell plus the pointer tables, plus the bool input map it keeps a pointer to.
    r.mb = (static_cast<double>(grid.cell_count()) * (24.0 + 1.0) +
            static_cast<double>(n.x()) * n.y() * 2.0 * sizeof(void*)) /
           1e6;
    for (int k = 0; k < n.z(); k += 3) {
      for (int j = 0; j < n.y(); j += 3) {
        for (int i = 0; i < n.x(); i += 3) {
          if (grid.at(i, j, k) == mapping::CellState::kOccupied) continue;
          const double mine = exact.voxel_distance(i, j, k) + 0.5 * h;  // back to centre-to-centre
          if (mine > max_distance_m - 2 * h) continue;
          const double theirs = edt.getDistance(i, j, k) * h;
          r.max_diff_m = std::max(r.max_diff_m, std::abs(mine - theirs));
        }
      }
    }
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Mapping benchmark: cloud insertion, window and full-map ESDF (two EDT methods)"};
  std::string json_path;
  std::string world_path = std::string(TABV_SOURCE_DIR) + "/config/worlds/forest50.yaml";
  int clouds = 300;
  int repeats = 5;
  double max_distance_m = mapping::EsdfOptions{}.max_distance_m;
  double no_return_range_m = mapping::MappingParams{}.no_return_range_m;
  app.add_option("--json", json_path, "write the results to this JSON file");
  app.add_option("--world", world_path, "world file (the forest by default)")->capture_default_str();
  app.add_option("--clouds", clouds, "clouds inserted")->capture_default_str();
  app.add_option("--repeats", repeats, "ESDF builds per figure (median kept)")->capture_default_str();
  app.add_option("--max-distance", max_distance_m, "ESDF truncation, m")->capture_default_str();
  int no_return_stride = mapping::MappingParams{}.no_return_pixel_stride;
  app.add_option("--no-return-stride", no_return_stride, "mapping no_return_pixel_stride (1: every no-return pixel)")
      ->check(CLI::Range(1, 64));
  app.add_option("--no-return-range", no_return_range_m, "mapping no_return_range_m (0: no-return pixels unused)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const sim::World world = sim::load_world(world_path);
    nlohmann::json out;

    // ---- 1. insertion: drive through the forest at 1.5 m/s, one 160 x 120 frame per 1/15 s ----
    mapping::MappingParams params;  // 8 m range, 0.1 m voxels
    params.no_return_range_m = no_return_range_m;
    params.no_return_pixel_stride = no_return_stride;
    mapping::Mapper mapper(params);
    sim::DepthCameraParams cam;  // 160 x 120, 87 x 58 deg, 0.2-8 m
    sim::DepthCamera camera(cam, 1);
    sim::DepthFrame frame;
    Eigen::Vector2d xy = world.info().start_xy_m.value_or(Eigen::Vector2d::Zero());
    double yaw = std::atan2(1.0, 1.0);
    std::vector<double> total_ms, filter_ms, octomap_ms, kept, hits, hit_points, free_rays, no_return;
    std::int64_t t_ns = 0;
    for (int c = 0; c < clouds; ++c) {
      // Step 0.1 m; turn away while the next step comes within 0.8 m of an obstacle or leaves the map.
      for (int turn = 0; turn < 12; ++turn) {
        const Eigen::Vector2d next = xy + 0.1 * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
        const bool inside = (next.array().abs() < 24.0).all();
        if (inside && world.signed_distance(Eigen::Vector3d(next.x(), next.y(), 0.15)) > 0.8) {
          xy = next;
          break;
        }
        yaw += 0.5;
      }
      const Eigen::Vector3d p(xy.x(), xy.y(), 0.15);
      const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
      t_ns += 66'666'667;
      mapper.add_pose({t_ns, p, q});
      camera.render(world, p, q, t_ns, &frame);
      const mapping::CloudReport r =
          mapper.insert_cloud(t_ns, "world", frame.xyz.data(), frame.xyz.size(),
                              static_cast<std::uint32_t>(frame.width), static_cast<std::uint32_t>(frame.height));
      if (!r.inserted()) throw std::runtime_error("cloud " + std::to_string(c) + " dropped: " + r.message);
      total_ms.push_back(r.total_ms);
      filter_ms.push_back(r.filter_ms);
      octomap_ms.push_back(r.insert.insert_ms);
      kept.push_back(static_cast<double>(r.points_kept));
      hits.push_back(static_cast<double>(r.insert.occupied_updates + r.insert.free_updates));
      hit_points.push_back(static_cast<double>(r.hits_kept));
      free_rays.push_back(static_cast<double>(r.free_rays_kept));
      no_return.push_back(
          static_cast<double>(r.points_no_return + r.points_no_return_unused + r.points_no_return_skipped));
    }
    out["insert_ms"] = stats(total_ms);
    out["insert_filter_ms"] = stats(filter_ms);
    out["insert_octomap_ms"] = stats(octomap_ms);
    out["insert_points_kept_median"] = median(kept);
    out["insert_voxel_updates_median"] = median(hits);
    out["insert_hits_kept_median"] = median(hit_points);
    out["insert_free_rays_kept_median"] = median(free_rays);    // floor, cut at 8 m, no return
    out["insert_no_return_pixels_median"] = median(no_return);  // +Inf pixels in the frame
    out["no_return_range_m"] = params.no_return_range_m;
    out["no_return_pixel_stride"] = params.no_return_pixel_stride;
    out["clouds"] = clouds;
    out["map_known_volume_m3"] = mapper.map().known_volume_m3();

    // ---- 2. ESDF window 20 x 20 x 4 m at 0.1 m ----
    const double h = 0.1;
    mapping::EsdfOptions options;  // unknown = free, smoothed
    options.max_distance_m = max_distance_m;
    const Eigen::Vector3d centre(xy.x(), xy.y(), 0.0);
    mapping::OccupancyGrid window =
        mapping::OccupancyGrid::aligned(centre + Eigen::Vector3d(-10, -10, 0), centre + Eigen::Vector3d(10, 10, 4), h);
    mapping::Esdf esdf_window(options);
    std::vector<double> window_ms, window_octo_ms, raster_ms;
    for (int i = 0; i < repeats; ++i) {  // from the mapped octree around the vehicle's last pose
      auto t0 = Clock::now();
      mapper.map().rasterise(&window);
      raster_ms.push_back(ms_since(t0));
      window_octo_ms.push_back(raster_ms.back() + esdf_window.build(window).build_ms);
    }
    mapping::rasterise_world(world, &window);  // the ground-truth forest in the same window
    for (int i = 0; i < repeats; ++i) window_ms.push_back(esdf_window.build(window).build_ms);
    out["esdf_window_ms"] = median(window_ms);
    out["esdf_window_from_octomap_ms"] = median(window_octo_ms);
    out["octomap_rasterise_window_ms"] = median(raster_ms);
    out["esdf_window_voxels"] = window.cell_count();

    // ---- 3. full map 50 x 50 x 5 m at 0.1 m (ground truth of the forest) ----
    mapping::OccupancyGrid full = mapping::OccupancyGrid::aligned({-25, -25, 0}, {25, 25, 5}, h);
    auto t0 = Clock::now();
    mapping::rasterise_world(world, &full);
    out["world_rasterise_full_ms"] = ms_since(t0);
    mapping::Esdf esdf_full(options);
    std::vector<double> full_ms;
    for (int i = 0; i < repeats; ++i) full_ms.push_back(esdf_full.build(full).build_ms);
    out["esdf_full_ms"] = median(full_ms);
    out["esdf_full_mb"] = static_cast<double>(esdf_full.memory_bytes() + full.cell_count()) / 1e6;
    // The same with the y and x passes on two threads (identical result).
    mapping::EsdfOptions two = options;
    two.threads = 2;
    mapping::Esdf esdf_two(two);
    std::vector<double> full2_ms, window2_ms;
    for (int i = 0; i < repeats; ++i) full2_ms.push_back(esdf_two.build(full).build_ms);
    for (int i = 0; i < repeats; ++i) window2_ms.push_back(esdf_two.build(window).build_ms);
    out["esdf_full_ms_2_threads"] = median(full2_ms);
    out["esdf_window_ms_2_threads"] = median(window2_ms);
    out["esdf_full_voxels"] = full.cell_count();
    out["method"] = "felzenszwalb_huttenlocher";
    out["max_distance_m"] = options.max_distance_m;
    out["resolution_m"] = h;

    // ---- 4. the same grids by dynamicEDT3D ----
    nlohmann::json dyn;
    // Compared with the exact (unsmoothed) transform of the same grids.
    mapping::EsdfOptions exact = options;
    exact.smooth = false;
    mapping::Esdf exact_window(exact), exact_full(exact);
    exact_window.build(window);
    exact_full.build(full);
    const DynamicResult dw = run_dynamic_edt(window, exact_window, options.max_distance_m);
    const DynamicResult df = run_dynamic_edt(full, exact_full, options.max_distance_m);
    dyn["esdf_window_ms"] = dw.ms;
    dyn["esdf_full_ms"] = df.ms;
    dyn["esdf_full_mb"] = df.mb;
    dyn["max_abs_diff_to_exact_m"] = std::max(dw.max_diff_m, df.max_diff_m);
    dyn["note"] = "unsigned distance (no inside depth); one build from scratch each";
    out["dynamicedt3d"] = dyn;

    std::cout << out.dump(2) << std::endl;
    if (!json_path.empty()) {
      std::ofstream f(json_path);
      if (!f) {
        std::cerr << "bench_mapping: cannot write " << json_path << std::endl;
        return 1;
      }
      f << out.dump(2) << std::endl;
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_mapping: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
