#pragma once
#include <CLI/CLI.hpp>

namespace tabv::cli {
/// Adds `tabv params` (a component's declared params without running a graph); its exit code goes
/// to *exit_code.
void register_params_command(CLI::App& app, int* exit_code);
}  // namespace tabv::cli
