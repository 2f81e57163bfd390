// JSON, SVG and table output of the control benchmark (report.hpp).
#include "tabv/baseline/bench/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

namespace tabv::baseline::bench {
namespace {

std::string Fmt(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, value);
  return buf;
}

// A linear map from data to pixels.
struct Axis {
  double d0, d1, p0, p1;
  double operator()(double d) const { return p0 + (d - d0) / (d1 - d0) * (p1 - p0); }
};

// A "nice" tick step for a range.
double TickStep(double range, int target) {
  const double raw = range / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / mag;
  return (r < 1.5 ? 1.0 : r < 3.5 ? 2.0 : r < 7.5 ? 5.0 : 10.0) * mag;
}

// Polyline point lists, split where the predicate changes (one colour per class).
void AppendPolyline(std::ostringstream& s, const std::vector<std::pair<double, double>>& pts, const char* stroke,
                    double width, const char* dash) {
  if (pts.size() < 2) return;
  s << "<polyline fill=\"none\" stroke=\"" << stroke << "\" stroke-width=\"" << width << "\"";
  if (dash != nullptr) s << " stroke-dasharray=\"" << dash << "\"";
  s << " points=\"";
  for (const auto& [x, y] : pts) s << Fmt("%.1f", x) << "," << Fmt("%.1f", y) << " ";
  s << "\"/>\n";
}

void Frame(std::ostringstream& s, double x, double y, double w, double h, const std::string& title) {
  s << "<rect x=\"" << x << "\" y=\"" << y << "\" width=\"" << w << "\" height=\"" << h
    << "\" fill=\"white\" stroke=\"#444\"/>\n";
  s << "<text x=\"" << x + w / 2 << "\" y=\"" << y - 8 << "\" text-anchor=\"middle\" font-size=\"14\">" << title
    << "</text>\n";
}

void Ticks(std::ostringstream& s, const Axis& ax, bool horizontal, double other_p0, double other_p1,
           const std::string& label) {
  const double lo = std::min(ax.d0, ax.d1), hi = std::max(ax.d0, ax.d1);
  const double step = TickStep(hi - lo, 6);
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9; v += step) {
    const double p = ax(v);
    const std::string text = Fmt(step < 0.1 ? "%.2f" : step < 1.0 ? "%.1f" : "%.0f", v);
    if (horizontal) {
      s << "<line x1=\"" << Fmt("%.1f", p) << "\" y1=\"" << other_p0 << "\" x2=\"" << Fmt("%.1f", p) << "\" y2=\""
        << other_p1 << "\" stroke=\"#ddd\"/>\n";
      s << "<text x=\"" << Fmt("%.1f", p) << "\" y=\"" << other_p1 + 16 << "\" text-anchor=\"middle\" font-size=\"11\">"
        << text << "</text>\n";
    } else {
      s << "<line x1=\"" << other_p0 << "\" y1=\"" << Fmt("%.1f", p) << "\" x2=\"" << other_p1 << "\" y2=\""
        << Fmt("%.1f", p) << "\" stroke=\"#ddd\"/>\n";
      s << "<text x=\"" << other_p0 - 6 << "\" y=\"" << Fmt("%.1f", p + 4) << "\" text-anchor=\"end\" font-size=\"11\">"
        << text << "</text>\n";
    }
  }
  if (horizontal) {
    s << "<text x=\"" << (ax.p0 + ax.p1) / 2 << "\" y=\"" << other_p1 + 34
      << "\" text-anchor=\"middle\" font-size=\"12\">" << label << "</text>\n";
  } else {
    const double yc = (ax.p0 + ax.p1) / 2;
    s << "<text x=\"" << other_p0 - 42 << "\" y=\"" << yc
      << "\" text-anchor=\"middle\" font-size=\"12\" transform=\"rotate(-90 " << other_p0 - 42 << " " << yc << ")\">"
      << label << "</text>\n";
  }
}

}  // namespace

PaperFigures PaperFor(CaseId id) {
  PaperFigures p;
  if (id == CaseId::kLemniscate2d) {
    p.nmpc_rmse_m = 0.11;
    p.cascaded_rmse_m = 0.25;
    p.max_speed_mps = 2.0;
    p.max_accel_mps2 = 1.8;
  } else {
    p.nmpc_rmse_m = 0.12;
    p.max_speed_mps = 3.0;
    p.max_accel_mps2 = 2.5;
  }
  return p;
}

