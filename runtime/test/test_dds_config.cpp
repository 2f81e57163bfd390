// The domain configuration: CYCLONEDDS_URI and the discovery tag (TABV_DDS_TAG) combine.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

#include "tabv/msgs.hpp"
#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/qos.hpp"
#include "test_util.hpp"

namespace tabv {
namespace {

// Sets CYCLONEDDS_URI for one test and drops it after.
struct UriForTest {
  explicit UriForTest(const std::string& uri) { setenv("CYCLONEDDS_URI", uri.c_str(), 1); }
  ~UriForTest() { unsetenv("CYCLONEDDS_URI"); }
};

// Domain ids of their own (isolate_dds picks 1..200), one per test, so no domain is configured twice.
constexpr int kMissingFileDomain = 221;
constexpr int kFileDomain = 222;

TEST(DdsConfig, WithATagTheUriIsStillRead) {
  test::isolate_dds();  // sets TABV_DDS_TAG
  const UriForTest uri("file:///nonexistent/tabv_test_cyclonedds.xml");
  // Before the tag and the URI combined, the tag alone was the configuration and this succeeded.
  try {
    dds::ensure_domain(kMissingFileDomain);
    FAIL() << "a CYCLONEDDS_URI naming a missing file was not read";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("file:///nonexistent/tabv_test_cyclonedds.xml,<Discovery><Tag>tabv-test-"), std::string::npos)
        << what;
  }
}

TEST(DdsConfig, UriFileAndTagTogether) {
  test::isolate_dds();
  const std::string path = "/tmp/tabv_test_cyclonedds_" + std::to_string(getpid()) + ".xml";
  {
    std::ofstream out(path);
    out << "<CycloneDDS><Domain id=\"any\">" << dds::default_config_xml() << "</Domain></CycloneDDS>\n";
  }
  const UriForTest uri("file://" + path);
  ASSERT_GT(dds::ensure_domain(kFileDomain), 0);
  // The domain works: a writer and a reader of it match.
  const dds_entity_t pp = dds::create_participant(kFileDomain, "/dds_config_test", dds::kUserDataTool);
  const dds_entity_t tp = dds_create_topic(pp, &tabv_msgs_Ping_desc, "rt/dds_config_test", nullptr, nullptr);
  ASSERT_GT(tp, 0);
  dds_qos_t* q = QosProfile::reliable().to_dds();
  const dds_entity_t w = dds_create_writer(pp, tp, q, nullptr);
  const dds_entity_t r = dds_create_reader(pp, tp, q, nullptr);
  dds_delete_qos(q);
  ASSERT_GT(w, 0);
  ASSERT_GT(r, 0);
  dds_publication_matched_status_t st{};
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (st.current_count == 0 && std::chrono::steady_clock::now() < until) {
    dds_get_publication_matched_status(w, &st);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(st.current_count, 1u);
  dds_delete(pp);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace tabv
