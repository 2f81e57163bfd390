// `tabv bag foxglove` on files written as `tabv bag record` writes them (the JSON of generated
// samples through append_json, the recorder's path), without DDS traffic. The output is read with
// the independent MCAP reader (@mcap/core, tests/bag/read_mcap.js) and each Foxglove message is
// compared with a reference computed here: the published pose, the cloud's finite points decoded
// from base64 by this file's own decoder, the trajectory polynomial evaluated term by term, and the
// occupied voxels as OctoMap itself lists them (tabv::mapping::OccupancyMap::occupied_voxels()).
#include "tabv/introspect/foxglove.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "bag/mcap_core.hpp"
#include "run_commands.hpp"
#include "tabv/introspect/commands.hpp"
#include "tabv/introspect/mcap.hpp"
#include "tabv/introspect/sample_json.hpp"
#include "tabv/introspect/sample_printer.hpp"
#include "tabv/msgs.hpp"
#if TABV_HAVE_MAPPING
#include "tabv/mapping/occupancy_map.hpp"
#endif

namespace tabv::introspect {
namespace {

using nlohmann::json;

std::string dir() {
  static const std::string d = [] {
    const std::string p = "/tmp/tabv_foxglove_test_" + std::to_string(getpid());
    std::filesystem::create_directories(p);
    return p;
  }();
  return d;
}

/// The suite's files, in one folder removed at its end.
class Foxglove : public ::testing::Test {
 protected:
  static void TearDownTestSuite() { std::filesystem::remove_all(dir()); }
};

/// An input file as `tabv bag record` writes it: a JSON Schema per type, JSON messages.
class Recording {
 public:
  explicit Recording(const std::string& path) : writer_(path, mcap::Writer::Options{}) {}
  void add(const std::string& topic, const dds_topic_descriptor_t& desc) {
    auto printer = std::make_unique<SamplePrinter>(desc);
    auto schema = schemas_.find(desc.m_typename);
    if (schema == schemas_.end()) {
      schema =
          schemas_.emplace(desc.m_typename, writer_.add_schema(desc.m_typename, "jsonschema", json_schema(*printer)))
              .first;
    }
    channels_[topic] = {writer_.add_channel(schema->second, topic, "json", {{"dds_type", desc.m_typename}}),
                        std::move(printer)};
  }
  /// Writes `sample` on `topic`; returns its JSON text.
  std::string write(const std::string& topic, const void* sample, uint64_t log_time) {
    Channel& c = channels_.at(topic);
    std::string text;
    append_json(*c.printer, sample, text);
    writer_.write_message(c.id, c.sequence++, log_time, log_time - 1000, text);
    return text;
  }
  void write_text(const std::string& topic, const std::string& text, uint64_t log_time) {
    Channel& c = channels_.at(topic);
    writer_.write_message(c.id, c.sequence++, log_time, log_time, text);
  }
  void finish() { writer_.finish(); }

 private:
  struct Channel {
    uint16_t id = 0;
    std::unique_ptr<SamplePrinter> printer;
    uint32_t sequence = 0;
  };
  mcap::Writer writer_;
  std::map<std::string, uint16_t> schemas_;
  std::map<std::string, Channel> channels_;
};

/// Base64 (RFC 4648) decoding, written here again so that the test does not trust the tool's.
std::vector<uint8_t> decode_base64(const std::string& s) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<uint8_t> out;
  uint32_t acc = 0;
  int bits = 0;
  for (const char c : s) {
    if (c == '=') break;
    const auto v = alphabet.find(c);
    EXPECT_NE(v, std::string::npos) << "not base64: " << c;
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<uint8_t>((acc >> bits) & 0xffu));
    }
  }
  return out;
}

tabv_msgs_Header header_at(int64_t stamp_ns) { return tabv_msgs_Header{stamp_ns, const_cast<char*>("world")}; }

