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
};

struct HzOptions : CommonOptions {
  std::string topic;
  std::size_t window = 10000;
  double duration_s = 0.0;  // 0: until interrupted
};

struct InfoOptions : CommonOptions {
  std::string topic;
  bool verbose = false;
};

struct RecordOptions : CommonOptions {
  std::string output;  // "": tabv_YYYY-MM-DD-HH-MM-SS.mcap
  bool all = false;
  std::vector<std::string> topics;
  double duration_s = 0.0;  // 0: until interrupted
  std::size_t chunk_size_bytes = 1 << 20;
  int32_t max_queued = 20000;  // samples a topic's reader queues before it rejects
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
int topic_hz(const HzOptions& options, Streams s);
int topic_info(const InfoOptions& options, Streams s);
int node_list(const CommonOptions& options, Streams s);
int bag_record(const RecordOptions& options, Streams s);
int bag_info(const BagInfoOptions& options, Streams s);
int bag_play(const PlayOptions& options, Streams s);

}  // namespace tabv::introspect
