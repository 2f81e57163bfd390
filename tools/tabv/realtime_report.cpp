#include "realtime_report.hpp"

#include <string>

namespace tabv::cli {

namespace {

// Short codes for JSON.
const char* verdict_code(RateVerdict v) {
  switch (v) {
    case RateVerdict::kKept:
      return "kept";
    case RateVerdict::kNotKept:
      return "not_kept";
    case RateVerdict::kNoFullWindow:
      return "no_verdict";
  }
  return "?";
}

void print_loop(const LoopReport& l, std::FILE* out) {
  const RateSummary& s = l.stats;
  const std::string name = l.component + " " + l.loop;
  std::fprintf(out, "  %-18s %-4s %8.1f Hz %8.1f Hz %8.1f Hz %6lld %9lld %6lld %9.3f ms %9.3f ms", name.c_str(),
               l.wall ? "wall" : "sim", s.nominal_hz, s.median_window_hz, s.worst_window_hz,
               static_cast<long long>(s.full_windows), static_cast<long long>(s.executions),
               static_cast<long long>(s.missed_periods), s.p99_lateness_s * 1e3, s.worst_lateness_s * 1e3);
  if (l.declared) {
    std::fprintf(out, "  %s%s%s", to_string(s.verdict), s.reason.empty() ? "" : ": ", s.reason.c_str());
  }
  std::fprintf(out, "\n");
}

}  // namespace

void print_realtime_report(const RealtimeReport& r, std::FILE* out) {
  if (!r.measured) {
    std::fprintf(out, "tabv run: realtime: not measured (sim time not paced to the wall clock)\n");
    return;
  }
  std::fprintf(out,
               "tabv run: realtime, %.1f s of wall time. A declared loop kept its rate when every complete window "
               "(1 s; 10 periods below 10 Hz) reached >= %.0f %% of its nominal rate, it missed no period and its "
               "worst lateness was < %.3g period. Lateness: from when the input a loop answers was written (a "
               "timer: from its scheduled time; on sim time, from when this process's sim clock crossed it)\n",
               r.measured_s, 100.0 * r.criteria.min_window_rate_fraction, r.criteria.max_lateness_periods);
  std::fprintf(out, "  %-18s %-4s %11s %11s %11s %6s %9s %6s %12s %12s\n", "loop", "clk", "nominal", "median",
               "worst win", "wins", "execs", "missed", "p99 late", "worst late");
  bool any_timer = false;
  for (const LoopReport& l : r.loops) {
    if (l.declared) print_loop(l, out);
    any_timer = any_timer || !l.declared;
  }
  if (any_timer) {
    std::fprintf(out, "  timers (figures only, no verdict):\n");
    for (const LoopReport& l : r.loops) {
      if (!l.declared) print_loop(l, out);
    }
  }
  if (r.sim_clock) {
    const ClockLagSummary& c = r.clock_lag;
    std::fprintf(out,
                 "  sim clock: behind the wall clock by at most %.3f ms (at sim time %.3f s), p99 %.3f ms, at the end "
                 "%.3f ms; x%.3f real time over %lld advances",
                 c.worst_lag_s * 1e3, c.worst_lag_sim_time_s, c.p99_lag_s * 1e3, c.final_lag_s * 1e3,
                 c.real_time_factor, static_cast<long long>(c.ticks));
    if (r.clock_verdict == RateVerdict::kNoFullWindow) {
      std::fprintf(out, ": no verdict (%s)\n", c.ticks == 0 ? "the clock never advanced" : "no declared loop");
    } else {
      std::fprintf(out, ": %s (worst lag %s %.3f ms, the shortest declared period)\n",
                   r.clock_verdict == RateVerdict::kKept ? "kept real time" : "did NOT keep real time",
                   r.clock_verdict == RateVerdict::kKept ? "<" : ">=", r.max_clock_lag_s * 1e3);
    }
  }
  const RateVerdict v = r.verdict();
  if (v == RateVerdict::kKept) {
    std::fprintf(out, "tabv run: realtime: every declared loop%s kept its rate\n",
                 r.sim_clock ? " and the sim clock" : "");
  } else if (v == RateVerdict::kNoFullWindow) {
    std::fprintf(out, "tabv run: realtime: no verdict (a run shorter than one window, or no declared loop)\n");
  } else {
    std::string failed;
    for (const LoopReport& l : r.loops) {
      if (l.declared && l.stats.verdict == RateVerdict::kNotKept) failed += " " + l.component + " " + l.loop + ",";
    }
    if (r.sim_clock && r.clock_verdict == RateVerdict::kNotKept) failed += " the sim clock,";
    failed.pop_back();
    std::fprintf(out, "tabv run: realtime: did NOT keep the rate:%s\n", failed.c_str());
  }
}

nlohmann::json realtime_json(const RealtimeReport& r) {
  nlohmann::json j;
  j["applicable"] = r.measured;
  if (!r.measured) return j;
  j["measured_s"] = r.measured_s;
  j["criteria"] = {{"min_window_rate_fraction", r.criteria.min_window_rate_fraction},
                   {"max_lateness_periods", r.criteria.max_lateness_periods},
                   {"missed_periods", 0}};
  j["verdict"] = verdict_code(r.verdict());
  nlohmann::json loops = nlohmann::json::array();
  for (const LoopReport& l : r.loops) {
    const RateSummary& s = l.stats;
    loops.push_back({{"component", l.component},
                     {"loop", l.loop},
                     {"declared", l.declared},
                     {"clock", l.wall ? "wall" : "sim"},
                     {"nominal_hz", s.nominal_hz},
                     {"window_s", s.window_s},
                     {"executions", s.executions},
                     {"missed_periods", s.missed_periods},
                     {"full_windows", s.full_windows},
                     {"mean_hz", s.mean_hz},
                     {"median_window_hz", s.median_window_hz},
                     {"worst_window_hz", s.worst_window_hz},
                     {"p99_lateness_s", s.p99_lateness_s},
                     {"worst_lateness_s", s.worst_lateness_s},
                     {"verdict", l.declared ? verdict_code(s.verdict) : "timer"},
                     {"reason", s.reason}});
  }
  j["loops"] = loops;
  if (r.sim_clock) {
    const ClockLagSummary& c = r.clock_lag;
    j["sim_clock"] = {{"advances", c.ticks},
                      {"worst_lag_s", c.worst_lag_s},
                      {"worst_lag_sim_time_s", c.worst_lag_sim_time_s},
                      {"p99_lag_s", c.p99_lag_s},
                      {"final_lag_s", c.final_lag_s},
                      {"real_time_factor", c.real_time_factor},
                      {"max_lag_s", r.max_clock_lag_s},
                      {"verdict", verdict_code(r.clock_verdict)}};
  }
  return j;
}

}  // namespace tabv::cli