tabv_msgs_Odometry odometry(int64_t stamp_ns, double x, double y, double z, double qw, double qx, double qy,
                            double qz) {
  tabv_msgs_Odometry m{};
  m.header.stamp_ns = stamp_ns;
  m.header.frame_id = const_cast<char*>("world");
  m.p_W = {x, y, z};
  m.q_WB = {qw, qx, qy, qz};
  m.v_W = {0.5, 0.0, 0.0};
  m.mode = tabv_msgs_MODE_TERRESTRIAL;
  return m;
}

struct Point {
  float x, y, z;
};

/// The reference polynomial of a piece: sum_k c_k t^k, term by term with std::pow.
double poly(const tabv_msgs_Vector3 (&c)[6], int axis, double t) {
  double v = 0.0;
  for (int k = 0; k < 6; ++k) {
    const double ck = axis == 0 ? c[k].x : axis == 1 ? c[k].y : c[k].z;
    v += ck * std::pow(t, k);
  }
  return v;
}

/// The messages of `topic` in the reader's output.
std::vector<json> messages_of(const json& f, const std::string& topic) { return test::check_file(f, topic); }

const json& channel_of(const json& f, const std::string& topic) {
  for (const json& c : f.at("channels")) {
    if (c.at("topic") == topic) return c;
  }
  static const json none;
  ADD_FAILURE() << "no channel '" << topic << "'";
  return none;
}

std::string schema_name_of(const json& f, const std::string& topic) {
  const json& c = channel_of(f, topic);
  if (c.is_null()) return "";
  for (const json& s : f.at("schemas")) {
    if (s.at("id") == c.at("schemaId")) return s.at("name").get<std::string>();
  }
  return "";
}

void expect_time(const json& t, int64_t ns) {
  EXPECT_EQ(t.at("sec").get<int64_t>(), ns / 1000000000) << t;
  EXPECT_EQ(t.at("nsec").get<int64_t>(), ns % 1000000000) << t;
}

