#pragma once
/// The component API.
///
/// A component is a class constructed from one Context. In its constructor it reads its params and
/// declares its ports (publishers, subscriptions) and timers; the runtime then runs its callbacks on
/// the component's own executor thread, so callbacks of one component never run concurrently.
/// One macro in the component's component.cpp registers it:
///
///     class Talker final : public tabv::Component {
///      public:
///       explicit Talker(tabv::Context& ctx)
///           : pub_(ctx.advertise<tabv_msgs_Ping>("ping", tabv::QosProfile::reliable())) {
///         ctx.add_timer(0.1, [this] { pub_.publish(...); });
///       }
///      private:
///       tabv::Publisher<tabv_msgs_Ping> pub_;
///     };
///     TABV_REGISTER_COMPONENT(Talker, "tabv::examples::Talker")
///
/// Port names are resolved like ROS names (names.hpp) and remapped by the graph file.
#include <dds/dds.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tabv/msgs.hpp"
#include "tabv/runtime/clock.hpp"
#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/logger.hpp"
#include "tabv/runtime/params.hpp"
#include "tabv/runtime/qos.hpp"

/// Bumped whenever Context, Component or the registration entry change layout or meaning. The loader
/// refuses a library built against another version (see TABV_REGISTER_COMPONENT). 3: the exported
/// constant tabv_component_abi. 4: SubscriptionBase's source time, Context::declare_rate. 5:
/// SubscribeOptions::wake and ::filter.
#define TABV_COMPONENT_ABI_VERSION 5u

namespace tabv {

class Context;

/// Base class of every component.
class Component {
 public:
  virtual ~Component();
};

/// A typed publisher. A cheap handle: copyable, valid while the component lives.
template <class T>
class Publisher {
 public:
  Publisher() = default;
  /// Writes one sample. Returns false (and the reason in *error) on a DDS error; never throws.
  bool publish(const T& msg, std::string* error = nullptr) const {
    dds_return_t rc = dds_write(writer_, &msg);
    if (rc < 0 && error != nullptr) *error = dds_strretcode(rc);
    return rc >= 0;
  }
  /// Number of matched subscriptions (local and remote).
  int matched() const {
    dds_publication_matched_status_t st{};
    if (dds_get_publication_matched_status(writer_, &st) < 0) return 0;
    return static_cast<int>(st.current_count);
  }
  const std::string& topic() const { return topic_; }
  dds_entity_t writer() const { return writer_; }

 private:
  friend class Context;
  Publisher(dds_entity_t writer, std::string topic) : writer_(writer), topic_(std::move(topic)) {}
  dds_entity_t writer_ = 0;
  std::string topic_;
};

/// Where a port is (for the graph's wiring checks and tools).
struct PortInfo {
  enum class Direction { kPublisher, kSubscription };
  Direction direction;
  std::string port;       ///< as written by the component ("ping", "~/status")
  std::string topic;      ///< resolved and remapped ("/ping")
  std::string type_name;  ///< DDS type name ("tabv::msgs::Ping")
  QosProfile qos;
  bool required = true;  ///< subscriptions: an unconnected required input is a graph error
};

struct SubscribeOptions {
  /// When true, running a whole graph in which no component publishes this input is an error.
  bool required = true;
  /// Maximum samples taken per wake-up (the rest are taken on the next round).
  int max_batch = 16;
  /// False: a sample does not wake the executor; the component takes the input with
  /// Subscription::poll() only (one it reads when another input comes: INDI's rotor speeds, which
  /// the simulator writes just before each IMU sample, would wake it twice per step).
  bool wake = true;
  /// Samples for which this returns false are dropped as they arrive (a DDS topic filter on this
  /// port's reader): they neither wake the executor nor reach the callback or poll(). It runs on
  /// the writer's thread (or a DDS receive thread), so it may read only the sample (the port's
  /// type) and filter_arg, which must outlive the subscription. Null: every sample.
  bool (*filter)(const void* sample, void* arg) = nullptr;
  void* filter_arg = nullptr;
};

namespace detail {
class ComponentRuntime;
struct LoopRecord;
struct SubscriptionBase {
  virtual ~SubscriptionBase() = default;
  /// Takes available samples and runs the callback on each. Returns the number delivered.
  virtual int take_and_dispatch() = 0;
  dds_entity_t reader = 0;
  dds_entity_t condition = 0;
  std::string topic;
  bool dispatching = false;  ///< inside take_and_dispatch (only the executor thread touches it)
  /// DDS source timestamp (the writer's system clock, ns) of the sample being delivered or, after
  /// the callback, of the last one; -1 before the first. Added last: the runtime's code never
  /// touches it, so the layout the runtime uses is unchanged.
  int64_t source_time_ns = -1;
};
}  // namespace detail

/// Handle of a subscription, returned by Context::subscribe.
class Subscription {
 public:
  Subscription() = default;
  /// Takes and delivers (to the callback, on the calling thread) every sample that has arrived and
  /// not been delivered yet; returns how many. Call it only from this component's own callbacks:
  /// it lets a callback act on the newest input of another port first (the INDI step reads the
  /// newest control command before it uses an IMU sample), which keeps lockstep runs deterministic.
  int poll() const { return base_ == nullptr ? 0 : base_->take_and_dispatch(); }
  /// Number of matched publishers (local and remote).
  int matched() const {
    dds_subscription_matched_status_t st{};
    if (base_ == nullptr || dds_get_subscription_matched_status(base_->reader, &st) < 0) return 0;
    return static_cast<int>(st.current_count);
  }
  const std::string& topic() const;
  /// When the sample being delivered (from inside its callback), or else the last one delivered,
  /// was written: its DDS source timestamp, ns of the publisher's system clock (the WallClock of a
  /// process on the same host); -1 before the first sample. For RateMonitor::tick.
  int64_t source_time_ns() const { return base_ == nullptr ? -1 : base_->source_time_ns; }

