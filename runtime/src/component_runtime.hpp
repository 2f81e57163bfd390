#pragma once
// Internal: what the runtime keeps for one component instance, and its executor.
#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "tabv/runtime/component.hpp"
#include "tabv/runtime/names.hpp"

namespace tabv::detail {

/// What components of one graph reported with Context::fail_run, in order.
class RunFailures {
 public:
  void add(const std::string& component, const std::string& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    messages_.push_back(component + ": " + message);
  }
  std::vector<std::string> messages() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::string> messages_;
};

struct ComponentConfig {
  std::string name;      ///< "talker"
  std::string ns = "/";  ///< "/" or "/a/b"
  ParamSet params;
  RemapRules remaps;                      ///< resolved from -> resolved to
  std::map<std::string, QosProfile> qos;  ///< port (as written or resolved) -> override
  uint64_t seed = 0;
  bool realtime = false;
  std::string base_dir;             ///< directory of the graph file
  std::string origin;               ///< "graph.yaml:12" for messages
  RunFailures* failures = nullptr;  ///< the graph's; null: Context::fail_run only logs
};

class ComponentRuntime {
 public:
  ComponentRuntime(ComponentConfig config, dds_domainid_t domain, Clock& clock);
  ~ComponentRuntime();
  ComponentRuntime(const ComponentRuntime&) = delete;
  ComponentRuntime& operator=(const ComponentRuntime&) = delete;

  Context& context() { return context_; }
  const std::string& full_name() const { return full_name_; }
  const ComponentConfig& config() const { return config_; }
  std::vector<PortInfo>& ports() { return ports_; }

  dds_entity_t create_writer(const std::string& port, const dds_topic_descriptor_t* desc, const QosProfile& qos,
                             std::string* topic_out);
  void add_subscription(const std::string& port, const dds_topic_descriptor_t* desc, const QosProfile& qos,
                        const SubscribeOptions& options, std::unique_ptr<SubscriptionBase> sub);
  void add_timer(double period_s, std::function<void()> callback, bool wall);

  /// Starts the executor thread.
  void start();
  /// Stops and joins the executor thread (returns within one callback's duration).
  void stop();
  /// Runs ready work once, waiting at most `timeout_ns` (for tests that drive a component by hand).
  void spin_once(int64_t timeout_ns);
  /// Deletes the DDS participant (and with it every reader and writer). Called after the component
  /// object is destroyed.
  void delete_entities();

  Logger logger;
  ParamSet params;
  Clock& clock;

 private:
  struct Timer {
    int64_t period_ns;
    int64_t next_ns;  // in timer_now(wall) time; < 0 until the clock has started
    std::function<void()> callback;
    bool wall;  // steady clock even when the graph runs on sim time
  };
  int64_t timer_now(bool wall) const;
  dds_entity_t create_topic(const std::string& topic, const dds_topic_descriptor_t* desc);
  QosProfile effective_qos(const std::string& port, const std::string& resolved, const QosProfile& qos) const;
  void run_due_timers();
  int64_t wait_timeout_ns() const;
  void loop();

  ComponentConfig config_;
  std::string full_name_;
  Context context_;
  dds_entity_t participant_ = 0;
  dds_entity_t waitset_ = 0;
  dds_entity_t guard_ = 0;
  std::vector<PortInfo> ports_;
  std::vector<std::unique_ptr<SubscriptionBase>> subscriptions_;
  std::vector<Timer> timers_;
  std::atomic<bool> running_{false};
  std::thread thread_;
  int clock_observer_ = -1;
  /// Sim time at which a sim-time timer is next due (0 until the timers have been set up on the
  /// started clock, INT64_MAX with none): the clock's observer wakes the executor only from then.
  std::atomic<int64_t> sim_wake_ns_{0};
};

}  // namespace tabv::detail