nlohmann::json RunToJson(const RunConfig& config, const BenchCase& bench_case, const RunRecord& record,
                         const Metrics& m) {
  nlohmann::json j;
  j["case"] = ToString(config.case_id);
  j["controller"] = ToString(config.controller);
  j["backend"] = ToString(config.backend);
  j["seed"] = config.seed;
  j["mismatch"] = config.mismatch.ToString();
  j["rmse_m"] = m.rmse_m;
  j["max_error_m"] = m.max_error_m;
  j["lateral_slip_max_mps"] = m.lateral_slip_max_mps;
  j["mode_switches"] = m.mode_switches;
  j["crashed"] = m.crashed;
  if (m.crashed) j["crash_reason"] = m.crash_reason;
  j["solve_ms"] = {{"median", m.solve_ms.median}, {"p99", m.solve_ms.p99}};
  j["landing_bounce_m"] = m.landing_bounce_m;
  j["touchdown_thrust_max_mg"] = m.touchdown_thrust_max_mg;
  j["samples"] = m.samples;
  j["controller_mode_switches"] = record.controller_mode_switches;
  j["fallback_ticks"] = record.fallback_ticks;
  j["sim_commands_clamped"] = record.sim_commands_clamped;
  j["wall_time_s"] = record.wall_time_s;
  const PaperFigures paper = PaperFor(config.case_id);
  nlohmann::json pj;
  if (paper.nmpc_rmse_m) pj["nmpc_rmse_m"] = *paper.nmpc_rmse_m;
  if (paper.cascaded_rmse_m) pj["cascaded_rmse_m"] = *paper.cascaded_rmse_m;
  j["paper"] = pj;
  const Lemniscate& l = *bench_case.lemniscate;
  j["reference"] = {{"amplitude_m", l.amplitude_m()},
                    {"phase_rate_radps", l.phase_rate_radps()},
                    {"max_speed_mps", l.sampled_max_speed_mps()},
                    {"max_accel_mps2", l.sampled_max_accel_mps2()},
                    {"duration_s", bench_case.trajectory->duration_s()},
                    {"evaluated_duration_s", bench_case.evaluated_duration_s},
                    {"pieces", bench_case.trajectory->num_pieces()}};
  return j;
}