TEST_F(Foxglove, ConvertedFilePassesTheIndependentReaderAndEqualsTheReferences) {
  const std::string in = dir() + "/run.mcap";
  const std::string out = dir() + "/run.foxglove.mcap";
  Recording rec(in);
  rec.add("/odom", tabv_msgs_Odometry_desc);
  rec.add("/sim/ground_truth", tabv_msgs_Odometry_desc);
  rec.add("/cloud", tabv_msgs_PointCloud_desc);
  rec.add("/trajectory", tabv_msgs_Trajectory_desc);
  rec.add("/ping", tabv_msgs_Ping_desc);

  // Two poses; the quaternion (w, x, y, z) = (0.5, 0.5, -0.5, 0.5) and a unit one off the axes.
  const double n = std::sqrt(0.9 * 0.9 + 0.1 * 0.1 + 0.3 * 0.3 + 0.2 * 0.2);
  const std::vector<tabv_msgs_Odometry> poses{
      odometry(2500000123, 1.25, -2.5, 0.75, 0.5, 0.5, -0.5, 0.5),
      odometry(2600000000, 1.5, -2.25, 0.8, 0.9 / n, 0.1 / n, -0.3 / n, 0.2 / n)};
  std::vector<std::string> odom_texts;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    odom_texts.push_back(rec.write("/odom", &poses[i], 1000000000 + i * 1000));
  }
  const tabv_msgs_Odometry truth = odometry(2500000000, -3.0, 4.0, 0.1, 1.0, 0.0, 0.0, 0.0);
  rec.write("/sim/ground_truth", &truth, 1000000500);

  // A cloud of 7 pixels: 5 points, a pixel without return (+Inf) and one without measurement (NaN).
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  float xyz[] = {0.5f, -1.25f, 2.0f, inf, inf,  inf,  3.1f, 0.2f,   -0.7f,  1e-3f, 7.5f,
                 0.0f, nan,    nan,  nan, -4.f, 2.5f, 1.f,  0.333f, 0.666f, 0.999f};
  const std::vector<Point> finite{
      {0.5f, -1.25f, 2.0f}, {3.1f, 0.2f, -0.7f}, {1e-3f, 7.5f, 0.0f}, {-4.f, 2.5f, 1.f}, {0.333f, 0.666f, 0.999f}};
  tabv_msgs_PointCloud cloud{};
  cloud.header = header_at(2550000000);
  cloud.width = 7;
  cloud.height = 1;
  cloud.xyz._length = cloud.xyz._maximum = 21;
  cloud.xyz._buffer = xyz;
  rec.write("/cloud", &cloud, 1000001000);

  // A trajectory of two pieces: terrestrial, then aerial.
  tabv_msgs_TrajectoryPiece pieces[2]{};
  const double coeffs[2][6][3] = {
      {{-8, 0, 0.1}, {1.2, 0.1, 0}, {0.3, -0.05, 0}, {-0.1, 0.02, 0}, {0.01, 0, 0}, {0, 0, 0}},
      {{-7.3, 0.06, 0.1},
       {1.0, 0.2, 0.8},
       {-0.2, 0.1, 0.5},
       {0.05, 0, -0.3},
       {0.02, 0.01, 0.04},
       {-0.003, 0.001, -0.002}}};
  const double durations[2] = {0.52, 0.23};
  for (int p = 0; p < 2; ++p) {
    pieces[p].duration_s = durations[p];
    for (int k = 0; k < 6; ++k) pieces[p].coeffs[k] = {coeffs[p][k][0], coeffs[p][k][1], coeffs[p][k][2]};
    pieces[p].mode = p == 0 ? tabv_msgs_MODE_TERRESTRIAL : tabv_msgs_MODE_AERIAL;
    pieces[p].direction = 1;
  }
  tabv_msgs_Trajectory traj{};
  traj.header = header_at(2400000000);
  traj.id = 17;
  traj.start_time_ns = 2450000000;
  traj.pieces._length = traj.pieces._maximum = 2;
  traj.pieces._buffer = pieces;
  rec.write("/trajectory", &traj, 1000000200);

  tabv_msgs_Ping ping{};
  ping.header.frame_id = const_cast<char*>("world");
  ping.text = const_cast<char*>("unconverted");
  const std::string ping_text = rec.write("/ping", &ping, 1000000300);
  rec.finish();

  const Result r = run({"bag", "foxglove", in, "-o", out, "--trajectory-step", "0.05"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("6 messages copied and 7 Foxglove messages on 5 topic(s) written to " + out), std::string::npos)
      << r.out;

  std::string why;
  if (!test::mcap_core_available(&why)) GTEST_SKIP() << why;
  const json f = test::read_with_mcap_core(out);
  ASSERT_FALSE(f.is_null());

  // The channels carry Foxglove's schema names, JSON Schemas (check_file: titled by the name).
  const std::map<std::string, std::string> expected_schemas{{"/foxglove/odom", "foxglove.PoseInFrame"},
                                                            {"/foxglove/sim/ground_truth", "foxglove.PoseInFrame"},
                                                            {"/foxglove/tf", "foxglove.FrameTransform"},
                                                            {"/foxglove/cloud", "foxglove.PointCloud"},
                                                            {"/foxglove/trajectory", "foxglove.SceneUpdate"},
                                                            {"/odom", "tabv::msgs::Odometry"},
                                                            {"/ping", "tabv::msgs::Ping"}};
  for (const auto& [topic, schema] : expected_schemas) EXPECT_EQ(schema_name_of(f, topic), schema) << topic;
  // Foxglove's own schemas accept every message (@foxglove/schemas with ajv).
  test::expect_valid_foxglove(
      out, {"/foxglove/odom", "/foxglove/sim/ground_truth", "/foxglove/tf", "/foxglove/cloud", "/foxglove/trajectory"});
  for (const json& s : f.at("schemas")) {
    const std::string name = s.at("name");
    if (name.rfind("foxglove.", 0) == 0) {
      EXPECT_EQ(s.at("encoding"), "jsonschema") << name;
    }
  }
  const json& pc_schema = [&]() -> const json& {
    for (const json& s : f.at("schemas")) {
      if (s.at("name") == "foxglove.PointCloud") return s.at("data");
    }
    return f;
  }();
  EXPECT_EQ(pc_schema.at("properties").at("data").at("contentEncoding"), "base64");

  // The raw messages are copied as they were.
  const std::vector<json> raw_odom = messages_of(f, "/odom");
  ASSERT_EQ(raw_odom.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(raw_odom[i], json::parse(odom_texts[i]));
  const std::vector<json> raw_ping = messages_of(f, "/ping");
  ASSERT_EQ(raw_ping.size(), 1u);
  EXPECT_EQ(raw_ping[0], json::parse(ping_text));

  // Poses: position and quaternion (Foxglove's x, y, z, w) as published.
  const std::vector<json> pose = messages_of(f, "/foxglove/odom");
  const std::vector<json> tf = messages_of(f, "/foxglove/tf");
  ASSERT_EQ(pose.size(), 2u);
  ASSERT_EQ(tf.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const tabv_msgs_Odometry& o = poses[i];
    expect_time(pose[i].at("timestamp"), o.header.stamp_ns);
    EXPECT_EQ(pose[i].at("frame_id"), "world");
    const json& p = pose[i].at("pose").at("position");
    const json& q = pose[i].at("pose").at("orientation");
    EXPECT_EQ(p.at("x").get<double>(), o.p_W.x);
    EXPECT_EQ(p.at("y").get<double>(), o.p_W.y);
    EXPECT_EQ(p.at("z").get<double>(), o.p_W.z);
    EXPECT_EQ(q.at("w").get<double>(), o.q_WB.w);
    EXPECT_EQ(q.at("x").get<double>(), o.q_WB.x);
    EXPECT_EQ(q.at("y").get<double>(), o.q_WB.y);
    EXPECT_EQ(q.at("z").get<double>(), o.q_WB.z);
    expect_time(tf[i].at("timestamp"), o.header.stamp_ns);
    EXPECT_EQ(tf[i].at("parent_frame_id"), "world");
    EXPECT_EQ(tf[i].at("child_frame_id"), "body");
    EXPECT_EQ(tf[i].at("translation"), p);
    EXPECT_EQ(tf[i].at("rotation"), q);
  }
  const std::vector<json> truth_pose = messages_of(f, "/foxglove/sim/ground_truth");
  ASSERT_EQ(truth_pose.size(), 1u);
  EXPECT_EQ(truth_pose[0].at("pose").at("position").at("x").get<double>(), -3.0);
  EXPECT_EQ(truth_pose[0].at("pose").at("orientation").at("w").get<double>(), 1.0);

  // The cloud: the 5 finite points, float32 little-endian x, y, z.
  const std::vector<json> pc = messages_of(f, "/foxglove/cloud");
  ASSERT_EQ(pc.size(), 1u);
  expect_time(pc[0].at("timestamp"), cloud.header.stamp_ns);
  EXPECT_EQ(pc[0].at("frame_id"), "world");
  EXPECT_EQ(pc[0].at("point_stride"), 12);
  EXPECT_EQ(pc[0].at("fields"), json::parse(R"([{"name":"x","offset":0,"type":7},{"name":"y","offset":4,"type":7},)"
                                            R"({"name":"z","offset":8,"type":7}])"));
  const std::vector<uint8_t> data = decode_base64(pc[0].at("data").get<std::string>());
  ASSERT_EQ(data.size(), finite.size() * 12);
  for (std::size_t i = 0; i < finite.size(); ++i) {
    float v[3];
    for (int a = 0; a < 3; ++a) {
      const uint8_t* b = data.data() + 12 * i + 4 * a;
      const uint32_t u = uint32_t{b[0]} | uint32_t{b[1]} << 8 | uint32_t{b[2]} << 16 | uint32_t{b[3]} << 24;
      std::memcpy(&v[a], &u, 4);
    }
    EXPECT_EQ(v[0], finite[i].x) << "point " << i;
    EXPECT_EQ(v[1], finite[i].y) << "point " << i;
    EXPECT_EQ(v[2], finite[i].z) << "point " << i;
  }

  // The trajectory: one line strip; each piece at ceil(duration / 0.05) equal intervals, both ends;
  // its points the polynomial of the piece, its colours those of the piece's mode.
  const std::vector<json> scene = messages_of(f, "/foxglove/trajectory");
  ASSERT_EQ(scene.size(), 1u);
  ASSERT_EQ(scene[0].at("entities").size(), 1u);
  const json& e = scene[0].at("entities")[0];
  EXPECT_EQ(e.at("id"), "trajectory");
  EXPECT_EQ(e.at("frame_id"), "world");
  expect_time(e.at("timestamp"), traj.header.stamp_ns);
  ASSERT_EQ(e.at("lines").size(), 1u);
  const json& line = e.at("lines")[0];
  EXPECT_EQ(line.at("type"), 0) << "LINE_STRIP";
  std::vector<std::array<double, 3>> want;
  std::vector<int> want_mode;
  for (int p = 0; p < 2; ++p) {
    const int intervals = static_cast<int>(std::ceil(durations[p] / 0.05));
    for (int j = 0; j <= intervals; ++j) {
      const double t = durations[p] * j / intervals;
      want.push_back({poly(pieces[p].coeffs, 0, t), poly(pieces[p].coeffs, 1, t), poly(pieces[p].coeffs, 2, t)});
      want_mode.push_back(p);
    }
  }
  ASSERT_EQ(line.at("points").size(), want.size());
  ASSERT_EQ(line.at("colors").size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    const json& pt = line.at("points")[i];
    EXPECT_NEAR(pt.at("x").get<double>(), want[i][0], 1e-12) << "point " << i;
    EXPECT_NEAR(pt.at("y").get<double>(), want[i][1], 1e-12) << "point " << i;
    EXPECT_NEAR(pt.at("z").get<double>(), want[i][2], 1e-12) << "point " << i;
    EXPECT_EQ(line.at("colors")[i], line.at("colors")[want_mode[i] == 0 ? 0 : want.size() - 1]) << i;
  }
  EXPECT_NE(line.at("colors").front(), line.at("colors").back()) << "terrestrial and aerial differ";
}

#if TABV_HAVE_MAPPING
/// The voxel keys (index of the finest voxel per axis) of cubes of size res * 2^k.
std::set<std::tuple<long, long, long>> voxel_keys(const json& cubes, double res) {
  std::set<std::tuple<long, long, long>> keys;
  for (const json& c : cubes) {
    const json& p = c.at("pose").at("position");
    const double size = c.at("size").at("x").get<double>();
    EXPECT_EQ(c.at("size").at("y").get<double>(), size);
    EXPECT_EQ(c.at("size").at("z").get<double>(), size);
    const long m = std::lround(size / res);
    const double x0 = p.at("x").get<double>() - 0.5 * size;
    const double y0 = p.at("y").get<double>() - 0.5 * size;
    const double z0 = p.at("z").get<double>() - 0.5 * size;
    for (long i = 0; i < m; ++i) {
      for (long j = 0; j < m; ++j) {
        for (long k = 0; k < m; ++k) {
          keys.emplace(std::lround(x0 / res + i), std::lround(y0 / res + j), std::lround(z0 / res + k));
        }
      }
    }
  }
  return keys;
}

TEST_F(Foxglove, OccupancyCubesAreTheVoxelsOctoMapHolds) {
  // A wall of hits 2 m ahead, and a 0.4 m block (2 x 2 x 2 leaves of 0.2 m, which OctoMap prunes
  // into one larger leaf once all are occupied alike).
  mapping::OccupancyMapOptions mo;
  mo.resolution_m = 0.1;
  mapping::OccupancyMap map(mo);
  std::vector<Eigen::Vector3f> hits;
  for (int j = -5; j <= 5; ++j) {
    for (int k = 0; k < 10; ++k) hits.emplace_back(2.05f, 0.1f * j + 0.05f, 0.1f * k + 0.05f);
  }
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      for (int k = 0; k < 4; ++k) hits.emplace_back(-1.55f + 0.1f * i, 1.65f + 0.1f * j, 0.05f + 0.1f * k);
    }
  }
  for (int scan = 0; scan < 3; ++scan) map.insert(Eigen::Vector3d(0.0, 0.0, 1.0), hits, {});
  std::vector<uint8_t> binary = map.to_binary();
  std::set<std::tuple<long, long, long>> reference;
  for (const Eigen::Vector3d& v : map.occupied_voxels()) {
    reference.emplace(std::lround(v.x() / 0.1 - 0.5), std::lround(v.y() / 0.1 - 0.5), std::lround(v.z() / 0.1 - 0.5));
  }
  ASSERT_GE(reference.size(), 100u);

  const std::string in = dir() + "/map.mcap";
  const std::string out = dir() + "/map.foxglove.mcap";
  {
    Recording rec(in);
    rec.add("/occupancy", tabv_msgs_OccupancyMap_desc);
    tabv_msgs_OccupancyMap m{};
    m.header = header_at(3000000000);
    m.resolution_m = 0.1;
    m.octomap_binary._length = m.octomap_binary._maximum = static_cast<uint32_t>(binary.size());
    m.octomap_binary._buffer = binary.data();
    rec.write("/occupancy", &m, 5000);
    tabv_msgs_OccupancyMap empty{};  // the empty map: a scene with no cubes
    empty.header = header_at(3100000000);
    empty.resolution_m = 0.1;
    rec.write("/occupancy", &empty, 6000);
    rec.finish();
  }
  // Every map (the default draws one per second of stamps: the second, 0.1 s later, is left out).
  const Result thinned = run({"bag", "foxglove", in, "-o", out});
  ASSERT_EQ(thinned.code, 0) << thinned.err;
  EXPECT_NE(thinned.out.find("2 messages copied and 1 Foxglove messages on 1 topic(s)"), std::string::npos)
      << thinned.out;
  std::filesystem::remove(out);
  const Result r = run({"bag", "foxglove", in, "-o", out, "--occupancy-period", "0"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::string why;
  if (!test::mcap_core_available(&why)) GTEST_SKIP() << why;
  const json f = test::read_with_mcap_core(out);
  ASSERT_FALSE(f.is_null());
  EXPECT_EQ(schema_name_of(f, "/foxglove/occupancy"), "foxglove.SceneUpdate");
  test::expect_valid_foxglove(out, {"/foxglove/occupancy"});
  const std::vector<json> scenes = messages_of(f, "/foxglove/occupancy");
  ASSERT_EQ(scenes.size(), 2u);
  const json& e = scenes[0].at("entities").at(0);
  EXPECT_EQ(e.at("id"), "occupancy");
  expect_time(e.at("timestamp"), 3000000000);
  EXPECT_EQ(voxel_keys(e.at("cubes"), 0.1), reference);
  bool pruned = false;
  for (const json& c : e.at("cubes")) pruned = pruned || c.at("size").at("x").get<double>() > 0.15;
  EXPECT_TRUE(pruned) << "the block is one pruned leaf";
  EXPECT_EQ(scenes[1].at("entities").at(0).at("cubes").size(), 0u);
  EXPECT_EQ(scenes[1].at("entities").at(0).at("id"), "occupancy") << "replaces the previous map";
}
#endif

TEST_F(Foxglove, OccupiedCubesOfHandWrittenStreams) {
  // The root with child 0 an occupied leaf (depth 1: half the tree's edge, keys 0..32767 per
  // axis) and child 7 free: one cube centred at -16384 resolutions.
  const uint8_t one[] = {0x02, 0x40};
  const std::vector<foxglove::Cube> c = foxglove::occupied_cubes(one, sizeof one, 0.5);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].x, -16384 * 0.5);
  EXPECT_EQ(c[0].y, -16384 * 0.5);
  EXPECT_EQ(c[0].z, -16384 * 0.5);
  EXPECT_EQ(c[0].size_m, 32768 * 0.5);
  // Root child 7 (the upper half of every axis: keys from 32768), then 15 levels of child 0 (the
  // lower half) down to an occupied leaf at depth 16: the voxel of key 32768 per axis.
  std::vector<uint8_t> deep;
  deep.push_back(0x00);  // root: child 7 (bits 14-15 of the second byte) has children
  deep.push_back(0xC0);
  for (int d = 1; d < 15; ++d) {
    deep.push_back(0x03);  // child 0 has children
    deep.push_back(0x00);
  }
  deep.push_back(0x02);  // depth 15: child 0 an occupied leaf of depth 16
  deep.push_back(0x00);
  const std::vector<foxglove::Cube> v = foxglove::occupied_cubes(deep.data(), deep.size(), 0.1);
  ASSERT_EQ(v.size(), 1u);
  // Its centre is OctoMap's keyToCoord(32768) = (32768 - 32768 + 0.5) * 0.1.
  EXPECT_NEAR(v[0].x, 0.05, 1e-12);
  EXPECT_NEAR(v[0].y, 0.05, 1e-12);
  EXPECT_NEAR(v[0].z, 0.05, 1e-12);
  EXPECT_NEAR(v[0].size_m, 0.1, 1e-15);

  EXPECT_TRUE(foxglove::occupied_cubes(nullptr, 0, 0.1).empty());
  const uint8_t cut[] = {0x03, 0x00, 0x01};
  EXPECT_THROW(foxglove::occupied_cubes(cut, sizeof cut, 0.1), foxglove::InputError);
  const uint8_t trailing[] = {0x01, 0x00, 0x00};
  EXPECT_THROW(foxglove::occupied_cubes(trailing, sizeof trailing, 0.1), foxglove::InputError);
  std::vector<uint8_t> too_deep;
  for (int d = 0; d < 17; ++d) {
    too_deep.push_back(0x03);
    too_deep.push_back(0x00);
  }
  EXPECT_THROW(foxglove::occupied_cubes(too_deep.data(), too_deep.size(), 0.1), foxglove::InputError);
}

