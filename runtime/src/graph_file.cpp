// Graph files: the keys (read by the config loader, tabv/config/config.hpp), then the checks the
// loader cannot make (names, references between entries), then the GraphSpec the runtime builds.
// See runtime/include/tabv/runtime/graph.hpp for the format.
#include <filesystem>
#include <set>
#include <variant>

#include "tabv/config/config.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/graph.hpp"
#include "tabv/runtime/names.hpp"

namespace tabv::config {
template <>
struct EnumNames<ClockType> {
  static constexpr std::pair<ClockType, const char*> kValues[] = {{ClockType::kWall, "wall"}, {ClockType::kSim, "sim"}};
};
template <>
struct EnumNames<Reliability> {
  static constexpr std::pair<Reliability, const char*> kValues[] = {{Reliability::kReliable, "reliable"},
                                                                    {Reliability::kBestEffort, "best_effort"}};
};
template <>
struct EnumNames<Durability> {
  static constexpr std::pair<Durability, const char*> kValues[] = {{Durability::kVolatile, "volatile"},
                                                                   {Durability::kTransientLocal, "transient_local"}};
};
}  // namespace tabv::config

namespace tabv {
namespace {

namespace fs = std::filesystem;

// ---- the keys ------------------------------------------------------------------------------------

/// An inline QoS profile; missing keys keep those of the `reliable` profile.
struct QosSpec {
  std::optional<Reliability> reliability;
  std::optional<Durability> durability;
  std::optional<int> depth;
  template <class V>
  void visit(V& v) {
    v("reliability", reliability, {"", {}, {}, "reliable or best_effort"});
    v("durability", durability, {"", {}, {}, "volatile or transient_local"});
    v("depth", depth, {"", 1, 10000, "history depth (keep last)"});
  }
  QosProfile profile() const {
    QosProfile q = QosProfile::reliable();
    if (reliability) q.reliability = *reliability;
    if (durability) q.durability = *durability;
    if (depth) q.depth = *depth;
    return q;
  }
};

/// A profile by name (a built-in one or one of qos_profiles) or inline.
using QosValue = std::variant<std::string, QosSpec>;

struct RemapEntry {
  std::string from;
  std::string to;
  template <class V>
  void visit(V& v) {
    v("from", from, {"", {}, {}, "port or resolved name", config::kRequired});
    v("to", to, {"", {}, {}, "topic", config::kRequired});
  }
};

/// remap: {port: topic} or [{from: port, to: topic}, ...].
using RemapValue = std::variant<std::map<std::string, std::string>, std::vector<RemapEntry>>;

struct ComponentEntry {
  std::string name;
  std::string ns = "/";
  std::string library;
  std::string plugin;
  YAML::Node params;
  std::string params_file;
  RemapValue remap;
  std::map<std::string, QosValue> qos;
  template <class V>
  void visit(V& v) {
    v("name", name, {"", {}, {}, "unique within its namespace", config::kRequired});
    v("namespace", ns, {"", {}, {}, "namespace, default /"});
    v("library", library, {"", {}, {}, "lib<name>.so in the search path, or a path to a .so", config::kRequired});
    v("plugin", plugin, {"", {}, {}, "registered class the library must hold"});
    v("params", params, {"", {}, {}, "the component's params (inline values win over params_file)"});
    v("params_file", params_file, {"", {}, {}, "params file, relative to the graph file"});
    v("remap", remap, {"", {}, {}, "port or resolved name -> topic"});
    v("qos", qos, {"", {}, {}, "port -> profile name or inline profile"});
  }
};

struct ProcessEntry {
  std::string name;
  std::vector<std::string> components;
  template <class V>
  void visit(V& v) {
    v("name", name, {"", {}, {}, "process name for tabv run --only", config::kRequired});
    v("components", components, {"", {}, {}, "components run by the process", config::kRequired});
  }
};

struct DdsSpec {
  std::string config;
  template <class V>
  void visit(V& v) {
    v("config", config, {"", {}, {}, "Cyclone DDS XML, replaces the loopback default"});
  }
};

struct GraphFileSpec {
  std::string graph;
  std::optional<int> domain_id;
  ClockType clock = ClockType::kWall;
  DdsSpec dds;
  std::vector<std::string> libraries;
  std::map<std::string, QosSpec> qos_profiles;
  std::vector<ComponentEntry> components;
  std::vector<ProcessEntry> processes;
  template <class V>
  void visit(V& v) {
    v("graph", graph, {"", {}, {}, "graph name"});
    v("domain_id", domain_id, {"", 0, 232, "DDS domain (--domain overrides it)"});
    v("clock", clock, {"", {}, {}, "wall or sim (time from /clock)"});
    v("dds", dds, {"", {}, {}, "DDS settings"});
    v("libraries", libraries, {"", {}, {}, "extra component search paths, relative to the graph file"});
    v("qos_profiles", qos_profiles, {"", {}, {}, "named QoS profiles besides sensor, reliable, latched"});
    v("components", components, {"", {}, {}, "the components", config::kRequired});
    v("processes", processes, {"", {}, {}, "split for tabv run --only"});
  }
};

// ---- the checks and the GraphSpec, step by step ----------------------------------------------------

class GraphFileReader {
 public:
  GraphFileReader(const YAML::Node& root, const std::string& path)
      : root_(root),
        path_(path),
        src_(path.empty() ? "<graph>" : path),
        base_(path.empty() ? fs::current_path() : fs::absolute(fs::path(path)).parent_path()) {}

