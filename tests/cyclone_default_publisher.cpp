// A DDS application with Cyclone DDS's default configuration (no CYCLONEDDS_URI, no domain created
// with a configuration string, no discovery tag): it writes tabv_msgs_Ping on "rt/cyclone_default/ping"
// at 10 Hz. test_dds_interface runs it to check that TABV_DDS_INTERFACE lets tabv see it.
//   tabv_cyclone_default_publisher DOMAIN SECONDS
#include <dds/dds.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "tabv/msgs.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s DOMAIN SECONDS\n", argv[0]);
    return 2;
  }
  unsetenv("CYCLONEDDS_URI");
  const auto domain = static_cast<dds_domainid_t>(std::atoi(argv[1]));
  const double seconds = std::atof(argv[2]);
  const dds_entity_t pp = dds_create_participant(domain, nullptr, nullptr);
  if (pp < 0) {
    std::fprintf(stderr, "create participant: %s\n", dds_strretcode(pp));
    return 1;
  }
  const dds_entity_t tp = dds_create_topic(pp, &tabv_msgs_Ping_desc, "rt/cyclone_default/ping", nullptr, nullptr);
  const dds_entity_t wr = tp < 0 ? tp : dds_create_writer(pp, tp, nullptr, nullptr);
  if (wr < 0) {
    std::fprintf(stderr, "create topic or writer: %s\n", dds_strretcode(wr));
    return 1;
  }
  tabv_msgs_Ping msg{};
  msg.header.frame_id = const_cast<char*>("default");
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    ++msg.seq;
    dds_write(wr, &msg);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  dds_delete(pp);
  return 0;
}
