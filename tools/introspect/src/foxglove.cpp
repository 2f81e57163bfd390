// tabv messages (their JSON, sample_json.hpp) as Foxglove's well-known schemas, and the MCAP
// conversion around it. The JSON Schemas are written here from Foxglove's public schema reference
// (https://docs.foxglove.dev/docs/sdk/schemas): field names, enum values (LineType, NumericType,
// SceneEntityDeletionType), time as {sec, nsec}, bytes as base64 strings.
#include "tabv/introspect/foxglove.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>

#include "base64.hpp"
#include "json_floating.hpp"

namespace tabv::introspect::foxglove {

namespace {

using Json = nlohmann::ordered_json;

// ---- JSON Schemas ---------------------------------------------------------------------------------

Json typed(const char* type, const char* description) { return Json{{"type", type}, {"description", description}}; }

/// An object schema whose properties are all required.
Json object(const char* title, const char* description, Json properties) {
  Json required = Json::array();
  for (const auto& item : properties.items()) required.push_back(item.key());
  return Json{{"title", title},
              {"description", description},
              {"type", "object"},
              {"properties", std::move(properties)},
              {"required", std::move(required)}};
}

Json array_of(Json items, const char* description) {
  return Json{{"type", "array"}, {"items", std::move(items)}, {"description", description}};
}

/// An integer enum: oneOf {title, const}.
Json enumeration(const char* title, const char* description, const std::vector<std::pair<const char*, int>>& values) {
  Json one_of = Json::array();
  for (const auto& [name, value] : values) one_of.push_back(Json{{"title", name}, {"const", value}});
  return Json{{"title", title}, {"description", description}, {"oneOf", std::move(one_of)}};
}

Json time_schema(const char* description, bool signed_seconds) {
  Json sec{{"type", "integer"}};
  if (!signed_seconds) sec["minimum"] = 0;
  Json p;
  p["sec"] = std::move(sec);
  p["nsec"] = Json{{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}};
  Json t = object(signed_seconds ? "duration" : "time", description, std::move(p));
  return t;
}

/// An object of number members, each with its description.
Json numbers(const char* title, const char* description,
             const std::vector<std::pair<const char*, const char*>>& members) {
  Json p;
  for (const auto& [name, what] : members) p[name] = typed("number", what);
  return object(title, description, std::move(p));
}

Json xyz(const char* title, const char* description) {
  return numbers(title, description, {{"x", "x coordinate"}, {"y", "y coordinate"}, {"z", "z coordinate"}});
}

Json quaternion_schema(const char* description) {
  return numbers("foxglove.Quaternion", description,
                 {{"x", "x value"}, {"y", "y value"}, {"z", "z value"}, {"w", "w value"}});
}

Json pose_schema(const char* description) {
  Json p;
  p["position"] = xyz("foxglove.Vector3", "Point denoting position in 3D space");
  p["orientation"] = quaternion_schema("Quaternion denoting orientation in 3D space");
  return object("foxglove.Pose", description, std::move(p));
}

Json color_schema(const char* description) {
  return numbers("foxglove.Color", description,
                 {{"r", "Red value between 0 and 1"},
                  {"g", "Green value between 0 and 1"},
                  {"b", "Blue value between 0 and 1"},
                  {"a", "Alpha value between 0 and 1"}});
}

Json line_primitive_schema() {
  Json p;
  p["type"] = enumeration("foxglove.LineType", "Drawing primitive to use for lines",
                          {{"LINE_STRIP", 0}, {"LINE_LOOP", 1}, {"LINE_LIST", 2}});
  p["pose"] = pose_schema("Origin of lines relative to reference frame");
  p["thickness"] = typed("number", "Line thickness");
  p["scale_invariant"] =
      typed("boolean", "Whether thickness is in screen pixels (true) or in world coordinates (false)");
  p["points"] = array_of(xyz("foxglove.Point3", "A point in 3D space"), "Points along the line");
  p["color"] = color_schema("Solid color of the whole line (ignored if colors is not empty)");
  p["colors"] = array_of(color_schema("A point's color"), "Per-point colors (empty, or one per point)");
  p["indices"] = array_of(Json{{"type", "integer"}, {"minimum", 0}}, "Indices into points and colors (empty: all)");
  return object("foxglove.LinePrimitive", "A primitive representing a series of points connected by lines",
                std::move(p));
}

Json cube_primitive_schema() {
  Json p;
  p["pose"] = pose_schema("Position of the center of the cube and orientation of the cube");
  p["size"] = xyz("foxglove.Vector3", "Size of the cube along each axis");
  p["color"] = color_schema("Color of the cube");
  return object("foxglove.CubePrimitive", "A primitive representing a cube or rectangular prism", std::move(p));
}

/// A primitive array tabv leaves empty: its items are not spelled out.
Json unused_primitives(const char* title) {
  return array_of(Json{{"title", title}, {"type", "object"}}, "Not written by tabv (always empty)");
}

Json scene_update_schema() {
  Json kv;
  kv["key"] = typed("string", "Key");
  kv["value"] = typed("string", "Value");
  Json entity;
  entity["timestamp"] = time_schema("Timestamp of the entity", false);
  entity["frame_id"] = typed("string", "Frame of reference");
  entity["id"] = typed("string", "Identifier; an entity replaces any prior one of the topic with the same id");
  entity["lifetime"] = time_schema("Time after timestamp at which the entity is removed; zero: never", true);
  entity["frame_locked"] = typed("boolean", "Whether the entity follows frame_id as it moves in the fixed frame");
  entity["metadata"] = array_of(object("foxglove.KeyValuePair", "A key with its value", std::move(kv)),
                                "Additional user-provided metadata");
  entity["arrows"] = unused_primitives("foxglove.ArrowPrimitive");
  entity["cubes"] = array_of(cube_primitive_schema(), "Cube primitives");
  entity["spheres"] = unused_primitives("foxglove.SpherePrimitive");
  entity["cylinders"] = unused_primitives("foxglove.CylinderPrimitive");
  entity["lines"] = array_of(line_primitive_schema(), "Line primitives");
  entity["triangles"] = unused_primitives("foxglove.TriangleListPrimitive");
  entity["texts"] = unused_primitives("foxglove.TextPrimitive");
  entity["models"] = unused_primitives("foxglove.ModelPrimitive");
  Json deletion;
  deletion["timestamp"] = time_schema("Only matching entities earlier than this are deleted", false);
  deletion["type"] = enumeration("foxglove.SceneEntityDeletionType", "Type of deletion action to perform",
                                 {{"MATCHING_ID", 0}, {"ALL", 1}});
  deletion["id"] = typed("string", "Identifier which must match if type is MATCHING_ID");
  Json p;
  p["deletions"] = array_of(
      object("foxglove.SceneEntityDeletion", "Command to remove previously published entities", std::move(deletion)),
      "Scene entities to delete");
  p["entities"] = array_of(object("foxglove.SceneEntity", "A visual element in a 3D scene", std::move(entity)),
                           "Scene entities to add or replace");
  return object(kSceneUpdate, "An update to the entities displayed in a 3D scene", std::move(p));
}

Json pose_in_frame_schema() {
  Json p;
  p["timestamp"] = time_schema("Timestamp of pose", false);
  p["frame_id"] = typed("string", "Frame of reference for pose position and orientation");
  p["pose"] = pose_schema("Pose in 3D space");
  return object(kPoseInFrame, "A timestamped pose for an object or reference frame in 3D space", std::move(p));
}

Json frame_transform_schema() {
  Json p;
  p["timestamp"] = time_schema("Timestamp of transform", false);
  p["parent_frame_id"] = typed("string", "Name of the parent frame");
  p["child_frame_id"] = typed("string", "Name of the child frame");
  p["translation"] = xyz("foxglove.Vector3", "Translation component of the transform");
  p["rotation"] = quaternion_schema("Rotation component of the transform");
  return object(kFrameTransform, "A transform between two reference frames in 3D space", std::move(p));
}

Json point_cloud_schema() {
  Json field;
  field["name"] = typed("string", "Name of the field");
  field["offset"] = Json{{"type", "integer"}, {"minimum", 0}, {"description", "Byte offset from start of data buffer"}};
  field["type"] = enumeration("foxglove.NumericType", "Type of data in the field (little-endian)",
                              {{"UNKNOWN", 0},
                               {"UINT8", 1},
                               {"INT8", 2},
                               {"UINT16", 3},
                               {"INT16", 4},
                               {"UINT32", 5},
                               {"INT32", 6},
                               {"FLOAT32", 7},
                               {"FLOAT64", 8}});
  Json p;
  p["timestamp"] = time_schema("Timestamp of point cloud", false);
  p["frame_id"] = typed("string", "Frame of reference");
  p["pose"] = pose_schema("The origin of the point cloud relative to the frame of reference");
  p["point_stride"] = Json{{"type", "integer"}, {"minimum", 0}, {"description", "Number of bytes between points"}};
  p["fields"] =
      array_of(object("foxglove.PackedElementField", "A field present within each element of data", std::move(field)),
               "Fields in data");
  p["data"] = Json{{"type", "string"}, {"contentEncoding", "base64"}, {"description", "Point data, as fields says"}};
  return object(kPointCloud, "A collection of N-dimensional points", std::move(p));
}

// ---- reading the source JSON ------------------------------------------------------------------------

const Json& member(const Json& parent, const char* key, const std::string& path) {
  const std::string where = path.empty() ? key : path + "." + key;
  if (!parent.is_object()) throw InputError("member '" + path + "' is not an object");
  const auto it = parent.find(key);
  if (it == parent.end()) throw InputError("no member '" + where + "'");
  return *it;
}

std::string join(const std::string& path, const char* key) { return path.empty() ? key : path + "." + key; }

/// A number as sample_json writes it: a JSON number, or "NaN", "Infinity", "-Infinity"; `where`
/// names the member in the error.
double number_value(const Json& v, const std::string& where) {
  if (const std::optional<double> x = json_floating(v)) return *x;
  throw InputError("member '" + where + "': expected a number, not " + v.dump());
}

double number(const Json& parent, const char* key, const std::string& path) {
  return number_value(member(parent, key, path), join(path, key));
}

const std::string& text(const Json& parent, const char* key, const std::string& path) {
  const Json& v = member(parent, key, path);
  if (!v.is_string()) throw InputError("member '" + join(path, key) + "': expected a string, not " + v.dump());
  return v.get_ref<const std::string&>();
}

const Json& array(const Json& parent, const char* key, const std::string& path) {
  const Json& v = member(parent, key, path);
  if (!v.is_array()) throw InputError("member '" + join(path, key) + "': expected an array");
  return v;
}

Json parse(const std::string& json_text) {
  Json j = Json::parse(json_text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError("the message is not a JSON object");
  return j;
}

// ---- writing Foxglove's JSON ------------------------------------------------------------------------

/// header.stamp_ns as Foxglove's time (before 1970: zero, which its time cannot go below).
Json stamp(const Json& msg) {
  const Json& header = member(msg, "header", "");
  const Json& ns = member(header, "stamp_ns", "header");
  if (!ns.is_number_integer()) throw InputError("member 'header.stamp_ns': expected an integer, not " + ns.dump());
  const int64_t t = ns.get<int64_t>();
  if (t <= 0) return Json{{"sec", 0}, {"nsec", 0}};
  return Json{{"sec", t / 1000000000}, {"nsec", t % 1000000000}};
}

std::string frame_of(const Json& msg) {
  const std::string& f = text(member(msg, "header", ""), "frame_id", "header");
  return f.empty() ? "world" : f;
}

Json vec(double x, double y, double z) { return Json{{"x", x}, {"y", y}, {"z", z}}; }
Json identity_pose() {
  return Json{{"position", vec(0, 0, 0)}, {"orientation", {{"x", 0}, {"y", 0}, {"z", 0}, {"w", 1}}}};
}
Json rgba(double r, double g, double b, double a) { return Json{{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }

Json xyz_of(const Json& msg, const char* key) {
  const Json& v = member(msg, key, "");
  return vec(number(v, "x", key), number(v, "y", key), number(v, "z", key));
}

/// q_WB (w, x, y, z in tabv) as Foxglove's {x, y, z, w}.
Json quaternion_of(const Json& msg, const char* key) {
  const Json& q = member(msg, key, "");
  return Json{
      {"x", number(q, "x", key)}, {"y", number(q, "y", key)}, {"z", number(q, "z", key)}, {"w", number(q, "w", key)}};
}

/// A scene entity of one id with the given primitives; the others empty.
Json entity(const Json& msg, const char* id, Json metadata, Json cubes, Json lines) {
  Json e;
  e["timestamp"] = stamp(msg);
  e["frame_id"] = frame_of(msg);
  e["id"] = id;
  e["lifetime"] = Json{{"sec", 0}, {"nsec", 0}};
  e["frame_locked"] = false;
  e["metadata"] = std::move(metadata);
  e["arrows"] = Json::array();
  e["cubes"] = std::move(cubes);
  e["spheres"] = Json::array();
  e["cylinders"] = Json::array();
  e["lines"] = std::move(lines);
  e["triangles"] = Json::array();
  e["texts"] = Json::array();
  e["models"] = Json::array();
  return Json{{"deletions", Json::array()}, {"entities", Json::array({std::move(e)})}};
}

Json key_value(const char* key, const std::string& value) { return Json{{"key", key}, {"value", value}}; }

/// tabv::msgs::Mode, by name (sample_json) or number: true when aerial.
bool aerial(const Json& piece, const std::string& path) {
  const Json& m = member(piece, "mode", path);
  if (m == "MODE_AERIAL" || m == 1) return true;
  if (m == "MODE_TERRESTRIAL" || m == 0) return false;
  throw InputError("member '" + path + ".mode': expected MODE_TERRESTRIAL or MODE_AERIAL, not " + m.dump());
}

constexpr std::size_t kMaxIntervalsPerPiece = 1000;

}  // namespace

const std::string& json_schema(std::string_view schema_name) {
  static const std::map<std::string, std::string, std::less<>> schemas{
      {kPoseInFrame, pose_in_frame_schema().dump()},
      {kFrameTransform, frame_transform_schema().dump()},
      {kSceneUpdate, scene_update_schema().dump()},
      {kPointCloud, point_cloud_schema().dump()},
  };
  const auto it = schemas.find(schema_name);
  if (it == schemas.end()) throw Error("no JSON Schema for '" + std::string(schema_name) + "'");
  return it->second;
}

std::string pose_in_frame(const std::string& odometry_json) {
  const Json m = parse(odometry_json);
  Json out;
  out["timestamp"] = stamp(m);
  out["frame_id"] = frame_of(m);
  out["pose"] = Json{{"position", xyz_of(m, "p_W")}, {"orientation", quaternion_of(m, "q_WB")}};
  return out.dump();
}

std::string frame_transform(const std::string& odometry_json, const std::string& child_frame_id) {
  const Json m = parse(odometry_json);
  Json out;
  out["timestamp"] = stamp(m);
  out["parent_frame_id"] = frame_of(m);
  out["child_frame_id"] = child_frame_id;
  out["translation"] = xyz_of(m, "p_W");
  out["rotation"] = quaternion_of(m, "q_WB");
  return out.dump();
}

std::string trajectory_scene(const std::string& trajectory_json, double step_s) {
  if (!(step_s > 0.0)) throw Error("the trajectory step must be positive");
  const Json m = parse(trajectory_json);
  const Json& pieces = array(m, "pieces", "");
  static const Json kTerrestrial = rgba(0.15, 0.75, 0.25, 1.0);
  static const Json kAerial = rgba(0.25, 0.45, 1.0, 1.0);
  Json points = Json::array();
  Json colors = Json::array();
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const std::string path = "pieces[" + std::to_string(i) + "]";
    const Json& piece = pieces[i];
    const double duration_s = number(piece, "duration_s", path);
    if (!(duration_s >= 0.0) || !std::isfinite(duration_s)) {
      throw InputError("member '" + path + ".duration_s' = " + std::to_string(duration_s) + ": not a duration");
    }
    const Json& coeffs = array(piece, "coeffs", path);
    if (coeffs.size() != 6) throw InputError("member '" + path + ".coeffs': expected 6 coefficients");
    double c[6][3];
    for (std::size_t k = 0; k < 6; ++k) {
      const std::string ck = path + ".coeffs[" + std::to_string(k) + "]";
      c[k][0] = number(coeffs[k], "x", ck);
      c[k][1] = number(coeffs[k], "y", ck);
      c[k][2] = number(coeffs[k], "z", ck);
    }
    const Json& color = aerial(piece, path) ? kAerial : kTerrestrial;
    const auto intervals = static_cast<std::size_t>(
        std::clamp(std::ceil(duration_s / step_s), 1.0, static_cast<double>(kMaxIntervalsPerPiece)));
    // Both ends of each piece: a piece's first point repeats the previous one's last, so that the
    // colour changes exactly at the mode switch.
    for (std::size_t j = 0; j <= intervals; ++j) {
      const double t = duration_s * static_cast<double>(j) / static_cast<double>(intervals);
      double p[3];
      for (int a = 0; a < 3; ++a) {
        double v = c[5][a];  // Horner: p(t) = sum_k c_k t^k
        for (int k = 4; k >= 0; --k) v = v * t + c[k][a];
        p[a] = v;
      }
      points.push_back(vec(p[0], p[1], p[2]));
      colors.push_back(color);
    }
  }
  Json line;
  line["type"] = 0;  // LINE_STRIP
  line["pose"] = identity_pose();
  line["thickness"] = 0.05;
  line["scale_invariant"] = false;
  line["points"] = std::move(points);
  line["color"] = kTerrestrial;
  line["colors"] = std::move(colors);
  line["indices"] = Json::array();
  const Json& id = member(m, "id", "");
  Json metadata = Json::array({key_value("id", id.is_string() ? id.get<std::string>() : id.dump()),
                               key_value("pieces", std::to_string(pieces.size()))});
  return entity(m, "trajectory", std::move(metadata), Json::array(), Json::array({std::move(line)})).dump();
}

std::string point_cloud(const std::string& cloud_json) {
  const Json m = parse(cloud_json);
  const Json& xyz = array(m, "xyz", "");
  if (xyz.size() % 3 != 0) {
    throw InputError("member 'xyz': " + std::to_string(xyz.size()) + " values are no whole number of points");
  }
  std::string bytes;
  bytes.reserve(xyz.size() * sizeof(float));
  for (std::size_t i = 0; i < xyz.size(); i += 3) {
    float p[3];
    for (std::size_t a = 0; a < 3; ++a) {
      const Json& v = xyz[i + a];  // a number, but for NaN and +-Infinity
      p[a] =
          static_cast<float>(v.is_number() ? v.get<double>() : number_value(v, "xyz[" + std::to_string(i + a) + "]"));
    }
    // No return (+Inf) and no measurement (NaN) pixels are no points.
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
    for (const float v : p) {  // FLOAT32, little-endian
      uint32_t u = 0;
      std::memcpy(&u, &v, sizeof u);
      for (int b = 0; b < 4; ++b) bytes += static_cast<char>((u >> (8 * b)) & 0xffu);
    }
  }
  Json out;
  out["timestamp"] = stamp(m);
  out["frame_id"] = frame_of(m);
  out["pose"] = identity_pose();
  out["point_stride"] = 12;
  out["fields"] =
      Json::array({Json{{"name", "x"}, {"offset", 0}, {"type", 7}}, Json{{"name", "y"}, {"offset", 4}, {"type", 7}},
                   Json{{"name", "z"}, {"offset", 8}, {"type", 7}}});
  out["data"] = base64(bytes.data(), bytes.size());
  return out.dump();
}

std::vector<Cube> occupied_cubes(const uint8_t* data, std::size_t size, double resolution_m) {
  constexpr int kTreeDepth = 16;
  constexpr int64_t kCentreKey = int64_t{1} << (kTreeDepth - 1);
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw InputError("the resolution " + std::to_string(resolution_m) + " m is not positive");
  }
  std::vector<Cube> out;
  if (size == 0) return out;  // an empty tree writes nothing
  // Depth first with an explicit stack; a frame is an inner node whose children are being read:
  // its two bytes, its lowest key per axis, its depth and the next child to look at.
  struct Frame {
    const uint8_t* bits;
    int64_t key[3];
    int depth;
    unsigned next_child;
  };
  std::vector<Frame> stack;
  std::size_t pos = 0;
  auto push = [&](const int64_t key[3], int depth) {
    if (depth >= kTreeDepth) throw InputError("the OctoMap stream nests deeper than the tree's 16 levels");
    if (pos + 2 > size) throw InputError("the OctoMap stream ends early (" + std::to_string(size) + " bytes)");
    stack.push_back(Frame{data + pos, {key[0], key[1], key[2]}, depth, 0});
    pos += 2;
  };
  const int64_t root[3] = {0, 0, 0};
  push(root, 0);
  while (!stack.empty()) {
    Frame& f = stack.back();
    if (f.next_child == 8) {
      stack.pop_back();
      continue;
    }
    const unsigned i = f.next_child++;
    const unsigned code = (f.bits[i / 4] >> (2 * (i % 4))) & 3u;  // 0 none, 1 free, 2 occupied, 3 inner
    if (code == 0 || code == 1) continue;
    const int child_depth = f.depth + 1;
    const int64_t span = int64_t{1} << (kTreeDepth - child_depth);  // the child's edge in keys
    const int64_t key[3] = {f.key[0] + ((i & 1u) != 0 ? span : 0), f.key[1] + ((i & 2u) != 0 ? span : 0),
                            f.key[2] + ((i & 4u) != 0 ? span : 0)};
    if (code == 3) {
      push(key, child_depth);  // invalidates f
      continue;
    }
    const double half = 0.5 * static_cast<double>(span);
    out.push_back(Cube{(static_cast<double>(key[0] - kCentreKey) + half) * resolution_m,
                       (static_cast<double>(key[1] - kCentreKey) + half) * resolution_m,
                       (static_cast<double>(key[2] - kCentreKey) + half) * resolution_m,
                       static_cast<double>(span) * resolution_m});
  }
  if (pos != size) {
    throw InputError("the OctoMap stream has " + std::to_string(size - pos) + " bytes after its tree (" +
                     std::to_string(size) + " bytes)");
  }
  return out;
}

std::string occupancy_scene(const std::string& occupancy_json) {
  const Json m = parse(occupancy_json);
  const double resolution_m = number(m, "resolution_m", "");
  const std::string& encoded = text(m, "octomap_binary", "");
  const auto bytes = from_base64(encoded);
  if (!bytes) throw InputError("member 'octomap_binary': not base64");
  std::vector<Cube> cubes;
  try {
    cubes = occupied_cubes(bytes->data(), bytes->size(), resolution_m);
  } catch (const InputError& e) {
    throw InputError(std::string("member 'octomap_binary': ") + e.what());
  }
  // Coloured by height (blue low, yellow high), so that the 3-D panel shows the shape.
  double z_min = std::numeric_limits<double>::infinity();
  double z_max = -std::numeric_limits<double>::infinity();
  for (const Cube& c : cubes) {
    z_min = std::min(z_min, c.z);
    z_max = std::max(z_max, c.z);
  }
  Json out = Json::array();
  for (const Cube& c : cubes) {
    const double t = z_max > z_min ? (c.z - z_min) / (z_max - z_min) : 0.0;
    Json cube;
    cube["pose"] = Json{{"position", vec(c.x, c.y, c.z)}, {"orientation", {{"x", 0}, {"y", 0}, {"z", 0}, {"w", 1}}}};
    cube["size"] = vec(c.size_m, c.size_m, c.size_m);
    cube["color"] = rgba(0.2 + 0.75 * t, 0.3 + 0.6 * t, 0.9 - 0.7 * t, 1.0);
    out.push_back(std::move(cube));
  }
  Json metadata = Json::array({key_value("resolution_m", Json(resolution_m).dump()),
                               key_value("occupied_leaves", std::to_string(cubes.size()))});
  return entity(m, "occupancy", std::move(metadata), std::move(out), Json::array()).dump();
}

// ---- ChannelWriter ----------------------------------------------------------------------------------

namespace {
enum class Kind { kOdometry, kTrajectory, kPointCloud, kOccupancy };

bool kind_of(const std::string& type_name, Kind* kind) {
  static const std::map<std::string, Kind> kinds{{"tabv::msgs::Odometry", Kind::kOdometry},
                                                 {"tabv::msgs::Trajectory", Kind::kTrajectory},
                                                 {"tabv::msgs::PointCloud", Kind::kPointCloud},
                                                 {"tabv::msgs::OccupancyMap", Kind::kOccupancy}};
  const auto it = kinds.find(type_name);
  if (it == kinds.end()) return false;
  *kind = it->second;
  return true;
}

const char* schema_of(Kind kind) {
  switch (kind) {
    case Kind::kOdometry:
      return kPoseInFrame;
    case Kind::kPointCloud:
      return kPointCloud;
    case Kind::kTrajectory:
    case Kind::kOccupancy:
      break;
  }
  return kSceneUpdate;
}
}  // namespace

struct ChannelWriter::Output {
  uint16_t channel = 0;
  uint32_t sequence = 0;
  std::string schema;
};

struct ChannelWriter::Source {
  Kind kind = Kind::kOdometry;
  Output* main = nullptr;
  Output* tf = nullptr;
  int64_t last_stamp_ns = 0;  // occupancy: of the last map converted
  bool converted_one = false;
};

namespace {
/// header.stamp_ns of a source message (0 when it has none: the converter names the error).
int64_t stamp_ns_of(const std::string& json) {
  const Json m = Json::parse(json, nullptr, false);
  if (!m.is_object() || !m.contains("header") || !m["header"].is_object()) return 0;
  const Json& ns = m["header"].value("stamp_ns", Json(0));
  return ns.is_number_integer() ? ns.get<int64_t>() : 0;
}
}  // namespace

ChannelWriter::ChannelWriter(mcap::Writer& writer, Options options) : writer_(writer), options_(std::move(options)) {
  if (!(options_.trajectory_step_s > 0.0) || !std::isfinite(options_.trajectory_step_s)) {
    throw Error("the trajectory step must be positive");
  }
  if (!(options_.occupancy_period_s >= 0.0) || !std::isfinite(options_.occupancy_period_s)) {
    throw Error("the occupancy period must not be negative");
  }
}

ChannelWriter::~ChannelWriter() = default;

uint16_t ChannelWriter::channel_for(const std::string& topic, const char* schema_name,
                                    const std::string& source_topic) {
  if (outputs_.count(topic) != 0) throw InputError("two sources would write '" + topic + "'");
  auto schema = schema_ids_.find(schema_name);
  if (schema == schema_ids_.end()) {
    schema =
        schema_ids_.emplace(schema_name, writer_.add_schema(schema_name, "jsonschema", json_schema(schema_name))).first;
  }
  auto out = std::make_unique<Output>();
  out->schema = schema_name;
  out->channel = writer_.add_channel(schema->second, topic, "json", {{"tabv_source_topic", source_topic}});
  const uint16_t id = out->channel;
  outputs_[topic] = std::move(out);
  return id;
}

bool ChannelWriter::add_source(const std::string& topic, const std::string& type_name) {
  Kind kind{};
  if (!kind_of(type_name, &kind)) return false;
  if (sources_.count(topic) != 0) return true;
  auto source = std::make_unique<Source>();
  source->kind = kind;
  const std::string main_topic = options_.prefix + topic;
  channel_for(main_topic, schema_of(kind), topic);
  source->main = outputs_.at(main_topic).get();
  if (kind == Kind::kOdometry && topic == options_.tf_topic) {
    const std::string tf_topic = options_.prefix + "/tf";
    channel_for(tf_topic, kFrameTransform, topic);
    source->tf = outputs_.at(tf_topic).get();
  }
  sources_[topic] = std::move(source);
  return true;
}

void ChannelWriter::write(const std::string& topic, const std::string& json, uint64_t log_time, uint64_t publish_time) {
  const auto it = sources_.find(topic);
  if (it == sources_.end()) return;
  Source& s = *it->second;
  auto put = [&](Output& out, const std::string& text) {
    writer_.write_message(out.channel, out.sequence++, log_time, publish_time, text);
    ++written_;
  };
  try {
    switch (s.kind) {
      case Kind::kOdometry: {
        // Both first, so that a bad message writes neither.
        const std::string pose = pose_in_frame(json);
        const std::string tf = s.tf != nullptr ? frame_transform(json, options_.body_frame) : std::string();
        put(*s.main, pose);
        if (s.tf != nullptr) put(*s.tf, tf);
        break;
      }
      case Kind::kTrajectory:
        put(*s.main, trajectory_scene(json, options_.trajectory_step_s));
        break;
      case Kind::kPointCloud:
        put(*s.main, point_cloud(json));
        break;
      case Kind::kOccupancy: {
        const int64_t t = stamp_ns_of(json);
        const auto period_ns = static_cast<int64_t>(options_.occupancy_period_s * 1e9);
        if (s.converted_one && t - s.last_stamp_ns < period_ns) break;
        put(*s.main, occupancy_scene(json));
        s.last_stamp_ns = t;
        s.converted_one = true;
        break;
      }
    }
  } catch (const InputError& e) {
    throw InputError("'" + topic + "': " + e.what());
  }
}

std::map<std::string, std::string> ChannelWriter::outputs() const {
  std::map<std::string, std::string> out;
  for (const auto& [topic, o] : outputs_) out[topic] = o->schema;
  return out;
}

// ---- convert_file -------------------------------------------------------------------------------------

ConvertSummary convert_file(const std::string& in, const std::string& out, const Options& options) {
  const mcap::Reader reader(in);
  auto type_of = [&](const mcap::Channel& ch) -> std::string {
    const auto s = reader.schemas().find(ch.schema_id);
    return s == reader.schemas().end() ? std::string() : s->second.name;
  };
  // What converts: the channels of the four types; the transform's source.
  std::vector<std::string> odometry;
  std::vector<std::string> topics;
  bool any = false;
  Kind kind{};
  for (const auto& [id, ch] : reader.channels()) {
    topics.push_back(ch.topic);
    if (!kind_of(type_of(ch), &kind)) continue;
    if (ch.message_encoding != "json") {
      throw InputError(in + ": '" + ch.topic + "' is encoded as '" + ch.message_encoding +
                       "', not json (was it recorded by `tabv bag record`?)");
    }
    any = true;
    if (kind == Kind::kOdometry) odometry.push_back(ch.topic);
  }
  if (!any) {
    std::string list;
    for (const std::string& t : topics) list += (list.empty() ? "" : ", ") + t;
    throw InputError(in +
                     ": no topic to convert (none of type tabv::msgs::Odometry, Trajectory, PointCloud or "
                     "OccupancyMap; topics: " +
                     (list.empty() ? "none" : list) + ")");
  }
  Options o = options;
  auto has = [&](const std::string& t) { return std::find(odometry.begin(), odometry.end(), t) != odometry.end(); };
  if (!o.tf_topic.empty() && !has(o.tf_topic)) {
    throw InputError(in + ": --tf-from '" + o.tf_topic + "' is no tabv::msgs::Odometry topic of the file");
  }
  if (o.tf_topic.empty() && !odometry.empty()) {
    o.tf_topic = has("/odom") ? "/odom" : has("/sim/ground_truth") ? "/sim/ground_truth" : odometry.front();
  }
  for (const std::string& t : topics) {
    if (t.rfind(o.prefix + "/", 0) == 0) {
      throw InputError(in + ": it already has '" + t + "' (converted before?)");
    }
  }
  std::error_code ec;
  if (std::filesystem::equivalent(in, out, ec)) throw InputError("the output is the input file '" + in + "'");

  ConvertSummary summary;
  mcap::Writer::Options wo;
  wo.library = "tabv bag foxglove";
  wo.profile = reader.profile();
  try {
    mcap::Writer writer(out, wo);
    ChannelWriter foxglove(writer, o);
    std::map<uint16_t, uint16_t> schema_ids;  // input -> output
    for (const auto& [id, s] : reader.schemas()) schema_ids[id] = writer.add_schema(s.name, s.encoding, s.data);
    std::map<uint16_t, uint16_t> channel_ids;
    for (const auto& [id, ch] : reader.channels()) {
      const uint16_t schema = ch.schema_id == 0 ? 0 : schema_ids.at(ch.schema_id);
      channel_ids[id] = writer.add_channel(schema, ch.topic, ch.message_encoding, ch.metadata);
      foxglove.add_source(ch.topic, type_of(ch));
    }
    std::string text;
    reader.read_messages([&](const mcap::Message& m) {
      const auto ch = channel_ids.find(m.channel_id);
      if (ch == channel_ids.end()) {
        throw mcap::FormatError(in + ": a message of channel " + std::to_string(m.channel_id) +
                                ", which the summary does not have");
      }
      writer.write_message(ch->second, m.sequence, m.log_time, m.publish_time, m.data);
      ++summary.raw_messages;
      text.assign(m.data);
      try {
        foxglove.write(reader.channels().at(m.channel_id).topic, text, m.log_time, m.publish_time);
      } catch (const InputError& e) {
        throw InputError(in + ": message " + std::to_string(m.sequence) + " of " + e.what());
      }
      return true;
    });
    writer.finish();
    summary.foxglove_messages = foxglove.messages_written();
    summary.outputs = foxglove.outputs();
  } catch (...) {
    std::remove(out.c_str());
    throw;
  }
  return summary;
}

}  // namespace tabv::introspect::foxglove