TEST_F(Foxglove, BadInputExitsTwoWithOneLine) {
  const std::string good = dir() + "/good.mcap";
  {
    Recording rec(good);
    rec.add("/odom", tabv_msgs_Odometry_desc);
    for (int i = 0; i < 200; ++i) {
      const tabv_msgs_Odometry o = odometry(1000 + i, i, 0, 0, 1, 0, 0, 0);
      rec.write("/odom", &o, 10000 + i);
    }
    rec.finish();
  }
  const std::string cut = dir() + "/cut.mcap";
  std::filesystem::copy_file(good, cut, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(cut, std::filesystem::file_size(cut) / 2);
  const std::string pings = dir() + "/pings.mcap";
  {
    Recording rec(pings);
    rec.add("/ping", tabv_msgs_Ping_desc);
    tabv_msgs_Ping p{};
    rec.write("/ping", &p, 1);
    rec.finish();
  }
  const std::string malformed = dir() + "/malformed.mcap";
  {
    Recording rec(malformed);
    rec.add("/odom", tabv_msgs_Odometry_desc);
    rec.add("/occupancy", tabv_msgs_OccupancyMap_desc);
    const tabv_msgs_Odometry o = odometry(5, 1, 2, 3, 1, 0, 0, 0);
    rec.write("/odom", &o, 1);
    rec.write_text("/odom", R"({"header":{"stamp_ns":6,"frame_id":"world"},"q_WB":{"w":1,"x":0,"y":0,"z":0}})", 2);
    rec.finish();
  }
  const std::string bad_map = dir() + "/bad_map.mcap";
  {
    Recording rec(bad_map);
    rec.add("/occupancy", tabv_msgs_OccupancyMap_desc);
    uint8_t bytes[] = {0x03, 0x00, 0x02};  // ends inside the root's first child
    tabv_msgs_OccupancyMap m{};
    m.resolution_m = 0.1;
    m.octomap_binary._length = m.octomap_binary._maximum = 3;
    m.octomap_binary._buffer = bytes;
    rec.write("/occupancy", &m, 1);
    rec.finish();
  }
  const std::string out = dir() + "/bad_out.mcap";
  struct Case {
    std::vector<std::string> args;
    std::string err_start;
  };
  for (const Case& c : std::vector<Case>{
           {{dir() + "/nope.mcap"}, "tabv bag foxglove: " + dir() + "/nope.mcap: cannot open"},
           {{cut}, "tabv bag foxglove: " + cut + ": truncated"},
           {{pings},
            "tabv bag foxglove: " + pings +
                ": no topic to convert (none of type tabv::msgs::Odometry, Trajectory, PointCloud or OccupancyMap; "
                "topics: /ping)"},
           {{good, "--tf-from", "/sim/ground_truth"},
            "tabv bag foxglove: " + good + ": --tf-from '/sim/ground_truth' is no tabv::msgs::Odometry topic"},
           {{malformed}, "tabv bag foxglove: " + malformed + ": message 1 of '/odom': no member 'p_W'"},
           {{bad_map},
            "tabv bag foxglove: " + bad_map +
                ": message 0 of '/occupancy': member 'octomap_binary': the OctoMap "
                "stream ends early (3 bytes)"},
           {{good, "--trajectory-step", "0"}, "tabv bag foxglove: --trajectory-step must be positive"},
       }) {
    std::vector<std::string> args{"bag", "foxglove"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    args.insert(args.end(), {"-o", out});
    const Result r = run(args);
    EXPECT_EQ(r.code, 2) << c.args[0] << ": " << r.err;
    EXPECT_EQ(r.err.rfind(c.err_start, 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args[0] << ": bad input leaves no file";
  }
  const Result same = run({"bag", "foxglove", good, "-o", good});
  EXPECT_EQ(same.code, 2);
  EXPECT_EQ(same.err, "tabv bag foxglove: the output is the input file '" + good + "'\n");
  // Converted once, the output cannot be converted again (it already has the Foxglove topics).
  ASSERT_EQ(run({"bag", "foxglove", good, "-o", out}).code, 0);
  const Result again = run({"bag", "foxglove", out, "-o", dir() + "/again.mcap"});
  EXPECT_EQ(again.code, 2);
  EXPECT_EQ(again.err, "tabv bag foxglove: " + out + ": it already has '/foxglove/odom' (converted before?)\n");
}

TEST_F(Foxglove, SchemasAreThoseOfTheirNames) {
  for (const char* name :
       {foxglove::kPoseInFrame, foxglove::kFrameTransform, foxglove::kSceneUpdate, foxglove::kPointCloud}) {
    const json s = json::parse(foxglove::json_schema(name));
    EXPECT_EQ(s.at("title"), name);
    EXPECT_EQ(s.at("type"), "object");
  }
  const json pose = json::parse(foxglove::json_schema(foxglove::kPoseInFrame));
  EXPECT_EQ(pose.at("required"), json::parse(R"(["timestamp","frame_id","pose"])"));
  EXPECT_EQ(pose.at("properties").at("pose").at("properties").at("orientation").at("required"),
            json::parse(R"(["x","y","z","w"])"));
  const json pc = json::parse(foxglove::json_schema(foxglove::kPointCloud));
  EXPECT_EQ(pc.at("required"), json::parse(R"(["timestamp","frame_id","pose","point_stride","fields","data"])"));
  const json tf = json::parse(foxglove::json_schema(foxglove::kFrameTransform));
  EXPECT_EQ(tf.at("required"),
            json::parse(R"(["timestamp","parent_frame_id","child_frame_id","translation","rotation"])"));
  EXPECT_THROW(foxglove::json_schema("foxglove.Nope"), Error);
}

}  // namespace
}  // namespace tabv::introspect
