// The loader's contract on a test struct: nested maps, lists of structs, optional fields, enums,
// custom leaves, and every error kind with its exact text.
#include "tabv/config/config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace tabv::config {

enum class Shape { kBox, kCylinder };
template <>
struct EnumNames<Shape> {
  static constexpr std::pair<Shape, const char*> kValues[] = {{Shape::kBox, "box"}, {Shape::kCylinder, "cylinder"}};
};

/// A [min, max] pair stored as a list of two numbers.
struct Interval {
  double lo = 0.0;
  double hi = 1.0;
};
template <>
struct Leaf<Interval> {
  using Repr = Eigen::Vector2d;
  static Repr to_repr(const Interval& i) { return {i.lo, i.hi}; }
  static std::string from_repr(const Repr& r, Interval* i) {
    if (r.x() > r.y()) return "min must not exceed max";
    *i = {r.x(), r.y()};
    return "";
  }
};

namespace {

struct Pillar {
  Eigen::Vector2d center_xy_m = Eigen::Vector2d::Zero();
  double radius_m = 0.5;
  Shape shape = Shape::kCylinder;
  template <class V>
  void visit(V& v) {
    v("center_xy_m", center_xy_m, {"m", {}, {}, "centre", kRequired});
    v("radius_m", radius_m, {"m", 0.01, 10.0, "radius"});
    v("shape", shape, {"", {}, {}, "shape"});
  }
};

struct Camera {
  bool enabled = true;
  int width_px = 160;
  double rate_hz = 15.0;
  template <class V>
  void visit(V& v) {
    v("enabled", enabled, {"", {}, {}, "camera on"});
    v("width_px", width_px, {"px", 1, 4096, "image width"});
    v("rate_hz", rate_hz, {"Hz", 0.1, 1000.0, "frame rate"});
  }
};

struct Common {
  std::string name = "world";
  template <class V>
  void visit(V& v) {
    v("name", name, {"", {}, {}, "name"});
  }
};

struct Forest {
  Common common;
  std::uint64_t seed = 1;
  std::int64_t offset = -3;
  Interval height_m{0.5, 1.5};
  std::vector<double> gains{1.0, 2.0};
  std::vector<Pillar> pillars;
  std::optional<Eigen::Vector2d> goal_xy_m;
  std::optional<Camera> camera;
  Camera main_camera;
  double ceiling_m = 2.0;

  template <class V>
  void visit(V& v) {
    v("", common, {});
    v("seed", seed, {"", {}, {}, "random seed"});
    v("offset", offset, {"", -10, 10, "an offset"});
    v("height_m", height_m, {"m", 0.0, 100.0, "height range"});
    v("gains", gains, {"", 0.0, {}, "gains"});
    v("pillars", pillars, {"", {}, {}, "pillars"});
    v("goal_xy_m", goal_xy_m, {"m", {}, {}, "goal"});
    v("camera", camera, {"", {}, {}, "optional camera"});
    v("main_camera", main_camera, {"", {}, {}, "main camera"});
    v("ceiling_m", ceiling_m, {"m", 0.1, 100.0, "ceiling"});
  }
  bool check_consistency(std::string* error) const {
    if (height_m.hi >= ceiling_m) {
      *error = "height_m: max " + std::to_string(height_m.hi) + " must be below ceiling_m";
      return false;
    }
    return true;
  }
};

std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "<no error>";
}

std::string load_error(const std::string& yaml) {
  return error_of([&] { load_text<Forest>(yaml, "f.yaml"); });
}

TEST(Config, DefaultsForAnEmptyOrNullDocument) {
  for (const char* text : {"", "{}", "~"}) {
    const Forest f = load_text<Forest>(text, "f.yaml");
    EXPECT_EQ(f.seed, 1u);
    EXPECT_EQ(f.common.name, "world");
    EXPECT_FALSE(f.goal_xy_m.has_value());
    EXPECT_FALSE(f.camera.has_value());
    EXPECT_TRUE(f.pillars.empty());
  }
}

