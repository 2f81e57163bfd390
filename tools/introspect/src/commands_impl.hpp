#pragma once
/// The introspection commands behind the CLI of commands.cpp, one function each. They return the
/// exit code (0 ok, 1 runtime failure, 2 usage error) and write results to `out`, errors to `err`.
#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace tabv::introspect {

struct Streams {
  std::ostream& out;
  std::ostream& err;
};

/// The samples a reader may queue by default while its command is behind (`--max-queued`).
inline constexpr int32_t kDefaultMaxQueued = 20000;

struct CommonOptions {
  int domain = -1;      // -1: $TABV_DOMAIN_ID, else 0
  double wait_s = 1.0;  // discovery window
};

struct ListOptions : CommonOptions {
  bool show_types = false;
};

struct EchoOptions : CommonOptions {
  std::string topic;
  bool once = false;
  int count = 0;           // 0: unlimited
  double timeout_s = 0.0;  // 0: none
  std::size_t max_elements = 8;
  std::string field;  // "": the whole sample; else a member path "a.b[2].c"
  bool csv = false;   // one line of comma-separated values per sample
  int32_t max_queued = kDefaultMaxQueued;
};

/// `topic type` (and the base of the other one-topic commands).
struct TopicOptions : CommonOptions {
  std::string topic;
};

struct FindOptions : CommonOptions {
  std::string type;
};

/// `topic hz`, `topic bw` and `topic delay`: statistics over a window of messages (hz: of
/// intervals), printed once per second.
struct WindowOptions : CommonOptions {
  std::string topic;
  std::size_t window = 100;
  double duration_s = 0.0;  // 0: until interrupted
  int32_t max_queued = kDefaultMaxQueued;
};

struct DelayOptions : WindowOptions {
  std::string clock = "auto";  // "wall", "sim" (the domain's /clock), "auto": sim if /clock has a publisher
};

struct PubOptions : CommonOptions {
  std::string topic;
  std::string values;  // YAML (or JSON) of the message's fields
  double rate_hz = 1.0;
  int times = 0;  // 0: until interrupted
  bool once = false;
  std::string qos;  // "": like the topic's publishers (else reliable); or a QosProfile name
  std::string clock =
      "auto";  // what a value `now` stamps: "wall", "sim" (/clock), "auto": sim if /clock has a publisher
};

struct NodeOptions : CommonOptions {
  std::string node;
};

struct ParamOptions : NodeOptions {
  std::string name;  // param get: the param
};

struct InterfaceOptions : CommonOptions {
  std::string type;
};

struct InfoOptions : CommonOptions {
  std::string topic;
  bool verbose = false;
};

/// How `bag foxglove` and `bag record --foxglove` convert (tabv/introspect/foxglove.hpp).
struct FoxgloveConversion {
  std::string tf_from;  // the Odometry topic of the world -> body transform; "": /odom (foxglove: the file's choice)
  std::string body_frame = "body";
  double trajectory_step_s = 0.05;
  double occupancy_period_s = 1.0;
};

struct RecordOptions : CommonOptions {
  std::string output;  // "": tabv_YYYY-MM-DD-HH-MM-SS.mcap
  bool all = false;
  std::vector<std::string> topics;
  double duration_s = 0.0;  // 0: until interrupted
  std::size_t chunk_size_bytes = 1 << 20;
  int32_t max_queued = kDefaultMaxQueued;  // samples a topic's reader queues before it rejects
  bool foxglove = false;                   // also write the Foxglove channels
  FoxgloveConversion conversion;
};

struct BagFoxgloveOptions {
  std::string file;
  std::string output;  // "": FILE without .mcap + ".foxglove.mcap"
  FoxgloveConversion conversion;
};

struct BagInfoOptions {
  std::string file;
};

struct PlayOptions : CommonOptions {
  std::string file;
  double rate = 1.0;
  bool loop = false;
  std::vector<std::string> topics;  // empty: every channel
};

int topic_list(const ListOptions& options, Streams s);
int topic_echo(const EchoOptions& options, Streams s);
int topic_hz(const WindowOptions& options, Streams s);
int topic_info(const InfoOptions& options, Streams s);
int topic_type(const TopicOptions& options, Streams s);
int topic_find(const FindOptions& options, Streams s);
int topic_bw(const WindowOptions& options, Streams s);
int topic_delay(const DelayOptions& options, Streams s);
int topic_pub(const PubOptions& options, Streams s);
int node_list(const CommonOptions& options, Streams s);
int node_info(const NodeOptions& options, Streams s);
int param_list(const ParamOptions& options, Streams s);
int param_get(const ParamOptions& options, Streams s);
int interface_show(const InterfaceOptions& options, Streams s);
int bag_record(const RecordOptions& options, Streams s);
int bag_info(const BagInfoOptions& options, Streams s);
int bag_play(const PlayOptions& options, Streams s);
int bag_foxglove(const BagFoxgloveOptions& options, Streams s);

}  // namespace tabv::introspect
