#include <gtest/gtest.h>

#include "tabv/runtime/error.hpp"
#include "tabv/runtime/qos.hpp"

namespace tabv {
namespace {

void expect_dds(const QosProfile& p, dds_reliability_kind_t rel, dds_durability_kind_t dur, int32_t depth) {
  dds_qos_t* q = p.to_dds();
  dds_reliability_kind_t r{};
  dds_duration_t blocking = 0;
  dds_durability_kind_t d{};
  dds_history_kind_t h{};
  int32_t n = 0;
  ASSERT_TRUE(dds_qget_reliability(q, &r, &blocking));
  ASSERT_TRUE(dds_qget_durability(q, &d));
  ASSERT_TRUE(dds_qget_history(q, &h, &n));
  EXPECT_EQ(r, rel);
  EXPECT_EQ(d, dur);
  EXPECT_EQ(h, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(n, depth);
  dds_delete_qos(q);
}

TEST(Qos, ProfilesMapToDds) {
  expect_dds(QosProfile::sensor(), DDS_RELIABILITY_BEST_EFFORT, DDS_DURABILITY_VOLATILE, 5);
  expect_dds(QosProfile::reliable(), DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_VOLATILE, 10);
  expect_dds(QosProfile::latched(), DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_TRANSIENT_LOCAL, 1);
}

TEST(Qos, ByName) {
  EXPECT_EQ(QosProfile::by_name("latched"), QosProfile::latched());
  EXPECT_EQ(QosProfile::by_name("sensor"), QosProfile::sensor());
  try {
    QosProfile::by_name("fast");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "unknown QoS profile 'fast' (known: sensor, reliable, latched)");
  }
}

}  // namespace
}  // namespace tabv
