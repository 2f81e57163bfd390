#include "tabv/indi/indi_params.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "tabv/indi/indi.hpp"

namespace tabv::indi {
namespace {

// Same shape as tabv::ParamSpec.
struct Spec {
  std::string unit;
  std::optional<double> min;
  std::optional<double> max;
  std::string doc;
};

struct Field {
  std::string key;
  bool is_bool = false;
  double value = 0.0;
  Spec spec;
};

struct Lister {
  std::vector<Field> fields;
  template <class T>
  void operator()(const char* key, T& value, const Spec& spec) {
    fields.push_back({key, std::is_same_v<T, bool>, static_cast<double>(value), spec});
  }
};

// Sets one numeric field by key.
struct Setter {
  std::string key;
  double value;
  template <class T>
  void operator()(const char* k, T& field, const Spec&) {
    if constexpr (std::is_floating_point_v<T>) {
      if (key == k) field = value;
    }
  }
};

IndiParams With(const std::string& key, double value) {
  IndiParams p;
  Setter setter{key, value};
  p.visit(setter);
  return p;
}

TEST(IndiParams, DefaultsAreValidAndInsideTheirRanges) {
  std::string error;
  EXPECT_TRUE(IndiParams().IsValid(&error)) << error;
  IndiParams p;
  Lister lister;
  p.visit(lister);
  std::set<std::string> keys;
  for (const Field& f : lister.fields) {
    EXPECT_TRUE(keys.insert(f.key).second) << "duplicate key " << f.key;
    EXPECT_FALSE(f.spec.doc.empty()) << f.key;
    if (f.is_bool) continue;
    EXPECT_FALSE(f.spec.unit.empty() && f.key != "fallback_thrust_ratio") << f.key << " has no unit";
    ASSERT_TRUE(f.spec.min && f.spec.max) << f.key;
    EXPECT_GE(f.value, *f.spec.min) << f.key;
    EXPECT_LE(f.value, *f.spec.max) << f.key;
  }
  EXPECT_EQ(keys.size(), 16u);  // every field of the struct is listed
}

TEST(IndiParams, EveryFieldOutOfRangeIsNamed) {
  IndiParams p;
  Lister lister;
  p.visit(lister);
  for (const Field& f : lister.fields) {
    if (f.is_bool) continue;
    for (double bad :
         {*f.spec.min - 1.0, *f.spec.max * 2.0 + 1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
      std::string error;
      EXPECT_FALSE(With(f.key, bad).IsValid(&error)) << f.key << " = " << bad;
      EXPECT_EQ(error.rfind(f.key + ":", 0), 0u) << "error '" << error << "' does not name " << f.key;
    }
  }
}

TEST(IndiParams, CrossFieldChecks) {
  std::string error;
  IndiParams p;
  p.rate_hz = 200.0;
  p.cutoff_hz = 100.0;  // at the Nyquist frequency
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_EQ(error.rfind("cutoff_hz:", 0), 0u) << error;
  p = IndiParams();
  p.stale_command_timeout_s = 0.0005;  // below one 1 ms period
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_EQ(error.rfind("stale_command_timeout_s:", 0), 0u) << error;
  p = IndiParams();
  p.sensor_timeout_s = 0.0;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_EQ(error.rfind("sensor_timeout_s:", 0), 0u) << error;
  EXPECT_FALSE(p.IsValid(nullptr));  // a null error pointer is allowed
}

TEST(IndiParams, IndiConstructorRejectsInvalidParams) {
  IndiParams p;
  p.cutoff_hz = -3.0;
  try {
    Indi indi(model::VehicleParams(), p);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cutoff_hz"), std::string::npos) << e.what();
  }
  model::VehicleParams v;
  v.mass_kg = 0.0;
  EXPECT_THROW(Indi(v, IndiParams()), std::invalid_argument);
}

}  // namespace
}  // namespace tabv::indi
