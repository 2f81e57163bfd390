// The navigation run report: one self-contained HTML file with inline SVG (no scripts from the
// network, no external files), readable in any browser.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "tabv/bench/navigation.hpp"

namespace tabv::bench {
namespace {

// Maps world xy (m) to SVG pixels, y up.
struct TopView {
  Eigen::Vector2d lo, hi;
  double scale = 20.0;  // px per m
  double margin = 20.0;
  double width() const { return (hi.x() - lo.x()) * scale + 2 * margin; }
  double height() const { return (hi.y() - lo.y()) * scale + 2 * margin; }
  double x(double wx) const { return margin + (wx - lo.x()) * scale; }
  double y(double wy) const { return margin + (hi.y() - wy) * scale; }
};

std::string num(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

std::string polyline(const std::vector<std::pair<double, double>>& pts, const std::string& style) {
  if (pts.size() < 2) return "";
  std::ostringstream s;
  s << "<polyline fill=\"none\" " << style << " points=\"";
  for (const auto& [px, py] : pts) s << num(px) << "," << num(py) << " ";
  s << "\"/>\n";
  return s.str();
}

// The path split into runs of one mode, each a polyline of its colour.
std::string path_by_mode(const std::vector<PathSample>& path, const TopView& v, const char* ground_colour,
                         const char* air_colour, const char* extra) {
  std::string out;
  std::vector<std::pair<double, double>> run;
  bool mode = !path.empty() && path.front().aerial;
  auto flush = [&] {
    out += polyline(run, std::string("stroke=\"") + (mode ? air_colour : ground_colour) + "\" " + extra);
  };
  for (const PathSample& s : path) {
    if (s.aerial != mode && !run.empty()) {
      const auto last = run.back();
      flush();
      run = {last};
      mode = s.aerial;
    }
    run.emplace_back(v.x(s.p_W.x()), v.y(s.p_W.y()));
  }
  flush();
  return out;
}

std::string top_view(const NavigationResult& r) {
  TopView v;
  v.lo = r.bounds_min_xy_m;
  v.hi = r.bounds_max_xy_m;
  if ((v.hi - v.lo).minCoeff() <= 0.0) {  // no world: fit the path
    v.lo = Eigen::Vector2d::Constant(1e9);
    v.hi = Eigen::Vector2d::Constant(-1e9);
    for (const PathSample& s : r.path) {
      v.lo = v.lo.cwiseMin(s.p_W.head<2>());
      v.hi = v.hi.cwiseMax(s.p_W.head<2>());
    }
    v.lo -= Eigen::Vector2d::Constant(2.0);
    v.hi += Eigen::Vector2d::Constant(2.0);
  }
  v.scale = std::clamp(900.0 / std::max(1.0, v.hi.x() - v.lo.x()), 5.0, 60.0);
  std::ostringstream s;
  s << "<svg id=\"map\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(v.width()) << "\" height=\""
    << num(v.height()) << "\">\n";
  s << "<rect x=\"0\" y=\"0\" width=\"" << num(v.width()) << "\" height=\"" << num(v.height())
    << "\" fill=\"#fafafa\" stroke=\"#888\"/>\n";
  // True obstacles: tall ones dark, low ones (flyable) light, fences orange.
  for (const sim::Obstacle& o : r.obstacles) {
    const char* fill = o.kind == sim::Obstacle::Kind::kFence ? "#f4a259" : o.top_z_m() < 2.0 ? "#bbbbbb" : "#555555";
    if (o.shape == sim::Obstacle::Shape::kCylinder) {
      s << "<circle class=\"obstacle\" cx=\"" << num(v.x(o.center_xy_m.x())) << "\" cy=\""
        << num(v.y(o.center_xy_m.y())) << "\" r=\"" << num(o.radius_m * v.scale) << "\" fill=\"" << fill << "\"/>\n";
    } else {
      const double c = std::cos(o.yaw_rad), sn = std::sin(o.yaw_rad);
      s << "<polygon class=\"obstacle\" fill=\"" << fill << "\" points=\"";
      for (const auto& [a, b] : {std::pair{1, 1}, std::pair{-1, 1}, std::pair{-1, -1}, std::pair{1, -1}}) {
        const double lx = a * o.half_size_xy_m.x(), ly = b * o.half_size_xy_m.y();
        s << num(v.x(o.center_xy_m.x() + c * lx - sn * ly)) << "," << num(v.y(o.center_xy_m.y() + sn * lx + c * ly))
          << " ";
      }
      s << "\"/>\n";
    }
  }
  // What the map saw (occupied voxels, projected).
  const double cell = std::max(1.0, r.map_resolution_m * v.scale);
  for (const Eigen::Vector3d& p : r.mapped_voxels) {
    s << "<rect class=\"voxel\" x=\"" << num(v.x(p.x()) - cell / 2) << "\" y=\"" << num(v.y(p.y()) - cell / 2)
      << "\" width=\"" << num(cell) << "\" height=\"" << num(cell) << "\" fill=\"#2a9d8f\" fill-opacity=\"0.5\"/>\n";
  }
  // Planned trajectories (thin), the path flown and driven (thick).
  for (const PlannedTrajectory& t : r.trajectories) {
    std::vector<std::pair<double, double>> pts;
    for (const Eigen::Vector3d& p : t.points) pts.emplace_back(v.x(p.x()), v.y(p.y()));
    s << polyline(pts, "class=\"planned\" stroke=\"#8888ff\" stroke-width=\"1\" stroke-opacity=\"0.6\"");
  }
  s << path_by_mode(r.path, v, "#1d3557", "#e63946", "class=\"path\" stroke-width=\"3\"");
  s << "</svg>\n";
  return s.str();
}

// A line plot of one quantity over time.
std::string time_plot(const std::string& id, const std::string& title, const std::string& unit,
                      const std::vector<PathSample>& path, double (*value)(const PathSample&)) {
  const double w = 900, h = 180, m = 40;
  double t0 = path.empty() ? 0.0 : path.front().t_s, t1 = path.empty() ? 1.0 : path.back().t_s;
  double lo = 0.0, hi = 1e-6;
  for (const PathSample& s : path) {
    const double x = value(s);
    if (std::isfinite(x)) hi = std::max(hi, x), lo = std::min(lo, x);
  }
  if (t1 <= t0) t1 = t0 + 1.0;
  auto px = [&](double t) { return m + (t - t0) / (t1 - t0) * (w - 2 * m); };
  auto py = [&](double x) { return h - m + (lo - x) / (hi - lo) * (h - 2 * m); };
  std::ostringstream s;
  s << "<h3>" << title << "</h3>\n<svg id=\"" << id << "\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w
    << "\" height=\"" << h << "\">\n";
  s << "<line x1=\"" << m << "\" y1=\"" << h - m << "\" x2=\"" << w - m << "\" y2=\"" << h - m
    << "\" stroke=\"#888\"/>\n";
  s << "<line x1=\"" << m << "\" y1=\"" << m << "\" x2=\"" << m << "\" y2=\"" << h - m << "\" stroke=\"#888\"/>\n";
  s << "<text x=\"2\" y=\"" << m << "\" font-size=\"11\">" << num(hi) << " " << unit << "</text>\n";
  s << "<text x=\"2\" y=\"" << h - m << "\" font-size=\"11\">" << num(lo) << "</text>\n";
  s << "<text x=\"" << w - m - 60 << "\" y=\"" << h - 10 << "\" font-size=\"11\">" << num(t1) << " s</text>\n";
  std::vector<std::pair<double, double>> pts;
  for (const PathSample& p : path) {
    const double x = value(p);
    if (!std::isfinite(x)) continue;
    pts.emplace_back(px(p.t_s), py(x));
  }
  s << polyline(pts, "stroke=\"#1d3557\" stroke-width=\"1.5\"");
  s << "</svg>\n";
  return s.str();
}

}  // namespace

std::string html_report(const NavigationResult& r) {
  std::ostringstream s;
  s << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>tabv navigation run</title>\n"
       "<style>body{font-family:sans-serif;margin:20px}table{border-collapse:collapse}"
       "td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}</style></head><body>\n";
  s << "<h1>Navigation run: " << (r.success ? "success" : "failed") << "</h1>\n";
  if (!r.success) s << "<p id=\"failure\">" << r.failure << "</p>\n";
  s << "<table id=\"summary\">\n";
  const nlohmann::json j = to_json(r);
  for (auto it = j.begin(); it != j.end(); ++it)
    s << "<tr><th>" << it.key() << "</th><td>" << it.value().dump() << "</td></tr>\n";
  s << "</table>\n";
  s << "<h2>Map from above</h2>\n<p>dark: tall obstacles, grey: low (flyable), orange: fence, green: what the "
       "map saw, blue thin: planned trajectories, path: <span style=\"color:#1d3557\">driving</span> / "
       "<span style=\"color:#e63946\">flying</span></p>\n";
  s << top_view(r);
  s << time_plot("altitude", "Altitude", "m", r.path, [](const PathSample& p) { return p.p_W.z(); });
  s << time_plot("speed", "Speed", "m/s", r.path, [](const PathSample& p) { return p.speed_mps; });
  s << time_plot("tracking", "Tracking error (distance to the reference in force)", "m", r.path,
                 [](const PathSample& p) { return p.tracking_error_m; });
  s << "</body></html>\n";
  return s.str();
}

}  // namespace tabv::bench
