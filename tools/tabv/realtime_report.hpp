#pragma once
// `tabv run --realtime`'s report of the loops' rates (tabv::RealtimeReport): the text at the end of
// the run and the `realtime` object of --json.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "tabv/runtime/graph.hpp"

namespace tabv::cli {

/// Prints one line per loop (declared loops with their verdict, then the timers), the sim clock's
/// lag and the run's verdict.
void print_realtime_report(const RealtimeReport& report, std::FILE* out);

/// The `realtime` object of --json; {"applicable": false} when `report.measured` is false.
nlohmann::json realtime_json(const RealtimeReport& report);

}  // namespace tabv::cli
