#pragma once
/// Graph files and the graph runtime.
///
/// A graph file lists components and how they connect, read top to bottom:
///
///     graph: ping                       # name (optional)
///     domain_id: 0                      # optional; `--domain` overrides, else TABV_DOMAIN_ID, else 0
///     clock: wall                       # wall | sim (sim: time from the /clock topic)
///     dds: {config: "<General>...</General>"}   # optional Cyclone XML, replaces the loopback default
///     libraries: [../../build/lib]      # optional search paths after the build's lib/, relative to this file
///     qos_profiles:                     # optional named profiles besides sensor/reliable/latched
///       fast: {reliability: best_effort, durability: volatile, depth: 1}
///     components:
///       - name: talker                  # unique within its namespace
///         namespace: /demo              # optional, default "/"
///         library: tabv_examples        # lib<name>.so in the search path (a path needs --allow-library-paths)
///         plugin: tabv::examples::Talker   # optional; must match the library's registered class
///         params: {rate_hz: 100}        # and/or params_file: talker.yaml (inline wins)
///         remap: {ping: /chatter}       # port or resolved name -> topic
///         qos: {ping: fast}             # port -> profile name or inline profile
///     processes:                        # optional split for `tabv run --only <process>`
///       - {name: pub_side, components: [talker]}
///
/// Loading is strict: an unknown key, a wrong type, a duplicate name, a bad name or a missing file is
/// an error naming the file and the line. When the components are constructed (Graph), a `library:`
/// path without RunOptions::allow_library_paths, a `remap` or `qos` key that matches no port the
/// component declares, two types on one topic, a publisher and a subscriber of one topic whose QoS
/// never match (best effort offered, reliable requested; volatile offered, transient local
/// requested) and an unconnected required input are errors too.
///
/// Libraries: see find_component_library for where a name is looked up. Before a library is
/// loaded, its file's ELF symbol table must export tabv_component_v1 and the constant
/// tabv_component_abi equal to TABV_COMPONENT_ABI_VERSION (TABV_REGISTER_COMPONENT defines both);
/// a file that fails this is refused without being loaded, so none of its code runs. A library
/// that passes is loaded with dlopen(RTLD_NOW | RTLD_LOCAL), which runs its static constructors and
/// those of the libraries it links before the runtime calls it: the check catches wrong files and
/// stale builds, it does not make a hostile library safe to load.
#include <dds/dds.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tabv/config/config.hpp"  // YAML::Node of the params

#include "tabv/runtime/clock.hpp"
#include "tabv/runtime/component.hpp"
#include "tabv/runtime/qos.hpp"
#include "tabv/runtime/rate_stats.hpp"

namespace tabv {

struct ComponentSpec {
  std::string name;
  std::string ns = "/";
  std::string library;
  std::string plugin;                              ///< empty: accept what the library registers
  YAML::Node params;                               ///< merged map (params_file, then inline params)
  std::string params_source;                       ///< the graph file, for messages
  std::map<std::string, std::string> param_files;  ///< keys that came from params_file -> that file
  std::map<std::string, std::string> remap;        ///< as written (from -> to)
  std::map<std::string, QosProfile> qos;           ///< port -> profile
  int line = 0;                                    ///< line of the entry in the graph file
  int library_line = 0;                            ///< line of its `library:` key
  std::map<std::string, int> remap_lines;          ///< remap key (as written) -> its line
  std::map<std::string, int> qos_lines;            ///< qos key -> its line
  std::string full_name() const;
};

struct ProcessSpec {
  std::string name;
  std::vector<std::string> components;
};

struct GraphSpec {
  std::string path;  ///< the graph file ("" when parsed from a string)
  std::string name;
  std::optional<int> domain_id;
  ClockType clock = ClockType::kWall;
  std::string dds_config;
  std::vector<std::string> library_dirs;  ///< absolute
  std::vector<ComponentSpec> components;
  std::vector<ProcessSpec> processes;
  /// "file:line" of a component, for messages.
  std::string where(const ComponentSpec& c) const;
  /// "file:line" of a line of the graph file.
  std::string where(int line) const;
};

/// Reads and validates a graph file. Throws tabv::Error ("file:line: ...").
GraphSpec load_graph_file(const std::string& path);
/// Parses graph text; `path` is used for messages and to resolve relative paths.
GraphSpec parse_graph(const std::string& text, const std::string& path);

struct RunOptions {
  std::optional<int> domain;      ///< `--domain`
  std::vector<std::string> only;  ///< component or process names; empty: the whole graph
  uint64_t seed = 0;
  bool realtime = false;                  ///< `--realtime`: components that make sim time pace it
  std::vector<std::string> library_dirs;  ///< searched after the graph's own
  /// Accept `library:` values that are paths (`tabv run --allow-library-paths`); by default a
  /// graph names its libraries and they are found in the search path only.
  bool allow_library_paths = false;
  /// Fail when a required input has no publisher in the graph (only checked for a whole graph).
  bool check_unconnected = true;
};

/// One measured loop of a component (RealtimeReport).
struct LoopReport {
  std::string component;  ///< full name, "/indi"
  std::string loop;       ///< the name given to Context::declare_rate ("control"), or "timer N"
  bool declared = false;  ///< by declare_rate: it has a verdict; a timer's figures are for diagnosis only
  bool wall = false;      ///< due times on the wall clock; else on sim time (see below)
  RateSummary stats;
};

/// Whether the loops of a run kept their rates against the wall clock (`tabv run --realtime`).
/// Each loop's lateness is measured from when its execution was due in wall time: for a loop that
/// answers an input, when that input was written; for a timer on sim time, when this process's sim
/// clock crossed its time. So lateness is the loop's own delay; how far the sim clock fell behind
/// the wall clock is `clock_lag`, apart, and shows in the rates. See detail::LoopRecord for the
/// definitions and RateStats for the figures.
struct RealtimeReport {
  /// The figures mean something: the graph runs on the wall clock, or on sim time paced to it
  /// (RunOptions::realtime). Without it nothing is recorded and the rest is empty.
  bool measured = false;
  double measured_s = 0.0;        ///< wall time from Graph::start to Graph::stop
  RateCriteria criteria;          ///< what every declared loop was judged by
  std::vector<LoopReport> loops;  ///< per component in file order, loops in declaration order
  /// Sim time only: how far the sim clock fell behind the wall clock (from its first advance on).
  bool sim_clock = false;
  ClockLagSummary clock_lag;
  /// The clock kept real time when its worst lag is below this: the shortest period of the
  /// declared loops, since a lag that long alone delays that loop by a whole period. 0: no loop is
  /// declared, the clock has no verdict.
  double max_clock_lag_s = 0.0;
  RateVerdict clock_verdict = RateVerdict::kNoFullWindow;
  /// kNotKept when a declared loop or the sim clock did not keep its rate; kKept when every
  /// declared loop and the clock did; else kNoFullWindow (too short, or nothing declared).
  RateVerdict verdict() const;
};

namespace detail {
class ComponentRuntime;
class RunFailures;
struct LoadedLibrary;
}  // namespace detail

/// The components of one process: loaded, constructed, wired and checked in the constructor; run
/// between start() and stop(). Destruction stops executors, destroys components, deletes their
/// DDS entities and unloads the libraries, in that order.
class Graph {
 public:
  Graph(GraphSpec spec, RunOptions options);
  ~Graph();
  Graph(const Graph&) = delete;
  Graph& operator=(const Graph&) = delete;

