// TABV_DDS_INTERFACE: with a network interface named (or `auto`), `tabv topic list` sees an
// application that runs Cyclone DDS's default configuration (which picks a multicast-capable
// interface other than loopback); with the default loopback-only configuration it does not.
// Isolation: a domain id of this process's own (no discovery tag: the other application has none).
#include <gtest/gtest.h>
#include <ifaddrs.h>
#include <net/if.h>

#include <random>
#include <string>

#include "process.hpp"

namespace tabv::test {
namespace {

using namespace std::chrono_literals;

// The first interface that is up, multicast-capable, not loopback and has an IPv4 address: the one
// Cyclone's default configuration takes. Empty when the machine has none.
std::string multicast_interface() {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return "";
  std::string name;
  for (ifaddrs* a = list; a != nullptr && name.empty(); a = a->ifa_next) {
    const unsigned f = a->ifa_flags;
    if (a->ifa_addr != nullptr && a->ifa_addr->sa_family == AF_INET && (f & IFF_UP) && (f & IFF_MULTICAST) &&
        !(f & IFF_LOOPBACK)) {
      name = a->ifa_name;
    }
  }
  freeifaddrs(list);
  return name;
}

class DdsInterface : public ::testing::Test {
 protected:
  void SetUp() override {
    interface_ = multicast_interface();
    if (interface_.empty()) GTEST_SKIP() << "no multicast-capable interface besides loopback here";
    std::random_device rd;
    domain_ = std::to_string(100 + static_cast<int>((getpid() + rd()) % 130));
    unsetenv("TABV_DDS_TAG");
    unsetenv("CYCLONEDDS_URI");
    publisher_ = std::make_unique<Process>(std::vector<std::string>{PUBLISHER_EXE, domain_, "60"});
    ASSERT_TRUE(publisher_->started());
  }
  void TearDown() override {
    if (publisher_) publisher_->signal(SIGTERM);
    unsetenv("TABV_DDS_INTERFACE");
  }
  // `tabv topic list` on the domain until it lists the publisher's topic (bounded attempts).
  bool sees_publisher(int attempts) {
    for (int i = 0; i < attempts; ++i) {
      ProcessResult r = run_process({TABV_EXE, "topic", "list", "--domain", domain_}, 30s);
      EXPECT_FALSE(r.hung);
      if (r.out.find("/cyclone_default/ping") != std::string::npos) return true;
      EXPECT_EQ(r.code, 0) << r.out;
    }
    return false;
  }
  std::string interface_, domain_;
  std::unique_ptr<Process> publisher_;
};

TEST_F(DdsInterface, NamedInterfaceSeesCycloneDefaultApplication) {
  setenv("TABV_DDS_INTERFACE", interface_.c_str(), 1);
  EXPECT_TRUE(sees_publisher(5)) << "on " << interface_;
}

TEST_F(DdsInterface, AutoSeesCycloneDefaultApplication) {
  setenv("TABV_DDS_INTERFACE", "auto", 1);
  EXPECT_TRUE(sees_publisher(5));
}

TEST_F(DdsInterface, LoopbackDefaultDoesNotSeeIt) {
  unsetenv("TABV_DDS_INTERFACE");
  EXPECT_FALSE(sees_publisher(2));
}

TEST(DdsInterfaceErrors, UnknownOrMalformedNameIsNamed) {
  setenv("TABV_DDS_INTERFACE", "nosuchif0", 1);
  ProcessResult r = run_process({TABV_EXE, "topic", "list", "--domain", "7"}, 30s);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("TABV_DDS_INTERFACE: no network interface 'nosuchif0' on this machine"), std::string::npos)
      << r.out;
  setenv("TABV_DDS_INTERFACE", "eth0\"/><x", 1);
  r = run_process({TABV_EXE, "topic", "list", "--domain", "7"}, 30s);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("is not a network interface name"), std::string::npos) << r.out;
  unsetenv("TABV_DDS_INTERFACE");
}

}  // namespace
}  // namespace tabv::test
