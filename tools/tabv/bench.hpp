#pragma once
#include <CLI/CLI.hpp>

namespace tabv::cli {
/// Adds `tabv bench <name> [args...]`, which runs build/bin/bench_<name> with the arguments (each
/// benchmark is its own program, so the tool links none of the algorithm libraries).
void register_bench_command(CLI::App& app, int* exit_code);
}  // namespace tabv::cli
