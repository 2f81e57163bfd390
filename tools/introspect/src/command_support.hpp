#pragma once
// What the introspection and bag commands share: the tool participant, usage errors (exit 2),
// Ctrl-C handling, topic arguments, publisher discovery.
#include <dds/dds.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "commands_impl.hpp"
#include "discovery.hpp"
#include "tabv/introspect/sample_printer.hpp"
#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/error.hpp"

namespace tabv::introspect {

/// Type resolution (type lookup over the network) may take longer than endpoint discovery.
inline constexpr dds_duration_t kTypeLookupTimeout = DDS_SECS(5);

/// Bad arguments or environment: exit code 2.
class UsageError : public Error {
 public:
  using Error::Error;
};

inline std::atomic<bool> g_interrupted{false};

inline void on_signal(int /*signal*/) { g_interrupted = true; }

/// SIGINT/SIGTERM end a streaming command (echo, hz) cleanly while it runs.
class InterruptGuard {
 public:
  InterruptGuard() {
    g_interrupted = false;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~InterruptGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

/// Deletes a DDS entity (and its children) at scope exit.
class Entity {
 public:
  explicit Entity(dds_entity_t e) : e_(e) {}
  ~Entity() {
    if (e_ > 0) dds_delete(e_);
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  dds_entity_t get() const { return e_; }

 private:
  dds_entity_t e_;
};

/// The tool's own participant, marked "tabv:tool" so that other tools ignore it.
class ToolParticipant {
 public:
  ToolParticipant(const CommonOptions& options, const std::string& command) {
    if (options.wait_s < 0.0) throw UsageError("--wait must not be negative");
    try {
      domain_ = tabv::dds::resolve_domain_id(options.domain >= 0 ? std::optional<int>(options.domain) : std::nullopt,
                                             std::nullopt);
    } catch (const Error& e) {
      throw UsageError(e.what());
    }
    participant_ = tabv::dds::create_participant(domain_, command, tabv::dds::kUserDataTool);
  }
  ~ToolParticipant() { dds_delete(participant_); }
  ToolParticipant(const ToolParticipant&) = delete;
  ToolParticipant& operator=(const ToolParticipant&) = delete;

  dds_entity_t get() const { return participant_; }
  dds_domainid_t domain() const { return domain_; }

 private:
  dds_domainid_t domain_ = 0;
  dds_entity_t participant_ = 0;
};

inline dds_duration_t to_duration(double seconds) { return static_cast<dds_duration_t>(seconds * 1e9); }

inline std::string seconds_text(double seconds) { return format_double(seconds); }

/// A topic argument: "/odom" or "odom" name the tabv topic /odom (DDS "rt/odom"); a name that is
/// not a tabv name (another DDS application's topic) matches the DDS topic of that name.
struct TopicArg {
  std::string display;
  std::vector<std::string> dds_names;

  explicit TopicArg(const std::string& arg) {
    if (arg.empty()) throw UsageError("the topic name is empty");
    display = arg[0] == '/' ? arg : "/" + arg;
    dds_names.push_back(tabv::dds::to_dds_topic_name(display));
    if (arg[0] != '/') dds_names.push_back(arg);
  }
  bool matches(const std::string& dds_topic) const {
    return std::find(dds_names.begin(), dds_names.end(), dds_topic) != dds_names.end();
  }
};

inline std::vector<EndpointInfo> matching(const Discovery& discovery, const TopicArg& topic, bool publications) {
  std::vector<EndpointInfo> out;
  for (const EndpointInfo* ep : discovery.endpoints()) {
    if (ep->is_publication == publications && topic.matches(ep->dds_topic)) out.push_back(*ep);
  }
  return out;
}

/// Waits until a publisher of `topic` is discovered or `wait_s` passed. Returns all publishers
/// known at that moment (empty: none found).
inline std::vector<EndpointInfo> wait_for_publishers(Discovery& discovery, const TopicArg& topic, double wait_s) {
  const dds_time_t deadline = dds_time() + to_duration(wait_s);
  discovery.poll();
  for (;;) {
    std::vector<EndpointInfo> pubs = matching(discovery, topic, true);
    if (!pubs.empty()) return pubs;
    const dds_time_t now = dds_time();
    if (now >= deadline) return {};
    discovery.wait(std::min<dds_duration_t>(deadline - now, DDS_MSECS(50)));
  }
}

/// Runs a command body, turning exceptions into a one-line message and an exit code.
inline int run_command(const char* command, Streams s, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    s.err << command << ": " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    s.err << command << ": " << e.what() << '\n';
    return 1;
  }
}

}  // namespace tabv::introspect