  GraphSpec read() {
    if (!root_ || root_.IsNull()) throw Error(src_.file() + ": the graph file is empty");
    const GraphFileSpec file = config::load_node<GraphFileSpec>(root_, src_);
    GraphSpec g;
    g.path = path_;
    g.name = file.graph;
    g.domain_id = file.domain_id;
    g.clock = file.clock;
    g.dds_config = file.dds.config;
    for (const std::string& dir : file.libraries) {
      const fs::path d(dir);
      g.library_dirs.push_back((d.is_absolute() ? d : base_ / d).lexically_normal().string());
    }
    for (const auto& [name, q] : file.qos_profiles) named_qos_[name] = q.profile();
    std::set<std::string> full_names;
    for (std::size_t i = 0; i < file.components.size(); ++i) {
      ComponentSpec c = component(file.components[i], "components[" + std::to_string(i) + "]");
      if (!full_names.insert(c.full_name()).second) {
        fail("components[" + std::to_string(i) + "].name", "duplicate component name '" + c.full_name() + "'");
      }
      g.components.push_back(std::move(c));
    }
    processes(file.processes, &g);
    return g;
  }

 private:
  YAML::Node at(const std::string& path) const { return config::detail::node_at(root_, path); }
  int line_of(const std::string& path) const { return at(path).Mark().line + 1; }
  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    const YAML::Node node = at(path);
    throw Error(src_.file() + (node.Mark().line >= 0 ? ":" + std::to_string(node.Mark().line + 1) : "") + ": " + what);
  }

  static bool valid_component_name(const std::string& name) {
    if (name.empty()) return false;
    for (char ch : name) {
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_') return false;
    }
    return true;
  }

  ComponentSpec component(const ComponentEntry& e, const std::string& key) {
    ComponentSpec c;
    c.line = at(key).Mark().line + 1;
    c.name = e.name;
    if (!valid_component_name(c.name)) {
      fail(key + ".name", "component name '" + c.name + "' must be letters, digits and '_' (no '/')");
    }
    c.ns = e.ns;
    std::string why;
    if (!is_valid_namespace(c.ns, &why)) fail(key + ".namespace", "namespace '" + c.ns + "': " + why);
    c.library = e.library;
    c.library_line = line_of(key + ".library");
    c.plugin = e.plugin;
    params(e, key, &c);
    remaps(e.remap, key + ".remap", &c);
    for (const auto& [port, value] : e.qos) {
      c.qos[port] = qos(value, key + ".qos." + port, port);
      c.qos_lines[port] = line_of(key + ".qos." + port);
    }
    return c;
  }

