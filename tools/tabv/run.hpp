#pragma once
#include <CLI/CLI.hpp>

namespace tabv::cli {
/// Adds `tabv run`; when it runs, its exit code goes to *exit_code.
void register_run_command(CLI::App& app, int* exit_code);
}  // namespace tabv::cli