  void start();
  void stop();

  dds_domainid_t domain() const { return domain_; }
  Clock& clock() { return *clock_; }
  /// Null unless the graph runs on sim time.
  SimClock* sim_clock();
  /// Full names of the components running in this process, in file order.
  std::vector<std::string> component_names() const;
  /// Ports of a running component (by full name); throws if unknown.
  const std::vector<PortInfo>& ports(const std::string& full_name) const;
  /// The component object (for in-process tests), by full name; null if unknown.
  Component* component(const std::string& full_name) const;
  /// What the components reported with Context::fail_run so far ("/sim: lockstep: ..."), in order;
  /// empty while the run is valid. Thread-safe.
  std::vector<std::string> run_failures() const;
  /// The rate statistics of every component's timers and declared loops between start() and
  /// stop(), and the sim clock's lag (RealtimeReport). Call it after stop().
  RealtimeReport realtime_report(const RateCriteria& criteria = {}) const;
  const GraphSpec& spec() const { return spec_; }

 private:
  struct Instance;
  void construct();
  void check_wiring(bool whole_graph) const;
  void start_clock_source();

  GraphSpec spec_;
  RunOptions options_;
  std::unique_ptr<detail::RunFailures> failures_;  ///< before the components, which write to it
  dds_domainid_t domain_ = 0;
  std::unique_ptr<Clock> clock_;
  std::vector<std::unique_ptr<detail::LoadedLibrary>> libraries_;
  std::vector<std::unique_ptr<Instance>> instances_;
  struct ClockSource;
  std::unique_ptr<ClockSource> clock_source_;
  bool started_ = false;
  int64_t start_wall_ns_ = 0;  ///< steady clock, at the last start()
  int64_t stop_wall_ns_ = 0;   ///< steady clock, at the beginning of the last stop()
};

/// The seed a component of a run gets (Context::seed()): the run's seed mixed with the component's
/// full name (FNV-1a), so components differ and a harness can rebuild what a component drew.
std::uint64_t component_seed(std::uint64_t run_seed, const std::string& full_name);

/// A component library opened for what it registers (class name, params), without running it:
/// `tabv params`, and the checks of graph files in tests.
class ComponentLibrary {
 public:
  /// `library`: a name (as find_component_library looks it up in `dirs`) or a path (a tool's
  /// explicit argument: `tabv params ./libx.so`). Throws tabv::Error if it cannot be found, loaded
  /// or is not a component library of this ABI.
  explicit ComponentLibrary(const std::string& library, const std::vector<std::string>& dirs = {});
  ~ComponentLibrary();
  ComponentLibrary(const ComponentLibrary&) = delete;
  ComponentLibrary& operator=(const ComponentLibrary&) = delete;

  const std::string& path() const;
  std::string plugin() const;
  /// False when the class declares no `Params` type (its params cannot be listed).
  bool has_params() const;
  /// The class's params (empty without `Params`).
  std::vector<config::Field> params() const;
  /// Reads and checks `set` as the constructor would; throws tabv::Error on the first problem.
  /// Without `Params` nothing can be checked and this does nothing.
  void check_params(ParamSet* set) const;

 private:
  std::unique_ptr<detail::LoadedLibrary> lib_;
};

/// The component libraries (lib*.so with a tabv registration) in the default search path.
std::vector<std::string> installed_component_libraries();

/// Finds a component library. A name is looked up as lib<name>.so (or <name> if it ends in .so) in
/// the build's plugin directory (<directory of the running program>/../lib) first, then in `dirs`
/// in order, then in $TABV_LIBRARY_PATH, so that a graph's directories can add libraries but not
/// replace the build's own. A value with a '/' is a path (absolute, or relative to `base_dir`),
/// accepted only when `allow_paths`. Throws tabv::Error listing the places searched.
std::string find_component_library(const std::string& library, const std::string& base_dir,
                                   const std::vector<std::string>& dirs, bool allow_paths);

}  // namespace tabv
