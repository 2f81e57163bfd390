#pragma once
/// The DDS introspection commands of the `tabv` tool, like `ros2 topic` / `ros2 node`:
///   tabv topic list [-t]                                  topics of the domain (with their types)
///   tabv topic echo TOPIC [--once] [--count N] [--timeout S] [--max-elements N]
///   tabv topic hz TOPIC [--window N] [--duration S]       message rate, printed once per second
///   tabv topic info TOPIC [-v]                            type, publishers, subscriptions (+ QoS)
///   tabv node list                                        the components of the domain
///   tabv bag record [-o FILE] [-a | TOPIC...] [--duration S]   MCAP recording (JSON messages)
///   tabv bag info FILE                                    duration, topics, types, message counts
///   tabv bag play FILE [--rate R] [--loop] [--topics T...]   republish with the recorded types and QoS
/// Every subcommand has --help; those on the domain `--domain N` (default: $TABV_DOMAIN_ID, else 0)
/// and `--wait S` (discovery window, default 1 s). The tools read any topic without generated code (XTypes type
/// discovery). Topics are shown by their tabv names ("/ping" for the DDS topic "rt/ping").
#include <CLI/CLI.hpp>

#include <iosfwd>
#include <string>
#include <vector>

namespace tabv::introspect {

/// Adds the `topic` (list, echo, hz, info), `bag` (record, info, play) and `node` (list) subcommands
/// to `app`. When one of them
/// runs, its exit code is written to *exit_code (0 ok, 1 runtime failure such as topic not found
/// within the discovery window or samples lost while recording, 2 usage error such as an unknown
/// topic to record or an unreadable MCAP file). Output goes to std::cout, errors to std::cerr.
void register_commands(CLI::App& app, int* exit_code);

/// Same, writing to `out` and `err` (which must outlive `app`), e.g. string streams in tests.
void register_commands(CLI::App& app, int* exit_code, std::ostream& out, std::ostream& err);

/// Parses `args` (without the program name) with `app` and returns the exit code: *exit_code as
/// set by the command that ran, 0 after --help, 2 for a usage error that CLI11 detected (its
/// message goes to `err`). A convenience for main() and tests.
int parse_and_run(CLI::App& app, std::vector<std::string> args, const int* exit_code, std::ostream& out,
                  std::ostream& err);

}  // namespace tabv::introspect