  // params_file first, then the inline params over it; keys keep their original nodes so that
  // messages about them name their own file and line.
  void params(const ComponentEntry& e, const std::string& key, ComponentSpec* c) const {
    YAML::Node merged(YAML::NodeType::Map);
    c->params_source = src_.file();
    auto put = [&merged](const YAML::Node& k, const YAML::Node& v) {
      merged.remove(k.Scalar());
      merged[k] = v;
    };
    if (!e.params_file.empty()) {
      fs::path file = e.params_file;
      if (!file.is_absolute()) file = base_ / file;
      const YAML::Node loaded = config::parse_file(file.string(), "params file of component '" + c->name + "'");
      if (loaded && !loaded.IsNull()) {
        if (!loaded.IsMap()) {
          throw Error(file.string() + ":" + std::to_string(loaded.Mark().line + 1) +
                      ": a params file must be a map of name: value");
        }
        config::detail::check_no_duplicates(config::Source(file.string()), loaded, "");
        for (const auto& kv : loaded) {
          put(kv.first, kv.second);
          c->param_files[kv.first.Scalar()] = file.string();
        }
      }
    }
    if (e.params && !e.params.IsNull()) {
      if (!e.params.IsMap()) fail(key + ".params", "params must be a map of name: value");
      config::detail::check_no_duplicates(src_, e.params, key + ".params");
      for (const auto& kv : e.params) {
        put(kv.first, kv.second);
        c->param_files.erase(kv.first.Scalar());
      }
    }
    c->params = merged;
  }

  void remaps(const RemapValue& remap, const std::string& key, ComponentSpec* c) const {
    auto add = [&](const std::string& from, const std::string& to, const std::string& at_from,
                   const std::string& at_to) {
      std::string why;
      if (!is_valid_topic_name(from, &why)) fail(at_from, "remap of '" + from + "': " + why);
      if (!is_valid_topic_name(to, &why)) fail(at_to, "remap to '" + to + "': " + why);
      c->remap[from] = to;
      c->remap_lines[from] = line_of(at_from);
    };
    if (const auto* map = std::get_if<std::map<std::string, std::string>>(&remap)) {
      for (const auto& [from, to] : *map) add(from, to, key + "." + from, key + "." + from);
    } else {
      const auto& list = std::get<std::vector<RemapEntry>>(remap);
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string k = key + "[" + std::to_string(i) + "]";
        add(list[i].from, list[i].to, k + ".from", k + ".to");
      }
    }
  }

  QosProfile qos(const QosValue& value, const std::string& key, const std::string& port) const {
    if (const auto* inline_profile = std::get_if<QosSpec>(&value)) return inline_profile->profile();
    const std::string& name = std::get<std::string>(value);
    if (auto it = named_qos_.find(name); it != named_qos_.end()) return it->second;
    try {
      return QosProfile::by_name(name);
    } catch (const Error&) {
      std::string known = "sensor, reliable, latched";
      for (const auto& [k, v] : named_qos_) known += ", " + k;
      fail(key, "qos of port '" + port + "': unknown QoS profile '" + name + "' (known: " + known + ")");
    }
  }

  void processes(const std::vector<ProcessEntry>& entries, GraphSpec* g) const {
    std::set<std::string> assigned, names;
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const std::string key = "processes[" + std::to_string(i) + "]";
      const ProcessEntry& e = entries[i];
      if (!names.insert(e.name).second) fail(key + ".name", "duplicate process name '" + e.name + "'");
      ProcessSpec proc;
      proc.name = e.name;
      for (std::size_t k = 0; k < e.components.size(); ++k) {
        const std::string& name = e.components[k];
        const std::string at_name = key + ".components[" + std::to_string(k) + "]";
        bool known = false;
        for (const auto& c : g->components) known = known || c.name == name || c.full_name() == name;
        if (!known) fail(at_name, "process '" + e.name + "' lists unknown component '" + name + "'");
        if (!assigned.insert(name).second) fail(at_name, "component '" + name + "' is listed in more than one process");
        proc.components.push_back(name);
      }
      g->processes.push_back(std::move(proc));
    }
  }

  YAML::Node root_;
  std::string path_;
  config::Source src_;
  fs::path base_;
  std::map<std::string, QosProfile> named_qos_;
};

}  // namespace

std::string ComponentSpec::full_name() const { return full_component_name(ns, name); }

std::string GraphSpec::where(const ComponentSpec& c) const { return where(c.line); }

std::string GraphSpec::where(int line) const {
  return (path.empty() ? std::string("<graph>") : path) + ":" + std::to_string(line);
}

GraphSpec parse_graph(const std::string& text, const std::string& path) {
  return GraphFileReader(config::parse_text(text, path.empty() ? "<graph>" : path), path).read();
}

GraphSpec load_graph_file(const std::string& path) {
  return GraphFileReader(config::parse_file(path, "graph file"), path).read();
}

}  // namespace tabv
