// Command-line wiring (CLI11) of the introspection commands; the work is in topic_commands.cpp.
#include "tabv/introspect/commands.hpp"

#include <algorithm>
#include <iostream>
#include <memory>

#include "commands_impl.hpp"

namespace tabv::introspect {

namespace {

void add_common_options(CLI::App* cmd, CommonOptions& o) {
  cmd->add_option("--domain", o.domain, "DDS domain id (default: $TABV_DOMAIN_ID, else 0)")->check(CLI::Range(0, 232));
  cmd->add_option("--wait", o.wait_s, "Discovery window in seconds")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
}

void add_max_queued(CLI::App* cmd, int32_t& max_queued) {
  cmd->add_option("--max-queued", max_queued,
                  "Samples the reader may queue while the command is behind; beyond, they are rejected (lost on "
                  "best-effort topics, reported, exit 1)")
      ->capture_default_str();
}

/// The topic argument and options of the statistics commands (hz, bw, delay).
void add_window_options(CLI::App* cmd, WindowOptions& o, const char* window_help) {
  cmd->add_option("topic", o.topic, "Topic name, e.g. /odom")->required();
  add_common_options(cmd, o);
  cmd->add_option("-w,--window", o.window, window_help)->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--duration", o.duration_s, "Stop after S seconds")->check(CLI::PositiveNumber);
  add_max_queued(cmd, o.max_queued);
}

/// The options of the Foxglove conversion (bag foxglove, bag record --foxglove).
void add_conversion_options(CLI::App* cmd, FoxgloveConversion& c, const char* tf_default) {
  cmd->add_option(
      "--tf-from", c.tf_from,
      std::string("Odometry topic whose pose becomes the transform world -> body (default: ") + tf_default + ")");
  cmd->add_option("--body-frame", c.body_frame, "Child frame of that transform")->capture_default_str();
  cmd->add_option("--trajectory-step", c.trajectory_step_s, "Seconds between the points of the trajectory's line")
      ->capture_default_str();
  cmd->add_option("--occupancy-period", c.occupancy_period_s,
                  "Seconds of stamps between the occupancy maps drawn (each about 3 MB of cubes); 0: every map")
      ->capture_default_str();
}

/// Sets the callback of `cmd`: runs `run(*options, streams)` and stores its exit code.
template <class Options, class Run>
void on_run(CLI::App* cmd, std::shared_ptr<Options> options, Run run, int* exit_code, std::ostream& out,
            std::ostream& err) {
  cmd->callback([options, run, exit_code, &out, &err] { *exit_code = run(*options, Streams{out, err}); });
}

}  // namespace

void register_commands(CLI::App& app, int* exit_code) { register_commands(app, exit_code, std::cout, std::cerr); }

void register_commands(CLI::App& app, int* exit_code, std::ostream& out, std::ostream& err) {
  CLI::App* topic = app.add_subcommand("topic", "Inspect the topics of a DDS domain");
  topic->require_subcommand(1);

  {
    auto o = std::make_shared<ListOptions>();
    CLI::App* cmd = topic->add_subcommand("list", "List the topics of the domain");
    add_common_options(cmd, *o);
    cmd->add_flag("-t,--show-types", o->show_types, "Also print the type of each topic");
    on_run(cmd, o, topic_list, exit_code, out, err);
  }
  {
    auto o = std::make_shared<EchoOptions>();
    CLI::App* cmd = topic->add_subcommand("echo", "Print the samples of a topic; exit 1 if samples were lost");
    cmd->add_option("topic", o->topic, "Topic name, e.g. /odom")->required();
    add_common_options(cmd, *o);
    cmd->add_flag("--once", o->once, "Print one sample and exit");
    cmd->add_option("--count", o->count, "Print N samples and exit")->check(CLI::PositiveNumber);
    cmd->add_option("--timeout", o->timeout_s, "Stop after S seconds (exit 1 if --once/--count are not met)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--max-elements", o->max_elements,
                    "Print at most N elements of a sequence or array, then '... (total)'; 0 prints all")
        ->capture_default_str();
    cmd->add_option("--field", o->field, "Print only this member, e.g. position.x, samples[2], header");
    cmd->add_flag("--csv", o->csv, "One line of comma-separated values per sample (all elements)");
    add_max_queued(cmd, o->max_queued);
    on_run(cmd, o, topic_echo, exit_code, out, err);
  }
  {
    auto o = std::make_shared<WindowOptions>();
    o->window = 10000;
    CLI::App* cmd =
        topic->add_subcommand("hz", "Print the message rate of a topic once per second; exit 1 if samples were lost");
    add_window_options(cmd, *o, "Number of intervals the statistics use");
    on_run(cmd, o, topic_hz, exit_code, out, err);
  }
  {
    auto o = std::make_shared<WindowOptions>();
    CLI::App* cmd = topic->add_subcommand(
        "bw", "Print the bandwidth of a topic (serialized bytes) once per second; exit 1 if samples were lost");
    add_window_options(cmd, *o, "Number of messages the statistics use");
    on_run(cmd, o, topic_bw, exit_code, out, err);
  }
  {
    auto o = std::make_shared<DelayOptions>();
    o->window = 10000;
    CLI::App* cmd = topic->add_subcommand(
        "delay",
        "Print the delay from header.stamp_ns to the arrival once per second, on the wall clock or the domain's "
        "sim clock (/clock); exit 1 if samples were lost");
    add_window_options(cmd, *o, "Number of messages the statistics use");
    cmd->add_option("--clock", o->clock, "auto (sim if /clock has a publisher), wall or sim")->capture_default_str();
    on_run(cmd, o, topic_delay, exit_code, out, err);
  }
  {
    auto o = std::make_shared<PubOptions>();
    CLI::App* cmd = topic->add_subcommand(
        "pub", "Publish a message on a topic, with the type of the topic's publishers or subscriptions");
    cmd->add_option("topic", o->topic, "Topic name, e.g. /goal")->required();
    cmd->add_option("values", o->values, "The message's fields in YAML, e.g. '{seq: 3, position: {x: 1.5}}'")
        ->required();
    add_common_options(cmd, *o);
    cmd->add_option("-r,--rate", o->rate_hz, "Publishing rate in Hz")->capture_default_str();
    cmd->add_option("-t,--times", o->times, "Publish N times, then exit (0: until Ctrl-C)")->capture_default_str();
    cmd->add_flag("--once", o->once, "Publish once, then exit");
    cmd->add_option("--qos", o->qos,
                    "QoS profile: sensor, reliable or latched (default: the topic's publishers', else reliable)");
    cmd->add_option("--clock", o->clock,
                    "What an int64 field given as `now` is stamped with at each publish: auto (the sim time of /clock "
                    "if it has a publisher, else the wall clock), wall or sim")
        ->capture_default_str();
    on_run(cmd, o, topic_pub, exit_code, out, err);
  }
  {
    auto o = std::make_shared<TopicOptions>();
    CLI::App* cmd = topic->add_subcommand("type", "Print the type of a topic");
    cmd->add_option("topic", o->topic, "Topic name, e.g. /odom")->required();
    add_common_options(cmd, *o);
    on_run(cmd, o, topic_type, exit_code, out, err);
  }
  {
    auto o = std::make_shared<FindOptions>();
    CLI::App* cmd = topic->add_subcommand("find", "List the topics of a type");
    cmd->add_option("type", o->type, "Type name, e.g. tabv::msgs::Odometry")->required();
    add_common_options(cmd, *o);
    on_run(cmd, o, topic_find, exit_code, out, err);
  }
  {
    auto o = std::make_shared<InfoOptions>();
    CLI::App* cmd = topic->add_subcommand("info", "Print the type, publishers and subscriptions of a topic");
    cmd->add_option("topic", o->topic, "Topic name, e.g. /odom")->required();
    add_common_options(cmd, *o);
    cmd->add_flag("-v,--verbose", o->verbose, "Also print each endpoint's node, GID and QoS");
    on_run(cmd, o, topic_info, exit_code, out, err);
  }

  CLI::App* bag = app.add_subcommand("bag", "Record topics to MCAP files, inspect and play them back");
  bag->require_subcommand(1);
  {
    auto o = std::make_shared<RecordOptions>();
    CLI::App* cmd = bag->add_subcommand(
        "record",
        "Record topics of the domain to an MCAP file (JSON messages with a JSON Schema per type) until Ctrl-C "
        "or --duration; exit 1 if samples were lost");
    cmd->add_option("topics", o->topics, "Topics to record, e.g. /odom /imu");
    cmd->add_flag("-a,--all", o->all, "Record every topic of the domain, also those that appear later");
    cmd->add_option("-o,--output", o->output, "Output file (default: tabv_YYYY-MM-DD-HH-MM-SS.mcap)");
    cmd->add_option("--duration", o->duration_s, "Stop after S seconds");
    cmd->add_option("--chunk-size", o->chunk_size_bytes, "Bytes of messages per MCAP chunk")
        ->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 30))
        ->capture_default_str();
    cmd->add_option("--max-queued", o->max_queued,
                    "Samples a topic may queue while the recorder is behind; beyond, they are rejected (lost on "
                    "best-effort topics)")
        ->capture_default_str();
    cmd->add_flag("--foxglove", o->foxglove,
                  "Also write the pose, trajectory, clouds and occupancy as Foxglove's schemas (as `bag foxglove`)");
    add_conversion_options(cmd, o->conversion, "/odom");
    add_common_options(cmd, *o);
    on_run(cmd, o, bag_record, exit_code, out, err);
  }
  {
    auto o = std::make_shared<BagInfoOptions>();
    CLI::App* cmd = bag->add_subcommand("info", "Print an MCAP file's duration, topics, types and message counts");
    cmd->add_option("file", o->file, "MCAP file")->required();
    on_run(cmd, o, bag_info, exit_code, out, err);
  }
  {
    auto o = std::make_shared<PlayOptions>();
    CLI::App* cmd = bag->add_subcommand(
        "play", "Publish the messages of an MCAP file recorded by `tabv bag record` with their types and QoS");
    cmd->add_option("file", o->file, "MCAP file")->required();
    cmd->add_option("-r,--rate", o->rate, "Speed factor of the replay")->capture_default_str();
    cmd->add_flag("-l,--loop", o->loop, "Play again from the start at the end");
    cmd->add_option("--topics", o->topics, "Play only these topics");
    add_common_options(cmd, *o);
    on_run(cmd, o, bag_play, exit_code, out, err);
  }

  {
    auto o = std::make_shared<BagFoxgloveOptions>();
    CLI::App* cmd = bag->add_subcommand(
        "foxglove",
        "Copy an MCAP file of `tabv bag record` with the vehicle pose, the trajectory, the clouds and the occupancy "
        "added as Foxglove's schemas (PoseInFrame, FrameTransform, SceneUpdate, PointCloud) for its 3-D panel");
    cmd->add_option("file", o->file, "MCAP file")->required();
    cmd->add_option("-o,--output", o->output, "Output file (default: FILE without .mcap + .foxglove.mcap)");
    add_conversion_options(cmd, o->conversion, "/odom, else /sim/ground_truth, else the first Odometry topic");
    on_run(cmd, o, bag_foxglove, exit_code, out, err);
  }

  CLI::App* node = app.add_subcommand("node", "Inspect the components of a DDS domain");
  node->require_subcommand(1);
  {
    auto o = std::make_shared<CommonOptions>();
    CLI::App* cmd = node->add_subcommand("list", "List the components of the domain");
    add_common_options(cmd, *o);
    on_run(cmd, o, node_list, exit_code, out, err);
  }
  {
    auto o = std::make_shared<NodeOptions>();
    CLI::App* cmd = node->add_subcommand("info", "Print the publishers and subscriptions of a component");
    cmd->add_option("node", o->node, "Component name, e.g. /talker")->required();
    add_common_options(cmd, *o);
    on_run(cmd, o, node_info, exit_code, out, err);
  }

  CLI::App* param = app.add_subcommand(
      "param", "Inspect the params of running components (what each publishes on <component>/params)");
  param->require_subcommand(1);
  {
    auto o = std::make_shared<ParamOptions>();
    CLI::App* cmd = param->add_subcommand("list", "List a component's params with their values, units and ranges");
    cmd->add_option("node", o->node, "Component name, e.g. /talker")->required();
    add_common_options(cmd, *o);
    on_run(cmd, o, param_list, exit_code, out, err);
  }
  {
    auto o = std::make_shared<ParamOptions>();
    CLI::App* cmd = param->add_subcommand("get", "Print one param of a component: value, unit, range, doc");
    cmd->add_option("node", o->node, "Component name, e.g. /talker")->required();
    cmd->add_option("name", o->name, "Param name, e.g. rate_hz")->required();
    add_common_options(cmd, *o);
    on_run(cmd, o, param_get, exit_code, out, err);
  }

  CLI::App* interface = app.add_subcommand("interface", "Show message types");
  interface->require_subcommand(1);
  {
    auto o = std::make_shared<InterfaceOptions>();
    CLI::App* cmd = interface->add_subcommand(
        "show", "Print a type as IDL: a tabv message, or any type a publisher or subscription of the domain announces");
    cmd->add_option("type", o->type, "Type name, e.g. tabv::msgs::Odometry")->required();
    add_common_options(cmd, *o);
    on_run(cmd, o, interface_show, exit_code, out, err);
  }
}

int parse_and_run(CLI::App& app, std::vector<std::string> args, const int* exit_code, std::ostream& out,
                  std::ostream& err) {
  std::reverse(args.begin(), args.end());  // CLI11 expects the arguments reversed
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e, out, err);
    return rc == 0 ? 0 : 2;
  }
  return *exit_code;
}

}  // namespace tabv::introspect