TEST(Config, ReadsEveryFieldType) {
  const Forest f = load_text<Forest>(
      "name: wood\n"
      "seed: 18446744073709551615\n"
      "offset: -7\n"
      "height_m: [0.2, 1.0]\n"
      "gains: [0.5, 3, 1e-3]\n"
      "pillars:\n"
      "  - {center_xy_m: [1, 2], radius_m: 0.3, shape: box}\n"
      "  - center_xy_m: [-1, 0.5]\n"
      "goal_xy_m: [10, -2]\n"
      "camera: {width_px: 320}\n"
      "main_camera: {enabled: false, rate_hz: 30}\n",
      "f.yaml");
  EXPECT_EQ(f.common.name, "wood");
  EXPECT_EQ(f.seed, 18446744073709551615ull);
  EXPECT_EQ(f.offset, -7);
  EXPECT_DOUBLE_EQ(f.height_m.lo, 0.2);
  EXPECT_DOUBLE_EQ(f.height_m.hi, 1.0);
  EXPECT_EQ(f.gains, (std::vector<double>{0.5, 3.0, 1e-3}));
  ASSERT_EQ(f.pillars.size(), 2u);
  EXPECT_EQ(f.pillars[0].center_xy_m, Eigen::Vector2d(1, 2));
  EXPECT_DOUBLE_EQ(f.pillars[0].radius_m, 0.3);
  EXPECT_EQ(f.pillars[0].shape, Shape::kBox);
  EXPECT_EQ(f.pillars[1].center_xy_m, Eigen::Vector2d(-1, 0.5));
  EXPECT_DOUBLE_EQ(f.pillars[1].radius_m, 0.5);  // default
  EXPECT_EQ(f.pillars[1].shape, Shape::kCylinder);
  ASSERT_TRUE(f.goal_xy_m.has_value());
  EXPECT_EQ(*f.goal_xy_m, Eigen::Vector2d(10, -2));
  ASSERT_TRUE(f.camera.has_value());
  EXPECT_EQ(f.camera->width_px, 320);
  EXPECT_DOUBLE_EQ(f.camera->rate_hz, 15.0);
  EXPECT_FALSE(f.main_camera.enabled);
  EXPECT_DOUBLE_EQ(f.main_camera.rate_hz, 30.0);
}

TEST(Config, EveryErrorKindWithItsExactText) {
  EXPECT_EQ(load_error("seed: 1\ncolour: red\n"),
            "f.yaml:2: key 'colour' is unknown (known keys: name, seed, offset, height_m, gains, pillars, goal_xy_m, "
            "camera, main_camera, ceiling_m)");
  EXPECT_EQ(load_error("main_camera:\n  rate_hz: 10\n  fps: 3\n"),
            "f.yaml:3: key 'main_camera.fps' is unknown (known keys: enabled, width_px, rate_hz)");
  EXPECT_EQ(load_error("pillars:\n  - {center_xy_m: [0, 0]}\n  - {center_xy_m: [0, 0], radius: 1}\n"),
            "f.yaml:3: key 'pillars[1].radius' is unknown (known keys: center_xy_m, radius_m, shape)");
  EXPECT_EQ(load_error("seed: 1\nseed: 2\n"), "f.yaml:2: key 'seed' is given twice");
  EXPECT_EQ(load_error("pillars:\n  - {radius_m: 1}\n"), "f.yaml:2: key 'pillars[0].center_xy_m' is required");
  // A misspelt required key is reported as unknown, not as missing.
  EXPECT_EQ(load_error("pillars:\n  - {center_xy: [0, 0]}\n"),
            "f.yaml:2: key 'pillars[0].center_xy' is unknown (known keys: center_xy_m, radius_m, shape)");
  EXPECT_EQ(load_error("ceiling_m: high\n"), "f.yaml:1: key 'ceiling_m' expects a number, got 'high'");
  EXPECT_EQ(load_error("ceiling_m: [1]\n"), "f.yaml:1: key 'ceiling_m' expects a number, got a list");
  EXPECT_EQ(load_error("ceiling_m: .nan\n"), "f.yaml:1: key 'ceiling_m' must be finite, got nan");
  EXPECT_EQ(load_error("ceiling_m: -.inf\n"), "f.yaml:1: key 'ceiling_m' must be finite, got -inf");
  EXPECT_EQ(load_error("ceiling_m: 0\n"), "f.yaml:1: key 'ceiling_m' = 0 is below its minimum 0.1 m");
  EXPECT_EQ(load_error("ceiling_m: 1000\n"), "f.yaml:1: key 'ceiling_m' = 1000 is above its maximum 100 m");
  EXPECT_EQ(load_error("offset: 1.5\n"), "f.yaml:1: key 'offset' expects an integer, got '1.5'");
  EXPECT_EQ(load_error("offset: 11\n"), "f.yaml:1: key 'offset' = 11 is above its maximum 10");
  EXPECT_EQ(load_error("seed: -1\n"), "f.yaml:1: key 'seed' expects a non-negative integer, got '-1'");
  EXPECT_EQ(load_error("seed: 99999999999999999999999\n"),
            "f.yaml:1: key 'seed' integer out of range: '99999999999999999999999'");
  EXPECT_EQ(load_error("main_camera: {width_px: 99999999999}\n"),
            "f.yaml:1: key 'main_camera.width_px' integer out of range: '99999999999'");
  EXPECT_EQ(load_error("main_camera: {enabled: yes please}\n"),
            "f.yaml:1: key 'main_camera.enabled' expects true or false, got 'yes please'");
  EXPECT_EQ(load_error("name: [a]\n"), "f.yaml:1: key 'name' expects a string, got a list");
  EXPECT_EQ(load_error("gains: 3\n"), "f.yaml:1: key 'gains' expects a list, got '3'");
  EXPECT_EQ(load_error("gains: [1, x]\n"), "f.yaml:1: key 'gains[1]' expects a number, got 'x'");
  EXPECT_EQ(load_error("gains: [1, -2]\n"), "f.yaml:1: key 'gains[1]' = -2 is below its minimum 0");
  EXPECT_EQ(load_error("goal_xy_m: [1, 2, 3]\n"), "f.yaml:1: key 'goal_xy_m' expects a list of 2 numbers, got a list");
  EXPECT_EQ(load_error("goal_xy_m: [1, .inf]\n"), "f.yaml:1: key 'goal_xy_m[1]' must be finite, got inf");
  EXPECT_EQ(load_error("pillars:\n  - {center_xy_m: [0, 0], shape: cone}\n"),
            "f.yaml:2: key 'pillars[0].shape' expects box or cylinder, got 'cone'");
  EXPECT_EQ(load_error("height_m: [2, 1]\n"), "f.yaml:1: key 'height_m' min must not exceed max");
  EXPECT_EQ(load_error("height_m: [-1, 1]\n"), "f.yaml:1: key 'height_m[0]' = -1 is below its minimum 0 m");
  EXPECT_EQ(load_error("camera: 3\n"), "f.yaml:1: key 'camera' expects a map, got '3'");
  EXPECT_EQ(load_error("[1, 2]\n"), "f.yaml:1: key '(top level)' expects a map, got a list");
  // A constraint between fields points at the line of the key it names.
  EXPECT_EQ(load_error("seed: 3\nceiling_m: 1.0\nheight_m: [0.1, 1.2]\n"),
            "f.yaml:3: key 'height_m' max 1.200000 must be below ceiling_m");
  EXPECT_EQ(error_of([] { load_text<Forest>("seed: [1\n", "f.yaml"); }).rfind("f.yaml:2: YAML syntax error: ", 0), 0u);
  EXPECT_EQ(error_of([] { load_file<Forest>("/nonexistent/forest.yaml", "forest file"); }),
            "/nonexistent/forest.yaml: cannot open forest file");
  // A device or a directory is refused before it is read (/dev/zero would never end).
  EXPECT_EQ(error_of([] { load_file<Forest>("/dev/zero", "forest file"); }),
            "/dev/zero: forest file is not a regular file");
  EXPECT_EQ(error_of([] { load_file<Forest>("/tmp", "forest file"); }), "/tmp: forest file is not a regular file");
}