 private:
  friend class Context;
  explicit Subscription(detail::SubscriptionBase* base) : base_(base) {}
  detail::SubscriptionBase* base_ = nullptr;
};

/// Handle of a loop declared with Context::declare_rate.
class RateMonitor {
 public:
  RateMonitor() = default;
  /// Records one execution of the loop, starting now: call it where the loop's work begins, from
  /// the component's own callbacks.
  ///   `stamp_ns`: the time this execution is for, on the component's clock: the stamp of the
  ///   sample it answers, or the time it was scheduled for. Stamps further apart than one period
  ///   (rounded to whole periods) count as missed periods.
  ///   `written_ns`: for a loop that answers an input, when that input was written
  ///   (Subscription::source_time_ns()): the execution is due then, so its lateness is the time
  ///   from the input's publication to the start of its work. -1: due at `stamp_ns` itself (on a
  ///   sim clock: when this process's sim clock crossed it).
  /// Cheap (a few clock reads) and never allocates; does nothing when the run does not measure
  /// rates (a sim clock without `--realtime`) or for a default-constructed handle.
  void tick(int64_t stamp_ns, int64_t written_ns = -1) const;

 private:
  friend class Context;
  explicit RateMonitor(detail::LoopRecord* loop) : loop_(loop) {}
  detail::LoopRecord* loop_ = nullptr;
};

/// Everything a component gets from the runtime. Valid for the component's whole life.
class Context {
 public:
  /// Full name, "/namespace/name".
  const std::string& name() const;
  ParamSet& params();
  const Clock& clock() const;
  const Logger& log() const;
  /// Seed for the component's random numbers (from `tabv run --seed`, combined with its name).
  uint64_t seed() const;

  /// Declares a publisher on port `port` (resolved and remapped into a topic).
  template <class T>
  Publisher<T> advertise(const std::string& port, const QosProfile& qos = QosProfile::reliable()) {
    std::string topic;
    dds_entity_t writer = create_writer(port, MsgTraits<T>::descriptor(), qos, &topic);
    return Publisher<T>(writer, topic);
  }

  /// Declares a subscription; `callback` runs on the component's executor thread with a sample that
  /// is valid only during the call.
  template <class T>
  Subscription subscribe(const std::string& port, const QosProfile& qos, std::function<void(const T&)> callback,
                         const SubscribeOptions& options = {}) {
    auto sub = std::make_unique<TypedSubscription<T>>();
    sub->callback = std::move(callback);
    sub->max_batch = options.max_batch > 0 ? options.max_batch : 1;
    detail::SubscriptionBase* raw = sub.get();
    add_subscription(port, MsgTraits<T>::descriptor(), qos, options, std::move(sub));
    return Subscription(raw);
  }

  /// A periodic timer on the component's clock (sim or wall time). The first call comes one period
  /// after the executor starts. A timer that falls behind skips missed periods. Its calls are
  /// measured like a declared loop's (as "timer N", in the order of declaration), without a verdict.
  void add_timer(double period_s, std::function<void()> callback);
  /// A periodic timer on the wall clock whatever the graph's clock (the simulator, which makes
  /// simulated time, paces itself with one).
  void add_wall_timer(double period_s, std::function<void()> callback);
  /// Declares a loop the component must run at `rate_hz` whatever drives it (a timer, or one input
  /// sample per execution: INDI runs once per IMU sample); its executions are recorded with
  /// RateMonitor::tick. `tabv run --realtime` reports for each declared loop whether it kept its
  /// rate (Graph::realtime_report). `name` ("control") is unique within the component; `rate_hz`
  /// in (0, 1e6]. Declared in the constructor; throws tabv::Error naming the component otherwise.
  RateMonitor declare_rate(const std::string& name, double rate_hz);
  /// True when `tabv run --realtime` asked to pace simulated time to the wall clock.
  bool realtime() const;
  /// Reports that the run has failed although the component goes on: a lockstep timeout (the
  /// simulator stepped without the controllers' answer, so the same seed no longer gives the same
  /// run). `tabv run` then stops the graph, prints the message and exits with status 1
  /// (Graph::run_failures). Thread-safe; call it once per kind of failure, not per occurrence.
  void fail_run(const std::string& message);
  /// A path param made absolute: a relative path is taken from the graph file's directory (the
  /// working directory for a graph parsed from text) and from nowhere else. Throws tabv::Error
  /// naming the param `param` (its file and line), the path and where it was looked for when a
  /// relative path names no file there. "" stays "".
  std::string resolve_path(const std::string& path, const std::string& param) const;