std::string RunToSvg(const RunConfig& config, const BenchCase& bench_case, const RunRecord& rec, const Metrics& m) {
  const bool three_d = config.case_id == CaseId::kLemniscate3d;
  const double W = 1100, H = three_d ? 760 : 520;
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << W << "\" height=\"" << H
    << "\" viewBox=\"0 0 " << W << " " << H << "\" font-family=\"sans-serif\">\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"#fafafa\"/>\n";
  s << "<text x=\"20\" y=\"28\" font-size=\"16\" font-weight=\"bold\">" << ToString(config.case_id) << " / "
    << ToString(config.controller) << " (seed " << config.seed << ", mismatch " << config.mismatch.ToString() << ", "
    << ToString(config.backend) << ")</text>\n";
  s << "<text x=\"20\" y=\"50\" font-size=\"13\">RMSE " << Fmt("%.3f", m.rmse_m) << " m, max error "
    << Fmt("%.3f", m.max_error_m) << " m, lateral slip max " << Fmt("%.3f", m.lateral_slip_max_mps)
    << " m/s, mode switches " << m.mode_switches << (m.crashed ? ", CRASHED: " + m.crash_reason : std::string())
    << "</text>\n";

  // Samples within the evaluated span.
  std::vector<size_t> idx;
  for (size_t i = 0; i < rec.t_s.size(); ++i) {
    if (rec.traj_t_s[i] >= 0.0 && rec.traj_t_s[i] <= bench_case.evaluated_duration_s + 1e-9) idx.push_back(i);
  }

  // Top view, equal aspect.
  const double px = 60, py = 90, pw = 460, ph = 400;
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (size_t i : idx) {
    for (const Eigen::Vector3d* p : {&rec.p_W[i], &rec.p_ref_W[i]}) {
      xmin = std::min(xmin, p->x());
      xmax = std::max(xmax, p->x());
      ymin = std::min(ymin, p->y());
      ymax = std::max(ymax, p->y());
    }
  }
  if (idx.empty()) xmin = ymin = -1, xmax = ymax = 1;
  const double span = std::max({xmax - xmin, (ymax - ymin) * pw / ph, 1e-3}) * 1.08;
  const double cx = 0.5 * (xmin + xmax), cy = 0.5 * (ymin + ymax);
  const Axis ax{cx - span / 2, cx + span / 2, px, px + pw};
  const double yspan = span * ph / pw;
  const Axis ay{cy - yspan / 2, cy + yspan / 2, py + ph, py};
  Frame(s, px, py, pw, ph, "path from above (x, y)");
  Ticks(s, ax, true, py, py + ph, "x [m]");
  Ticks(s, ay, false, px, px + pw, "y [m]");
  {
    std::vector<std::pair<double, double>> ref;
    for (size_t i : idx) ref.emplace_back(ax(rec.p_ref_W[i].x()), ay(rec.p_ref_W[i].y()));
    AppendPolyline(s, ref, "#888", 2.0, "6,4");
    // Actual path, coloured by contact: ground blue, air orange.
    std::vector<std::pair<double, double>> seg;
    char state = idx.empty() ? 1 : rec.on_ground[idx[0]];
    for (size_t i : idx) {
      seg.emplace_back(ax(rec.p_W[i].x()), ay(rec.p_W[i].y()));
      if (rec.on_ground[i] != state) {
        AppendPolyline(s, seg, state ? "#1f77b4" : "#ff7f0e", 1.6, nullptr);
        seg.clear();
        seg.emplace_back(ax(rec.p_W[i].x()), ay(rec.p_W[i].y()));
        state = rec.on_ground[i];
      }
    }
    AppendPolyline(s, seg, state ? "#1f77b4" : "#ff7f0e", 1.6, nullptr);
  }
  // Legend.
  const double lx = px + 10, ly = py + 16;
  s << "<line x1=\"" << lx << "\" y1=\"" << ly << "\" x2=\"" << lx + 24 << "\" y2=\"" << ly
    << "\" stroke=\"#888\" stroke-width=\"2\" stroke-dasharray=\"6,4\"/><text x=\"" << lx + 30 << "\" y=\"" << ly + 4
    << "\" font-size=\"11\">reference</text>\n";
  s << "<line x1=\"" << lx << "\" y1=\"" << ly + 16 << "\" x2=\"" << lx + 24 << "\" y2=\"" << ly + 16
    << "\" stroke=\"#1f77b4\" stroke-width=\"2\"/><text x=\"" << lx + 30 << "\" y=\"" << ly + 20
    << "\" font-size=\"11\">actual, on the ground</text>\n";
  s << "<line x1=\"" << lx << "\" y1=\"" << ly + 32 << "\" x2=\"" << lx + 24 << "\" y2=\"" << ly + 32
    << "\" stroke=\"#ff7f0e\" stroke-width=\"2\"/><text x=\"" << lx + 30 << "\" y=\"" << ly + 36
    << "\" font-size=\"11\">actual, in the air</text>\n";

  // Tracking error over time.
  const double ex = 600, ey = 90, ew = 460, eh = three_d ? 250 : 400;
  const double t_end = std::max(bench_case.evaluated_duration_s, 1e-3);
  double emax = 0.0;
  for (size_t i : idx) emax = std::max(emax, (rec.p_W[i] - rec.p_ref_W[i]).norm());
  emax = std::max(emax * 1.1, 0.01);
  const Axis at{0.0, t_end, ex, ex + ew};
  const Axis ae{0.0, emax, ey + eh, ey};
  Frame(s, ex, ey, ew, eh, "tracking error |p - p_ref|");
  Ticks(s, at, true, ey, ey + eh, "trajectory time [s]");
  Ticks(s, ae, false, ex, ex + ew, "error [m]");
  // Shade the aerial reference stretches.
  for (size_t k = 0; k < idx.size();) {
    if (!rec.ref_aerial[idx[k]]) {
      ++k;
      continue;
    }
    size_t e = k;
    while (e < idx.size() && rec.ref_aerial[idx[e]]) ++e;
    const double x0 = at(rec.traj_t_s[idx[k]]), x1 = at(rec.traj_t_s[idx[e - 1]]);
    s << "<rect x=\"" << Fmt("%.1f", x0) << "\" y=\"" << ey << "\" width=\"" << Fmt("%.1f", x1 - x0) << "\" height=\""
      << eh << "\" fill=\"#ff7f0e\" fill-opacity=\"0.08\"/>\n";
    k = e;
  }
  {
    std::vector<std::pair<double, double>> err;
    for (size_t i : idx) err.emplace_back(at(rec.traj_t_s[i]), ae((rec.p_W[i] - rec.p_ref_W[i]).norm()));
    AppendPolyline(s, err, "#d62728", 1.4, nullptr);
    const double yr = ae(m.rmse_m);
    s << "<line x1=\"" << ex << "\" y1=\"" << Fmt("%.1f", yr) << "\" x2=\"" << ex + ew << "\" y2=\"" << Fmt("%.1f", yr)
      << "\" stroke=\"#d62728\" stroke-dasharray=\"3,3\"/><text x=\"" << ex + ew - 4 << "\" y=\"" << Fmt("%.1f", yr - 4)
      << "\" text-anchor=\"end\" font-size=\"11\">RMSE " << Fmt("%.3f", m.rmse_m) << " m</text>\n";
  }

  if (three_d) {
    // Height over time.
    const double zx = 600, zy = 400, zw = 460, zh = 250;
    double zmax = 0.2;
    for (size_t i : idx) zmax = std::max({zmax, rec.p_W[i].z(), rec.p_ref_W[i].z()});
    const Axis az{0.0, zmax * 1.1, zy + zh, zy};
    const Axis at2{0.0, t_end, zx, zx + zw};
    Frame(s, zx, zy, zw, zh, "height z (reference dashed)");
    Ticks(s, at2, true, zy, zy + zh, "trajectory time [s]");
    Ticks(s, az, false, zx, zx + zw, "z [m]");
    std::vector<std::pair<double, double>> zr, za;
    for (size_t i : idx) {
      zr.emplace_back(at2(rec.traj_t_s[i]), az(rec.p_ref_W[i].z()));
      za.emplace_back(at2(rec.traj_t_s[i]), az(rec.p_W[i].z()));
    }
    AppendPolyline(s, zr, "#888", 2.0, "6,4");
    AppendPolyline(s, za, "#2ca02c", 1.4, nullptr);
  }
  s << "</svg>\n";
  return s.str();
}