TEST(Config, CustomKeyNamingAndFileOfKey) {
  Source src("graph.yaml", [](const std::string& path) { return "component '/c': param '" + path + "'"; });
  src.set_file_of_key("ceiling_m", "params.yaml");
  EXPECT_EQ(error_of([&] { load_node<Forest>(YAML::Load("seed: 2\nceiling_m: x\n"), src); }),
            "params.yaml:2: component '/c': param 'ceiling_m' expects a number, got 'x'");
  EXPECT_EQ(error_of([&] { load_node<Forest>(YAML::Load("seed: x\n"), src); }),
            "graph.yaml:1: component '/c': param 'seed' expects a non-negative integer, got 'x'");
  // A prefix names the node's place in a larger file.
  EXPECT_EQ(error_of([] { load_node<Camera>(YAML::Load("{rate_hz: 0}"), Source("w.yaml"), "sim.depth"); }),
            "w.yaml:1: key 'sim.depth.rate_hz' = 0 is below its minimum 0.1 Hz");
}

TEST(Config, DescribeListsEveryFieldWithPathTypeDefaultAndSpec) {
  const std::vector<Field> fields = describe<Forest>();
  auto find = [&](const std::string& path) -> const Field* {
    for (const Field& f : fields) {
      if (f.path == path) return &f;
    }
    return nullptr;
  };
  ASSERT_NE(find("name"), nullptr);
  EXPECT_EQ(find("name")->value, "world");
  EXPECT_EQ(find("seed")->type, "uint");
  EXPECT_EQ(find("offset")->type, "int");
  EXPECT_EQ(find("offset")->value, "-3");
  EXPECT_EQ(find("height_m")->type, "double[2]");
  EXPECT_EQ(find("height_m")->value, "[0.5, 1.5]");
  EXPECT_EQ(find("gains")->type, "double[]");
  EXPECT_EQ(find("gains")->value, "[1, 2]");
  EXPECT_EQ(find("pillars")->type, "map[]");
  EXPECT_EQ(find("pillars")->value, "(0 items)");
  ASSERT_NE(find("pillars[].radius_m"), nullptr);
  EXPECT_EQ(find("pillars[].radius_m")->spec.unit, "m");
  EXPECT_EQ(*find("pillars[].radius_m")->spec.min, 0.01);
  EXPECT_TRUE(find("pillars[].center_xy_m")->spec.required);
  EXPECT_EQ(find("pillars[].shape")->type, "box|cylinder");
  EXPECT_EQ(find("pillars[].shape")->value, "cylinder");
  EXPECT_EQ(find("goal_xy_m")->value, "(none)");
  ASSERT_NE(find("camera.width_px"), nullptr);
  EXPECT_EQ(find("main_camera.rate_hz")->value, "15");
  EXPECT_EQ(find("main_camera.rate_hz")->spec.doc, "frame rate");
  EXPECT_EQ(fields.size(), 19u);  // 10 at the top (name merged in) + 3 per pillar, camera, main_camera
}

