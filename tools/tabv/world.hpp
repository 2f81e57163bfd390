#pragma once
#include <CLI/CLI.hpp>

namespace tabv::cli {
/// Adds `tabv world FILE [--seed S] --json` (a world file's instantiated obstacles).
void register_world_command(CLI::App& app, int* exit_code);
}  // namespace tabv::cli