std::string MetricsTable(CaseId id, const Metrics* nmpc, const Metrics* cascaded) {
  const PaperFigures paper = PaperFor(id);
  std::ostringstream s;
  char line[200];
  std::snprintf(line, sizeof(line), "%-26s | %-18s | %-12s | %-12s\n", "metric", "paper", "nmpc", "cascaded");
  s << line << std::string(78, '-') << "\n";
  auto row = [&](const char* name, const std::string& p, auto get) {
    std::snprintf(line, sizeof(line), "%-26s | %-18s | %-12s | %-12s\n", name, p.c_str(),
                  nmpc ? get(*nmpc).c_str() : "-", cascaded ? get(*cascaded).c_str() : "-");
    s << line;
  };
  std::string paper_rmse = paper.nmpc_rmse_m ? Fmt("%.2f", *paper.nmpc_rmse_m) : std::string("-");
  paper_rmse += " / ";
  paper_rmse += paper.cascaded_rmse_m ? Fmt("%.2f", *paper.cascaded_rmse_m) : std::string("-");
  row("rmse_m", paper_rmse + " (n/c)", [](const Metrics& m) { return Fmt("%.3f", m.rmse_m); });
  row("max_error_m", "-", [](const Metrics& m) { return Fmt("%.3f", m.max_error_m); });
  row("lateral_slip_max_mps", "-", [](const Metrics& m) { return Fmt("%.3f", m.lateral_slip_max_mps); });
  row("mode_switches", "-", [](const Metrics& m) { return std::to_string(m.mode_switches); });
  row("crashed", "no", [](const Metrics& m) { return std::string(m.crashed ? "yes" : "no"); });
  row("solve_ms median", "-", [](const Metrics& m) { return Fmt("%.4f", m.solve_ms.median); });
  row("solve_ms p99", "-", [](const Metrics& m) { return Fmt("%.4f", m.solve_ms.p99); });
  if (id == CaseId::kLemniscate3d) {
    row("landing_bounce_m", "smooth", [](const Metrics& m) { return Fmt("%.3f", m.landing_bounce_m); });
    row("touchdown_thrust_max_mg", "smooth", [](const Metrics& m) { return Fmt("%.2f", m.touchdown_thrust_max_mg); });
  }
  std::snprintf(line, sizeof(line), "reference limits: paper %.1f m/s, %.1f m/s^2\n", paper.max_speed_mps,
                paper.max_accel_mps2);
  s << line;
  return s.str();
}

}  // namespace tabv::baseline::bench
