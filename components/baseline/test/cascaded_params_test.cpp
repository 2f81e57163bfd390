// CascadedParams: defaults valid, every range violation names its field, cross-field check, YAML listing.
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tabv/baseline/cascaded_params.hpp"

namespace tabv::baseline {
namespace {

struct Spec {
  std::string unit;
  std::optional<double> min;
  std::optional<double> max;
  std::string doc;
};

// Collects the keys and the numeric fields' ranges.
struct Collector {
  std::vector<std::string> keys;
  std::vector<std::optional<double>> mins;
  std::vector<std::optional<double>> maxs;
  std::vector<bool> numeric;
  template <class T>
  void operator()(const char* key, T&, const Spec& spec) {
    keys.push_back(key);
    mins.push_back(spec.min);
    maxs.push_back(spec.max);
    numeric.push_back(std::is_floating_point_v<T>);
  }
};

// Sets the field named `target` to `value`.
struct Setter {
  std::string target;
  double value;
  template <class T>
  void operator()(const char* key, T& field, const Spec&) {
    if constexpr (std::is_floating_point_v<T>) {
      if (target == key) field = value;
    }
  }
};

TEST(CascadedParams, DefaultsAreValid) {
  std::string error = "untouched";
  EXPECT_TRUE(CascadedParams().IsValid(&error));
  EXPECT_EQ(error, "untouched");
  EXPECT_TRUE(CascadedParams().IsValid(nullptr));
}

TEST(CascadedParams, EveryRangeViolationNamesTheField) {
  CascadedParams p;
  Collector c;
  p.visit(c);
  ASSERT_GE(c.keys.size(), 20u);
  int checked = 0;
  for (size_t i = 0; i < c.keys.size(); ++i) {
    if (!c.numeric[i]) continue;
    std::vector<double> bad = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()};
    if (c.mins[i]) bad.push_back(*c.mins[i] - 1.0);
    if (c.maxs[i]) bad.push_back(*c.maxs[i] + 1.0);
    for (double v : bad) {
      CascadedParams q;
      Setter s{c.keys[i], v};
      q.visit(s);
      std::string error;
      EXPECT_FALSE(q.IsValid(&error)) << c.keys[i] << " = " << v;
      EXPECT_EQ(error.rfind(c.keys[i] + ":", 0), 0u) << error;
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
}

TEST(CascadedParams, DerivativeFilterBelowNyquist) {
  CascadedParams p;
  p.inner_rate_hz = 200.0;
  p.d_term_cutoff_hz = 100.0;
  std::string error;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_NE(error.find("d_term_cutoff_hz"), std::string::npos) << error;
  p.d_term_cutoff_hz = 99.0;
  EXPECT_TRUE(p.IsValid(&error)) << error;
}

TEST(CascadedParams, YamlListsEveryField) {
  CascadedParams p;
  p.kp_xy_per_s2 = 7.25;
  p.body_rate_feedforward = true;
  const std::string yaml = "\n" + p.ToYaml();
  Collector c;
  p.visit(c);
  for (const std::string& key : c.keys) EXPECT_NE(yaml.find("\n" + key + ": "), std::string::npos) << key;
  EXPECT_NE(yaml.find("kp_xy_per_s2: 7.25  # 1/s^2:"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("body_rate_feedforward: true"), std::string::npos) << yaml;
}

}  // namespace
}  // namespace tabv::baseline
