#pragma once
/// The run in Foxglove's 3-D panel: tabv messages, as `tabv bag record` writes them (JSON, see
/// sample_json.hpp), converted to Foxglove's well-known schemas (https://docs.foxglove.dev/docs/
/// sdk/schemas), JSON-encoded with a JSON Schema each (schema encoding "jsonschema"). What `tabv
/// bag foxglove` and `tabv bag record --foxglove` write beside the raw messages. No DDS here.
///
/// | source type            | output topic            | schema                  | what                          |
/// |------------------------|-------------------------|-------------------------|-------------------------------|
/// | tabv::msgs::Odometry   | /foxglove<topic>        | foxglove.PoseInFrame    | p_W, q_WB in header.frame_id  |
/// | (the --tf-from topic)  | /foxglove/tf            | foxglove.FrameTransform | world -> body from that pose  |
/// | tabv::msgs::Trajectory | /foxglove<topic>        | foxglove.SceneUpdate    | one line strip, coloured by mode |
/// | tabv::msgs::PointCloud | /foxglove<topic>        | foxglove.PointCloud     | the finite points, float32 xyz |
/// | tabv::msgs::OccupancyMap | /foxglove<topic>      | foxglove.SceneUpdate    | one cube per occupied leaf    |
///
/// Times: every Foxglove `timestamp` is the source's header.stamp_ns (the clock the graph runs on:
/// sim time in sim-time graphs), so that poses, transforms and clouds line up; the MCAP log and
/// publish times are the source message's.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "tabv/config/error.hpp"
#include "tabv/introspect/mcap.hpp"

namespace tabv::introspect::foxglove {

/// A source message or file that cannot be converted (a missing or mistyped field, not an OctoMap
/// stream, no topic to convert): bad input. The message names the topic and the field.
class InputError : public Error {
 public:
  using Error::Error;
};

inline constexpr const char* kPoseInFrame = "foxglove.PoseInFrame";
inline constexpr const char* kFrameTransform = "foxglove.FrameTransform";
inline constexpr const char* kSceneUpdate = "foxglove.SceneUpdate";
inline constexpr const char* kPointCloud = "foxglove.PointCloud";

/// The JSON Schema of one of the four schemas above ("title" is its name). Throws Error for another name.
const std::string& json_schema(std::string_view schema_name);

struct Options {
  /// The Odometry topic whose pose is also written as the transform header.frame_id -> body_frame;
  /// empty: none (convert_file: /odom if the input has it, else /sim/ground_truth, else the first).
  std::string tf_topic;
  std::string body_frame = "body";
  /// The trajectory's line samples each piece at ceil(duration_s / step) equal intervals, both ends included.
  double trajectory_step_s = 0.05;
  /// An occupancy map is converted when its stamp is this much after the last converted one's (the
  /// first always): about 3 MB of cubes each for the forest run. 0: every map.
  double occupancy_period_s = 1.0;
  /// Output topics are this prefix + the source topic (and prefix + "/tf").
  std::string prefix = "/foxglove";
};

/// The JSON text of each conversion, from the source message's JSON object. Throw InputError naming
/// the member that is missing or of the wrong type.
std::string pose_in_frame(const std::string& odometry_json);
std::string frame_transform(const std::string& odometry_json, const std::string& child_frame_id);
std::string trajectory_scene(const std::string& trajectory_json, double step_s);
std::string point_cloud(const std::string& cloud_json);
std::string occupancy_scene(const std::string& occupancy_json);

/// One occupied leaf of an OctoMap binary stream: its centre and edge length (a pruned leaf holds
/// 8^k voxels of the finest resolution).
struct Cube {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double size_m = 0.0;
};

/// The occupied leaves of an OctoMap binary stream (octomap::OcTree::writeBinaryData: two bytes per
/// inner node, two bits per child, depth first; a tree of depth 16 centred on the origin) at
/// `resolution_m`, in stream order. Throws InputError for a stream that ends early, has bytes after
/// its tree or nests deeper than 16 levels.
std::vector<Cube> occupied_cubes(const uint8_t* data, std::size_t size, double resolution_m);

/// Writes the Foxglove channels of the sources it is told about into an MCAP file: each output's
/// schema once, its channel when its source is added, and per source message the converted ones
/// with the source's times. Used by `tabv bag foxglove` (file to file) and `bag record --foxglove`.
class ChannelWriter {
 public:
  ChannelWriter(mcap::Writer& writer, Options options);
  ~ChannelWriter();
  ChannelWriter(const ChannelWriter&) = delete;
  ChannelWriter& operator=(const ChannelWriter&) = delete;

  /// Declares the source channel `topic` of DDS type `type_name`; false (nothing written) when the
  /// type is none of those converted.
  bool add_source(const std::string& topic, const std::string& type_name);
  /// Converts one message of a source added before (else does nothing) and writes the results.
  /// Throws InputError (naming the topic) for a message that does not convert.
  void write(const std::string& topic, const std::string& json, uint64_t log_time, uint64_t publish_time);
  /// The output topics so far, with their schema names.
  std::map<std::string, std::string> outputs() const;
  uint64_t messages_written() const { return written_; }

 private:
  struct Output;
  struct Source;
  uint16_t channel_for(const std::string& topic, const char* schema_name, const std::string& source_topic);

  mcap::Writer& writer_;
  Options options_;
  std::map<std::string, uint16_t> schema_ids_;
  std::map<std::string, std::unique_ptr<Output>> outputs_;  // by output topic
  std::map<std::string, std::unique_ptr<Source>> sources_;  // by source topic
  uint64_t written_ = 0;
};

struct ConvertSummary {
  uint64_t raw_messages = 0;                   ///< copied as they were
  uint64_t foxglove_messages = 0;              ///< written by the conversion
  std::map<std::string, std::string> outputs;  ///< output topic -> schema name
};

/// Copies the MCAP file `in` (as `tabv bag record` writes it) to `out` with the Foxglove channels
/// added. Throws mcap::FormatError for an unreadable or truncated input, InputError when it has
/// no topic to convert, already has an output topic, has no Odometry channel options.tf_topic
/// (when given), or a message does not convert; Error for I/O. On an exception no output file is left.
ConvertSummary convert_file(const std::string& in, const std::string& out, const Options& options);

}  // namespace tabv::introspect::foxglove
