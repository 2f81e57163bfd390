#include <gtest/gtest.h>

#include "tabv/runtime/error.hpp"
#include "tabv/runtime/params.hpp"

namespace tabv {
namespace {

ParamSet make(const std::string& yaml) { return ParamSet(YAML::Load(yaml), "/comp", "graph.yaml"); }

std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(Params, DefaultsWhenAbsent) {
  ParamSet p = make("{}");
  EXPECT_EQ(p.get("rate_hz", 10.0), 10.0);
  EXPECT_EQ(p.get("n", 3), 3);
  EXPECT_EQ(p.get("on", true), true);
  EXPECT_EQ(p.get("name", "x"), "x");
  EXPECT_EQ(p.get("gains", std::vector<double>{1, 2}), (std::vector<double>{1, 2}));
  EXPECT_NO_THROW(p.check_all_declared());
  ASSERT_EQ(p.declared().size(), 5u);
  EXPECT_FALSE(p.declared()[0].from_file);
}

TEST(Params, ValuesOfEachType) {
  ParamSet p = make("{rate_hz: 250.5, n: -7, on: false, name: abc, gains: [0.5, 2, 3e-3]}");
  EXPECT_DOUBLE_EQ(p.get("rate_hz", 10.0), 250.5);
  EXPECT_EQ(p.get("n", 3), -7);
  EXPECT_EQ(p.get("on", true), false);
  EXPECT_EQ(p.get("name", "x"), "abc");
  EXPECT_EQ(p.get("gains", std::vector<double>{}), (std::vector<double>{0.5, 2, 3e-3}));
  EXPECT_TRUE(p.declared()[0].from_file);
}

TEST(Params, IntegerAcceptedAsDouble) {
  ParamSet p = make("{rate_hz: 100}");
  EXPECT_EQ(p.get("rate_hz", 1.0), 100.0);
}

TEST(Params, WrongTypeNamesFileLineComponentAndKey) {
  ParamSet p = make("a: 1\nrate_hz: fast\n");
  EXPECT_EQ(error_of([&] { p.get("rate_hz", 10.0); }),
            "graph.yaml:2: component '/comp': param 'rate_hz' expects a number, got 'fast'");
  ParamSet q = make("n: 2.5\n");
  EXPECT_EQ(error_of([&] { q.get("n", 1); }),
            "graph.yaml:1: component '/comp': param 'n' expects an integer, got '2.5'");
  ParamSet r = make("on: maybe\n");
  EXPECT_EQ(error_of([&] { r.get("on", true); }),
            "graph.yaml:1: component '/comp': param 'on' expects true or false, got 'maybe'");
  ParamSet s = make("g: [1, x]\n");
  EXPECT_EQ(error_of([&] { s.get("g", std::vector<double>{}); }),
            "graph.yaml:1: component '/comp': param 'g[1]' expects a number, got 'x'");
  ParamSet t = make("name: {a: 1}\n");
  EXPECT_EQ(error_of([&] { t.get("name", "x"); }),
            "graph.yaml:1: component '/comp': param 'name' expects a string, got a map");
}

TEST(Params, RangeChecked) {
  ParamSet p = make("rate_hz: 0\n");
  EXPECT_EQ(error_of([&] {
              p.get("rate_hz", 10.0, {"Hz", 0.1, 1000.0, ""});
            }),
            "graph.yaml:1: component '/comp': param 'rate_hz' = 0 is below its minimum 0.1 Hz");
  ParamSet q = make("rate_hz: 5000\n");
  EXPECT_EQ(error_of([&] {
              q.get("rate_hz", 10.0, {"Hz", 0.1, 1000.0, ""});
            }),
            "graph.yaml:1: component '/comp': param 'rate_hz' = 5000 is above its maximum 1000 Hz");
  ParamSet r = make("x: .nan\n");
  EXPECT_NE(error_of([&] { r.get("x", 1.0); }).find("must be finite"), std::string::npos);
}

TEST(Params, UnknownKeyListsKnownOnes) {
  ParamSet p = make("rate_hz: 5\nrat_hz: 6\n");
  p.get("rate_hz", 10.0);
  p.get("text", "x");
  EXPECT_EQ(error_of([&] { p.check_all_declared(); }),
            "graph.yaml:2: component '/comp': param 'rat_hz' is unknown (known params: rate_hz, text)");
}

TEST(Params, DeclaredTwiceIsAnError) {
  ParamSet p = make("{}");
  p.get("a", 1.0);
  EXPECT_NE(error_of([&] { p.get("a", 2.0); }).find("declared twice"), std::string::npos);
}

struct Example {
  double rate_hz = 10.0;
  int count = 3;
  std::string text = "t";
  template <class V>
  void visit(V& v) {
    v("rate_hz", rate_hz, {"Hz", 1.0, 100.0, ""});
    v("count", count);
    v("text", text);
  }
};

TEST(Params, LoadsStructThroughVisit) {
  ParamSet p = make("{rate_hz: 50, text: go}");
  Example e = p.load<Example>();
  EXPECT_EQ(e.rate_hz, 50.0);
  EXPECT_EQ(e.count, 3);
  EXPECT_EQ(e.text, "go");
  EXPECT_NO_THROW(p.check_all_declared());
}

TEST(Params, ParamsMustBeAMap) {
  EXPECT_EQ(error_of([] { make("[1, 2]"); }),
            "graph.yaml:1: component '/comp': params must be a map of name: value, got a list");
}

}  // namespace
}  // namespace tabv
