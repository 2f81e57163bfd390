// The heading-goals case of the paper's Fig. 5 (see tabv/bench/heading_goals.hpp).
#include "tabv/bench/heading_goals.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "tabv/config/error.hpp"
#include "tabv/mission/goal_sequencer.hpp"

#ifndef TABV_SOURCE_DIR
#define TABV_SOURCE_DIR "."
#endif

namespace tabv::bench {
namespace {

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

}  // namespace

HeadingGoalsResult run_heading_goals(const HeadingGoalsOptions& options) {
  if (options.planner != "proposed" && options.planner != "previous") {
    throw Error("bench control: --planner '" + options.planner + "': must be 'proposed' or 'previous'");
  }
  HeadingGoalsResult r;
  r.options = options;
  const std::string graph_file =
      options.graph_file.empty() ? std::string(TABV_SOURCE_DIR) + "/config/heading_goals.yaml" : options.graph_file;
  // The goals are passed to the mission component as a path, so that the SVG draws the same ones.
  const std::string goals_file = options.goals_file.empty()
                                     ? std::string(TABV_SOURCE_DIR) + "/config/goals/heading_goals.yaml"
                                     : options.goals_file;
  for (const mission::GoalSpec& g : mission::load_goal_file(goals_file).goals) {
    r.goals.push_back({g.position_m, g.heading_rad.value_or(std::nan(""))});
  }

  NavigationOptions nav;
  nav.graph_file = graph_file;
  nav.goals_file = goals_file;
  nav.planner = options.planner;
  nav.seed = options.seed;
  nav.max_sim_time_s = options.max_sim_time_s;
  nav.max_wall_time_s = options.max_wall_time_s;
  r.run = run_navigation(nav);

  r.goals_total = r.run.goals_total > 0 ? r.run.goals_total : static_cast<int>(r.goals.size());
  for (const PathSample& s : r.run.path) {
    r.max_tilt_rad = std::max(r.max_tilt_rad, s.tilt_rad);
    if (s.aerial) continue;  // the wheels' constraint holds on the ground only
    r.max_lateral_slip_mps = std::max(r.max_lateral_slip_mps, std::abs(s.lateral_slip_mps));
    r.max_heading_rate_radps = std::max(r.max_heading_rate_radps, std::abs(s.heading_rate_radps));
  }
  r.crashed = r.run.collisions > 0 || r.max_tilt_rad > options.crash_tilt_rad;
  return r;
}

nlohmann::json to_json(const HeadingGoalsResult& r) {
  nlohmann::json j;
  j["case"] = "heading-goals";
  j["planner"] = r.options.planner;
  j["seed"] = r.options.seed;
  j["goals_reached"] = r.run.goals_reached;
  j["goals_total"] = r.goals_total;
  j["max_lateral_slip_mps"] = r.max_lateral_slip_mps;
  j["max_heading_rate_radps"] = r.max_heading_rate_radps;
  j["max_tilt_rad"] = r.max_tilt_rad;
  j["crashed"] = r.crashed;
  j["lockstep_timeouts"] = r.run.lockstep_timeouts;
  nlohmann::json goals = nlohmann::json::array();
  for (const HeadingGoal& g : r.goals) {
    goals.push_back({{"position_m", {g.p_W.x(), g.p_W.y(), g.p_W.z()}}, {"heading_rad", g.heading_rad}});
  }
  j["goals"] = goals;
  j["run"] = to_json(r.run);
  j["notes"] =
      "max_lateral_slip_mps and max_heading_rate_radps are over the ground truth at 20 Hz while in ground "
      "contact (|v . y_B| and |w_z in W|); crashed = a simulator collision or a tilt above " +
      fmt("%.2f rad", r.options.crash_tilt_rad);
  return j;
}

std::string heading_goals_svg(const HeadingGoalsResult& r) {
  // Extent: path, trajectories and goals, with a margin.
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  auto grow = [&](double x, double y) {
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  };
  for (const PathSample& s : r.run.path) grow(s.p_W.x(), s.p_W.y());
  for (const PlannedTrajectory& t : r.run.trajectories)
    for (const Eigen::Vector3d& p : t.points) grow(p.x(), p.y());
  for (const HeadingGoal& g : r.goals) grow(g.p_W.x(), g.p_W.y());
  x0 -= 1.0, x1 += 1.0, y0 -= 1.0, y1 += 1.0;
  const double scale = 560.0 / std::max(x1 - x0, y1 - y0);
  const double w = (x1 - x0) * scale + 40, h = (y1 - y0) * scale + 90;
  auto X = [&](double x) { return 20.0 + (x - x0) * scale; };
  auto Y = [&](double y) { return 20.0 + (y1 - y) * scale; };
  auto arrow = [&](double x, double y, double psi, double len, const char* color, double width) {
    const double ex = x + len * std::cos(psi), ey = y + len * std::sin(psi);
    const double a = 0.35, hl = 0.35 * len;
    std::ostringstream s;
    s << "<line x1=\"" << X(x) << "\" y1=\"" << Y(y) << "\" x2=\"" << X(ex) << "\" y2=\"" << Y(ey) << "\" stroke=\""
      << color << "\" stroke-width=\"" << width << "\"/>";
    s << "<polyline points=\"" << X(ex - hl * std::cos(psi - a)) << "," << Y(ey - hl * std::sin(psi - a)) << " "
      << X(ex) << "," << Y(ey) << " " << X(ex - hl * std::cos(psi + a)) << "," << Y(ey - hl * std::sin(psi + a))
      << "\" fill=\"none\" stroke=\"" << color << "\" stroke-width=\"" << width << "\"/>\n";
    return s.str();
  };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  // 1 m grid.
  for (double gx = std::ceil(x0); gx <= x1; gx += 1.0)
    s << "<line x1=\"" << X(gx) << "\" y1=\"" << Y(y0) << "\" x2=\"" << X(gx) << "\" y2=\"" << Y(y1)
      << "\" stroke=\"#eee\"/>";
  for (double gy = std::ceil(y0); gy <= y1; gy += 1.0)
    s << "<line x1=\"" << X(x0) << "\" y1=\"" << Y(gy) << "\" x2=\"" << X(x1) << "\" y2=\"" << Y(gy)
      << "\" stroke=\"#eee\"/>";
  s << "\n";
  for (const PlannedTrajectory& t : r.run.trajectories) {
    s << "<polyline fill=\"none\" stroke=\"#7e57c2\" stroke-width=\"1.2\" stroke-dasharray=\"5,3\" points=\"";
    for (const Eigen::Vector3d& p : t.points) s << X(p.x()) << "," << Y(p.y()) << " ";
    s << "\"/>\n";
  }
  // Driven path, each segment coloured by |lateral slip| (green 0 -> red >= 0.5 m/s).
  for (std::size_t k = 1; k < r.run.path.size(); ++k) {
    const PathSample& a = r.run.path[k - 1];
    const PathSample& b = r.run.path[k];
    const double u = std::min(1.0, std::abs(b.lateral_slip_mps) / 0.5);
    char color[16];
    std::snprintf(color, sizeof color, "#%02x%02x30", static_cast<int>(40 + 215 * u), static_cast<int>(170 * (1 - u)));
    s << "<line x1=\"" << X(a.p_W.x()) << "\" y1=\"" << Y(a.p_W.y()) << "\" x2=\"" << X(b.p_W.x()) << "\" y2=\""
      << Y(b.p_W.y()) << "\" stroke=\"" << color << "\" stroke-width=\"2.5\"/>";
  }
  s << "\n";
  double next_arrow_t = -1.0;
  for (const PathSample& p : r.run.path) {
    if (p.t_s < next_arrow_t) continue;
    next_arrow_t = p.t_s + 0.5;
    s << arrow(p.p_W.x(), p.p_W.y(), p.yaw_rad, 0.35, "#333", 1.0);
  }
  for (std::size_t k = 0; k < r.goals.size(); ++k) {
    const HeadingGoal& g = r.goals[k];
    const bool reached = static_cast<int>(k) < r.run.goals_reached;
    s << "<circle cx=\"" << X(g.p_W.x()) << "\" cy=\"" << Y(g.p_W.y()) << "\" r=\"" << 0.4 * scale
      << "\" fill=\"none\" stroke=\"" << (reached ? "#1e88e5" : "#e53935") << "\" stroke-width=\"1.5\"/>";
    if (std::isfinite(g.heading_rad)) s << arrow(g.p_W.x(), g.p_W.y(), g.heading_rad, 0.8, "#1e88e5", 2.5);
    s << "<text x=\"" << X(g.p_W.x()) + 6 << "\" y=\"" << Y(g.p_W.y()) - 6 << "\">" << k + 1 << "</text>\n";
  }
  const double ly = Y(y0) + 22;
  s << "<text x=\"20\" y=\"" << ly << "\">heading goals, " << r.options.planner << " planner (seed " << r.options.seed
    << "): " << r.run.goals_reached << "/" << r.goals_total << " goals, max lateral slip "
    << fmt("%.2f m/s, max heading rate %.2f rad/s", r.max_lateral_slip_mps, r.max_heading_rate_radps)
    << (r.crashed ? ", CRASHED" : "") << "</text>\n";
  s << "<text x=\"20\" y=\"" << ly + 18
    << "\"><tspan fill=\"#7e57c2\">- - planned</tspan>  <tspan fill=\"#28aa30\">driven (green: no slip</tspan>"
       "<tspan fill=\"#ff0030\"> .. red: 0.5 m/s sideways)</tspan>  &#8594; heading every 0.5 s  "
       "<tspan fill=\"#1e88e5\">&#9675;&#8594; goal and its heading</tspan> (1 m grid)</text>\n";
  s << "</svg>\n";
  return s.str();
}

}  // namespace tabv::bench