TEST(Config, TablesShowEveryColumn) {
  const std::vector<Field> fields = describe<Camera>();
  EXPECT_EQ(markdown_table(fields),
            "| key | type | default | unit | range | description |\n"
            "|---|---|---|---|---|---|\n"
            "| `enabled` | `bool` | `true` |  |  | camera on |\n"
            "| `width_px` | `int` | `160` | px | [1, 4096] | image width |\n"
            "| `rate_hz` | `double` | `15` | Hz | [0.1, 1000] | frame rate |\n");
  EXPECT_EQ(text_table(fields),
            "key       type    default  unit  range        description\n"
            "enabled   bool    true                        camera on\n"
            "width_px  int     160      px    [1, 4096]    image width\n"
            "rate_hz   double  15       Hz    [0.1, 1000]  frame rate\n");
  EXPECT_EQ(range_text({"", 0.0, {}, ""}), "[0, inf)");
  EXPECT_EQ(range_text({"", {}, 2.0, ""}), "(-inf, 2]");
}

TEST(Config, IsValidChecksRangesNestedAndConsistency) {
  std::string error;
  Forest f;
  EXPECT_TRUE(is_valid(f, &error)) << error;
  f.main_camera.rate_hz = 0.0;
  EXPECT_FALSE(is_valid(f, &error));
  EXPECT_EQ(error, "main_camera.rate_hz: 0 is below its minimum 0.1 Hz");
  f = Forest();
  f.pillars.resize(3);
  f.pillars[2].radius_m = std::nan("");
  EXPECT_FALSE(is_valid(f, &error));
  EXPECT_EQ(error, "pillars[2].radius_m: must be finite, got nan");
  f = Forest();
  f.goal_xy_m = Eigen::Vector2d(0.0, INFINITY);
  EXPECT_FALSE(is_valid(f, &error));
  EXPECT_EQ(error, "goal_xy_m[1]: must be finite, got inf");
  f = Forest();
  f.ceiling_m = 1.0;
  EXPECT_FALSE(is_valid(f, nullptr));
  EXPECT_FALSE(is_valid(f, &error));
  EXPECT_EQ(error, "height_m: max 1.500000 must be below ceiling_m");
}

TEST(Config, WriteThenReadGivesTheSameValues) {
  Forest f;
  f.seed = 42;
  f.common.name = "x y";
  f.pillars.push_back({Eigen::Vector2d(1.25, -3), 0.7, Shape::kBox});
  f.goal_xy_m = Eigen::Vector2d(3, 4);
  f.main_camera.rate_hz = 1.0 / 3.0;
  YAML::Emitter out;
  out << to_yaml(f);
  const Forest g = load_text<Forest>(out.c_str(), "written.yaml");
  EXPECT_EQ(g.seed, 42u);
  EXPECT_EQ(g.common.name, "x y");
  ASSERT_EQ(g.pillars.size(), 1u);
  EXPECT_EQ(g.pillars[0].center_xy_m, Eigen::Vector2d(1.25, -3));
  EXPECT_EQ(g.pillars[0].shape, Shape::kBox);
  EXPECT_EQ(*g.goal_xy_m, Eigen::Vector2d(3, 4));
  EXPECT_FALSE(g.camera.has_value());
  EXPECT_NEAR(g.main_camera.rate_hz, 1.0 / 3.0, 1e-14);
  EXPECT_DOUBLE_EQ(g.height_m.hi, 1.5);
}

}  // namespace
}  // namespace tabv::config