  /// Ports declared so far.
  const std::vector<PortInfo>& ports() const;

  explicit Context(detail::ComponentRuntime* runtime) : runtime_(runtime) {}

 private:
  template <class T>
  struct TypedSubscription final : detail::SubscriptionBase {
    std::function<void(const T&)> callback;
    int max_batch = 16;
    int take_and_dispatch() override {
      // A poll() from inside this reader's own callback would deliver newer samples before the
      // rest of the batch (out of order): it does nothing instead.
      if (dispatching) return 0;
      // Whatever the callback does, the loan goes back (the batch's destructor) and the flag is reset.
      dds::LoanedSamples batch(condition, reader, max_batch);
      struct Dispatching {
        bool* flag;
        ~Dispatching() { *flag = false; }
      } dispatching_guard{&dispatching};
      dispatching = true;
      int delivered = 0;
      for (int i = 0; i < batch.size(); ++i) {
        if (!batch.info(i).valid_data) continue;
        source_time_ns = batch.info(i).source_timestamp;
        callback(*static_cast<const T*>(batch.sample(i)));
        ++delivered;
      }
      return delivered;
    }
  };

  dds_entity_t create_writer(const std::string& port, const dds_topic_descriptor_t* desc, const QosProfile& qos,
                             std::string* topic_out);
  void add_subscription(const std::string& port, const dds_topic_descriptor_t* desc, const QosProfile& qos,
                        const SubscribeOptions& options, std::unique_ptr<detail::SubscriptionBase> sub);

  detail::ComponentRuntime* runtime_;
};

namespace detail {
/// A component class's params for the registration: its `Params` member type when it has one.
template <class C, class = void>
struct ComponentParams {
  static constexpr const std::vector<config::Field>* (*fields)() = nullptr;
  static constexpr void (*check)(ParamSet*) = nullptr;
};
template <class C>
struct ComponentParams<C, std::void_t<typename C::Params>> {
  static const std::vector<config::Field>* list() {
    static const std::vector<config::Field> fields = config::describe<typename C::Params>();
    return &fields;
  }
  static void check_set(ParamSet* set) {
    const typename C::Params p = set->load<typename C::Params>();
    set->check_all_declared();
    std::string error;
    if (!config::is_valid(p, &error)) throw Error("component '" + set->owner() + "': " + error);
  }
  static constexpr const std::vector<config::Field>* (*fields)() = &list;
  static constexpr void (*check)(ParamSet*) = &check_set;
};
}  // namespace detail

}  // namespace tabv

/// The C entry point every component library exports (see TABV_REGISTER_COMPONENT).
extern "C" {
struct tabv_component_info {
  uint32_t abi_version;                                ///< TABV_COMPONENT_ABI_VERSION at build time
  const char* plugin;                                  ///< registered class name, "ns::Class"
  tabv::Component* (*create)(tabv::Context* context);  ///< may throw tabv::Error
  void (*destroy)(tabv::Component* component);
  /// The class's params (its `Params` member type, as config::describe lists them; what `tabv
  /// params` prints), or null when the class declares no `Params`.
  const std::vector<tabv::config::Field>* (*params)();
  /// Reads and checks a params set as the constructor would (types, ranges, unknown keys, the
  /// struct's consistency checks) without constructing anything; null when no `Params`.
  void (*check_params)(tabv::ParamSet* params);
};
}

/// Registers `Class` (constructible from tabv::Context&) under the name `PluginName`. Use once per
/// component library, in component.cpp. It exports two symbols: the constant tabv_component_abi,
/// which the loader reads from the library's file before loading it (a library of another ABI
/// version is refused before any of its code runs), and the entry point tabv_component_v1.
#define TABV_REGISTER_COMPONENT(Class, PluginName)                                                                  \
  extern "C" __attribute__((visibility("default"))) const uint32_t tabv_component_abi = TABV_COMPONENT_ABI_VERSION; \
  extern "C" __attribute__((visibility("default"))) const tabv_component_info* tabv_component_v1() {                \
    static const tabv_component_info info{                                                                          \
        TABV_COMPONENT_ABI_VERSION,                                                                                 \
        PluginName,                                                                                                 \
        [](::tabv::Context* context) -> ::tabv::Component* { return new Class(*context); },                         \
        [](::tabv::Component* component) { delete component; },                                                     \
        ::tabv::detail::ComponentParams<Class>::fields,                                                             \
        ::tabv::detail::ComponentParams<Class>::check};                                                             \
    return &info;                                                                                                   \
  }
