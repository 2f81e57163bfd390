#pragma once
/// The DDS introspection commands of the `tabv` tool, like `ros2 topic` / `ros2 node` / `ros2 param`:
///   tabv topic list [-t]                                  topics of the domain (with their types)
///   tabv topic echo TOPIC [--once] [--count N] [--timeout S] [--max-elements N] [--field a.b[2]] [--csv]
///   tabv topic hz TOPIC [--window N] [--duration S]       message rate, printed once per second
///   tabv topic bw TOPIC [--window N] [--duration S]       bandwidth (serialized bytes), once per second
///   tabv topic delay TOPIC [--clock auto|wall|sim]        now - header.stamp_ns, once per second
///   tabv topic pub TOPIC 'YAML' [--rate HZ] [--times N] [--once] [--qos P]   publish with the discovered type
///   tabv topic type TOPIC                                 the topic's type
///   tabv topic find TYPE                                  the topics of a type
///   tabv topic info TOPIC [-v]                            type, publishers, subscriptions (+ QoS)
///   tabv node list                                        the components of the domain
///   tabv node info NODE                                   a component's publishers and subscriptions
///   tabv param list NODE | get NODE NAME                  a component's params (value, unit, range)
///   tabv interface show TYPE                              a type as IDL
///   tabv bag record [-o FILE] [-a | TOPIC...] [--duration S] [--foxglove]   MCAP recording (JSON messages)
///   tabv bag info FILE                                    duration, topics, types, message counts
///   tabv bag play FILE [--rate R] [--loop] [--topics T...]   republish with the recorded types and QoS
///   tabv bag foxglove FILE [-o OUT] [--tf-from TOPIC]     a copy with Foxglove's 3-D schemas added
/// Every subcommand has --help; those on the domain `--domain N` (default: $TABV_DOMAIN_ID, else 0)
/// and `--wait S` (discovery window, default 1 s). The tools read any topic without generated code (XTypes type
/// discovery). Topics are shown by their tabv names ("/ping" for the DDS topic "rt/ping").
/// echo, hz, bw, delay and bag record read with a KEEP_ALL history of up to `--max-queued` samples
/// and report lost samples (sample-lost, sample-rejected statuses) on stderr, with exit status 1.
#include <CLI/CLI.hpp>

#include <iosfwd>
#include <string>
#include <vector>

namespace tabv::introspect {

/// Adds the `topic` (list, echo, hz, bw, delay, pub, type, find, info), `bag` (record, info, play, foxglove),
/// `node` (list, info), `param` (list, get) and `interface` (show) subcommands to `app`. When one
/// of them runs, its exit code is written to *exit_code (0 ok; 1 runtime failure: samples lost, no
/// sample within echo's --timeout or the statistics' --duration; 2 bad input: an unknown topic
/// (no publisher within --wait), node, param or type, a value that does not fit the type, an
/// unreadable MCAP file, a bad option). Output goes to std::cout, errors to std::cerr.
void register_commands(CLI::App& app, int* exit_code);

/// Same, writing to `out` and `err` (which must outlive `app`), e.g. string streams in tests.
void register_commands(CLI::App& app, int* exit_code, std::ostream& out, std::ostream& err);

/// Parses `args` (without the program name) with `app` and returns the exit code: *exit_code as
/// set by the command that ran, 0 after --help, 2 for a usage error that CLI11 detected (its
/// message goes to `err`). A convenience for main() and tests.
int parse_and_run(CLI::App& app, std::vector<std::string> args, const int* exit_code, std::ostream& out,
                  std::ostream& err);

}  // namespace tabv::introspect
