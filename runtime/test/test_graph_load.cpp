// Graph file loading and the checks made before anything runs. Each error test asserts the text.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "plugins/file_param.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/graph.hpp"
#include "test_util.hpp"

namespace tabv {
namespace {

namespace fs = std::filesystem;

std::string graph_error(const std::string& text, const std::string& path = "g.yaml") {
  test::isolate_dds();
  try {
    GraphSpec spec = parse_graph(text, path);
    RunOptions opts;
    opts.library_dirs = {test::lib_dir()};
    Graph g(std::move(spec), opts);
  } catch (const Error& e) {
    return e.what();
  }
  return "<no error>";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(GraphLoad, ParsesAllKeys) {
  const GraphSpec g = parse_graph(R"(
graph: demo
domain_id: 7
clock: sim
dds: {config: "<General/>"}
libraries: [lib, /abs/lib]
qos_profiles:
  fast: {reliability: best_effort, depth: 1}
components:
  - name: a
    namespace: /ns
    library: tabv_example_talker
    plugin: tabv::examples::Talker
    params: {rate_hz: 5}
    remap: {ping: /chatter}
    qos: {ping: fast}
  - name: b
    library: tabv_example_listener
    remap: [{from: ping, to: /chatter}]
    qos: {ping: {reliability: reliable, durability: transient_local, depth: 3}}
processes:
  - {name: p1, components: [a]}
  - {name: p2, components: [b]}
)",
                                  "/tmp/x/g.yaml");
  EXPECT_EQ(g.name, "demo");
  EXPECT_EQ(g.domain_id.value(), 7);
  EXPECT_EQ(g.clock, ClockType::kSim);
  EXPECT_EQ(g.dds_config, "<General/>");
  EXPECT_EQ(g.library_dirs, (std::vector<std::string>{"/tmp/x/lib", "/abs/lib"}));
  ASSERT_EQ(g.components.size(), 2u);
  EXPECT_EQ(g.components[0].full_name(), "/ns/a");
  EXPECT_EQ(g.components[0].remap.at("ping"), "/chatter");
  EXPECT_EQ(g.components[0].qos.at("ping"), (QosProfile{Reliability::kBestEffort, Durability::kVolatile, 1}));
  EXPECT_EQ(g.components[1].qos.at("ping"), (QosProfile{Reliability::kReliable, Durability::kTransientLocal, 3}));
  EXPECT_EQ(g.components[1].remap.at("ping"), "/chatter");
  EXPECT_EQ(g.components[0].line, 10);
  ASSERT_EQ(g.processes.size(), 2u);
  EXPECT_EQ(g.processes[1].components, std::vector<std::string>{"b"});
}

TEST(GraphLoad, MalformedYamlNamesFileAndLine) {
  const std::string path = "/tmp/tabv_test_malformed_" + std::to_string(getpid()) + ".yaml";
  {
    std::ofstream out(path);
    out << "components:\n  - name: a\n    library: [unclosed\n";
  }
  try {
    load_graph_file(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), path + ":")) << e.what();
    EXPECT_TRUE(contains(e.what(), "YAML syntax error")) << e.what();
  }
  std::remove(path.c_str());
}

TEST(GraphLoad, MissingFile) {
  EXPECT_THROW(load_graph_file("/nonexistent/graph.yaml"), Error);
  try {
    load_graph_file("/nonexistent/graph.yaml");
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/graph.yaml: cannot open graph file");
  }
}

TEST(GraphLoad, UnknownKeys) {
  EXPECT_EQ(graph_error("components: []\nnodes: []\n"),
            "g.yaml:2: key 'nodes' is unknown (known keys: graph, domain_id, clock, dds, libraries, qos_profiles, "
            "components, processes)");
  EXPECT_EQ(graph_error("components:\n  - name: a\n    library: x\n    parms: {}\n"),
            "g.yaml:4: key 'components[0].parms' is unknown (known keys: name, namespace, library, plugin, params, "
            "params_file, remap, qos)");
}

TEST(GraphLoad, DuplicateComponentName) {
  EXPECT_EQ(graph_error("components:\n  - {name: a, library: x}\n  - {name: a, library: y}\n"),
            "g.yaml:3: duplicate component name '/a'");
  // The same name in two namespaces is fine (parse only).
  EXPECT_NO_THROW(
      parse_graph("components:\n  - {name: a, library: x}\n  - {name: a, namespace: /n, library: y}\n", "g.yaml"));
}

TEST(GraphLoad, BadNamesAndValues) {
  EXPECT_EQ(graph_error("components:\n  - {name: a/b, library: x}\n"),
            "g.yaml:2: component name 'a/b' must be letters, digits and '_' (no '/')");
  EXPECT_EQ(graph_error("components:\n  - {name: a, namespace: ns, library: x}\n"),
            "g.yaml:2: namespace 'ns': a namespace starts with '/'");
  EXPECT_EQ(graph_error("clock: fast\ncomponents: []\n"), "g.yaml:1: key 'clock' expects wall or sim, got 'fast'");
  EXPECT_EQ(graph_error("domain_id: 300\ncomponents: []\n"),
            "g.yaml:1: key 'domain_id' = 300 is above its maximum 232");
  EXPECT_EQ(graph_error("domain_id: 4294967296\ncomponents: []\n"),
            "g.yaml:1: key 'domain_id' integer out of range: '4294967296'");
  EXPECT_EQ(graph_error("components:\n  - {name: a, library: x, qos: {ping: quick}}\n"),
            "g.yaml:2: qos of port 'ping': unknown QoS profile 'quick' (known: sensor, reliable, latched)");
  EXPECT_EQ(graph_error("components:\n  - {name: a}\n"), "g.yaml:2: key 'components[0].library' is required");
  EXPECT_EQ(graph_error("graph: x\n"), "g.yaml:1: key 'components' is required");
  EXPECT_EQ(graph_error("components:\n  - {name: a, library: x, qos: {ping: {depth: 0}}}\n"),
            "g.yaml:2: key 'components[0].qos.ping.depth' = 0 is below its minimum 1");
  EXPECT_EQ(graph_error("components:\n  - {name: a, library: x, remap: [{from: ping}]}\n"),
            "g.yaml:2: key 'components[0].remap[0].to' is required");
  EXPECT_EQ(graph_error("components:\n  - {name: a, library: x, remap: /x}\n"),
            "g.yaml:2: key 'components[0].remap' expects map of string or map[], got '/x'");
  EXPECT_EQ(graph_error("components:\n  - {name: a, library: x, remap: {ping: 'bad name'}}\n"),
            "g.yaml:2: remap to 'bad name': the name has the character ' ' (allowed: letters, digits, '_', '/', a "
            "leading '~/')");
  EXPECT_EQ(graph_error("components:\n  - {name: a, library: x}\nprocesses:\n  - {name: p, components: [z]}\n"),
            "g.yaml:4: process 'p' lists unknown component 'z'");
}

TEST(GraphLoad, UnknownLibrary) {
  const std::string e = graph_error("components:\n  - {name: a, library: no_such_component}\n");
  EXPECT_TRUE(contains(e, "g.yaml:2: component '/a': library 'no_such_component' not found (searched: ")) << e;
  EXPECT_TRUE(contains(e, test::lib_dir() + "/libno_such_component.so")) << e;
}

TEST(GraphLoad, LibraryWithoutRegistrationSymbol) {
  const std::string e = graph_error("components:\n  - {name: a, library: tabv_test_no_symbol}\n");
  EXPECT_TRUE(contains(e, "g.yaml:2: component '/a': library '")) << e;
  EXPECT_TRUE(contains(e,
                       "libtabv_test_no_symbol.so' is not a tabv component library: it has no symbol "
                       "tabv_component_v1 (register the class with TABV_REGISTER_COMPONENT)"))
      << e;
  // Refused from its file: it was never loaded, so its constructor never ran.
  EXPECT_EQ(std::getenv("TABV_TEST_NO_SYMBOL_LOADED"), nullptr);
}

TEST(GraphLoad, AbiVersionMismatch) {
  const std::string e = graph_error("components:\n  - {name: a, library: tabv_test_bad_abi}\n");
  EXPECT_TRUE(contains(e, "was built for component ABI version 999, this runtime has version " +
                              std::to_string(TABV_COMPONENT_ABI_VERSION) + ": rebuild the library"))
      << e;
  EXPECT_EQ(std::getenv("TABV_TEST_BAD_ABI_LOADED"), nullptr);
}

TEST(GraphLoad, NotAnElfFile) {
  const std::string dir = "/tmp/tabv_test_notelf_" + std::to_string(getpid());
  fs::create_directories(dir);
  std::ofstream(dir + "/libtabv_test_text.so") << "not a library\n";
  const std::string e = graph_error("libraries: [" + dir + "]\ncomponents:\n  - {name: a, library: tabv_test_text}\n");
  EXPECT_EQ(e, "g.yaml:3: component '/a': cannot load library: '" + dir +
                   "/libtabv_test_text.so' is not a 64-bit ELF shared library of this machine");
  fs::remove_all(dir);
}

TEST(GraphLoad, LibraryPathNeedsTheFlag) {
  const std::string path = test::lib_dir() + "/libtabv_example_talker.so";
  EXPECT_EQ(graph_error("components:\n  - name: a\n    library: " + path + "\n"),
            "g.yaml:3: component '/a': library '" + path +
                "' is a path: a graph names its libraries (lib<name>.so in the build's lib/ or a directory of "
                "'libraries:'); to load a file by its path, run with --allow-library-paths");
  EXPECT_TRUE(contains(graph_error("components:\n  - {name: a, library: ../lib/libtabv_example_talker.so}\n"),
                       "g.yaml:2: component '/a': library '../lib/libtabv_example_talker.so' is a path"));
  test::isolate_dds();
  RunOptions opts;
  opts.allow_library_paths = true;
  Graph g(parse_graph("components:\n  - name: a\n    library: " + path + "\n", "g.yaml"), opts);
  EXPECT_EQ(g.component_names(), std::vector<std::string>{"/a"});
}

TEST(GraphLoad, TheBuildsLibrariesComeBeforeTheGraphsDirectories) {
  // A graph directory holding a file named like a library of the build: the build's one is loaded.
  const std::string dir = "/tmp/tabv_test_libdir_" + std::to_string(getpid());
  fs::create_directories(dir);
  fs::copy_file(test::lib_dir() + "/libtabv_test_no_symbol.so", dir + "/libtabv_example_talker.so",
                fs::copy_options::overwrite_existing);
  // ... and a library only the graph directory has is found there.
  fs::copy_file(test::lib_dir() + "/libtabv_example_listener.so", dir + "/libtabv_test_extra_listener.so",
                fs::copy_options::overwrite_existing);
  test::isolate_dds();
  Graph g(parse_graph("libraries: [" + dir +
                          "]\ncomponents:\n  - {name: t, library: tabv_example_talker}\n"
                          "  - {name: l, library: tabv_test_extra_listener}\n",
                      "g.yaml"),
          RunOptions{});
  EXPECT_EQ(g.component_names(), (std::vector<std::string>{"/t", "/l"}));
  const std::string e = graph_error("libraries: [" + dir + "]\ncomponents:\n  - {name: a, library: nothing_here}\n");
  EXPECT_TRUE(contains(e, "library 'nothing_here' not found (searched: " + test::lib_dir() + "/libnothing_here.so, " +
                              dir + "/libnothing_here.so"))
      << e;
  fs::remove_all(dir);
}

TEST(GraphLoad, PluginMismatch) {
  const std::string e =
      graph_error("components:\n  - {name: a, library: tabv_example_talker, plugin: tabv::examples::Nope}\n");
  EXPECT_TRUE(contains(e, "plugin 'tabv::examples::Nope' is not in library")) << e;
  EXPECT_TRUE(contains(e, "(it registers 'tabv::examples::Talker')")) << e;
}

TEST(GraphLoad, UnknownParamKey) {
  EXPECT_EQ(graph_error("components:\n  - name: t\n    library: tabv_example_talker\n    params:\n      rat_hz: 5\n"),
            "g.yaml:5: component '/t': param 'rat_hz' is unknown (known params: rate_hz, text, samples, frame_id)");
}

TEST(GraphLoad, ParamOfWrongType) {
  EXPECT_EQ(graph_error("components:\n  - name: t\n    library: tabv_example_talker\n    params: {rate_hz: fast}\n"),
            "g.yaml:4: component '/t': param 'rate_hz' expects a number, got 'fast'");
}

TEST(GraphLoad, ParamsFileMergedAndInlineWins) {
  test::isolate_dds();
  const std::string pf = "/tmp/tabv_test_params_" + std::to_string(getpid()) + ".yaml";
  {
    std::ofstream out(pf);
    out << "rate_hz: 20\ntext: from_file\n";
  }
  GraphSpec spec = parse_graph("components:\n  - name: t\n    library: tabv_example_talker\n    params_file: " + pf +
                                   "\n    params: {text: inline}\n",
                               "g.yaml");
  EXPECT_EQ(spec.components[0].params["rate_hz"].as<double>(), 20.0);
  EXPECT_EQ(spec.components[0].params["text"].as<std::string>(), "inline");
  // A bad key in the params file is reported against that file.
  {
    std::ofstream out(pf);
    out << "rate_hz: 20\nbogus: 1\n";
  }
  const std::string e =
      graph_error("components:\n  - name: t\n    library: tabv_example_talker\n    params_file: " + pf + "\n");
  EXPECT_EQ(e, pf + ":2: component '/t': param 'bogus' is unknown (known params: rate_hz, text, samples, frame_id)");
  std::remove(pf.c_str());
}

TEST(GraphLoad, TwoTypesOnOneTopic) {
  const std::string e = graph_error(
      "components:\n  - {name: talker, library: tabv_example_talker}\n  - {name: odom, library: tabv_test_odom_pub}\n");
  EXPECT_EQ(e,
            "graph g.yaml: topic '/ping' has two types: component '/talker' (g.yaml:2) publishes tabv::msgs::Ping "
            "(port 'ping'), but component '/odom' (g.yaml:3) publishes tabv::msgs::Odometry (port 'ping')");
}

TEST(GraphLoad, RemapOrQosOfNoPort) {
  EXPECT_EQ(graph_error("components:\n  - name: t\n    library: tabv_example_talker\n    remap:\n      pnig: /x\n"),
            "g.yaml:5: component '/t': remap of 'pnig' matches no port of the component (its ports: ping)");
  EXPECT_EQ(graph_error("components:\n  - name: t\n    library: tabv_example_talker\n    remap:\n"
                        "      - {from: ping, to: /a}\n      - {from: /t/ping, to: /b}\n"),
            "g.yaml:6: component '/t': remap of '/t/ping' matches no port of the component (its ports: ping)");
  EXPECT_EQ(graph_error("components:\n  - name: t\n    library: tabv_example_talker\n    qos:\n"
                        "      ping: sensor\n      pong: reliable\n"),
            "g.yaml:6: component '/t': qos of 'pong' matches no port of the component (its ports: ping)");
  // A port by its name or its resolved name.
  test::isolate_dds();
  Graph g(parse_graph("components:\n  - {name: t, library: tabv_example_talker, remap: {/ping: /x}, qos: {/ping: "
                      "latched}}\n  - {name: l, library: tabv_example_listener, remap: {ping: /x}, qos: {ping: "
                      "latched}}\n",
                      "g.yaml"),
          RunOptions{});
  EXPECT_EQ(g.ports("/t").front().topic, "/x");
  EXPECT_EQ(g.ports("/t").front().qos, QosProfile::latched());
}

TEST(GraphLoad, IncompatibleQosNamesBothPorts) {
  EXPECT_EQ(graph_error("components:\n  - {name: t, library: tabv_example_talker, qos: {ping: sensor}}\n"
                        "  - {name: l, library: tabv_example_listener}\n"),
            "graph g.yaml: topic '/ping': component '/t' (g.yaml:2) publishes tabv::msgs::Ping (port 'ping') with "
            "QoS best_effort, volatile, keep_last 5, but component '/l' (g.yaml:3) subscribes tabv::msgs::Ping "
            "(port 'ping') with QoS reliable, volatile, keep_last 10: a best-effort writer never matches a "
            "reliable reader (give both ports one QoS with 'qos:')");
  EXPECT_TRUE(contains(graph_error("components:\n  - {name: t, library: tabv_example_talker}\n"
                                   "  - {name: l, library: tabv_example_listener, qos: {ping: latched}}\n"),
                       "a volatile writer never matches a transient-local reader"));
  // A writer offering more than the reader asks for matches.
  test::isolate_dds();
  EXPECT_NO_THROW(Graph(parse_graph("components:\n  - {name: t, library: tabv_example_talker, qos: {ping: latched}}\n"
                                    "  - {name: l, library: tabv_example_listener, qos: {ping: sensor}}\n",
                                    "g.yaml"),
                        RunOptions{}));
}

TEST(GraphLoad, RelativePathsResolveBesideTheGraphFileOnly) {
  test::isolate_dds();
  const std::string dir = "/tmp/tabv_test_paths_" + std::to_string(getpid());
  fs::create_directories(dir + "/data");
  std::ofstream(dir + "/data/x.yaml") << "a: 1\n";
  const std::string graph = dir + "/g.yaml";
  {
    Graph g(
        parse_graph("components:\n  - {name: f, library: tabv_test_file_param, params: {file: data/x.yaml}}\n", graph),
        RunOptions{});
    EXPECT_EQ(static_cast<test::FileParam*>(g.component("/f"))->resolved, dir + "/data/x.yaml");
  }
  // A file of the source tree, named relative to it, is not looked for there.
  EXPECT_EQ(graph_error("components:\n  - name: f\n    library: tabv_test_file_param\n    params:\n"
                        "      file: config/vehicle.yaml\n",
                        graph),
            graph + ":5: component '/f': param 'file': file 'config/vehicle.yaml' not found: '" + dir +
                "/config/vehicle.yaml' does not exist (a relative path resolves beside the graph file)");
  fs::remove_all(dir);
}

TEST(GraphLoad, UnconnectedRequiredInput) {
  EXPECT_EQ(graph_error("components:\n  - {name: listener, library: tabv_example_listener}\n"),
            "g.yaml:2: component '/listener': input 'ping' (topic '/ping', tabv::msgs::Ping) is not connected: no "
            "component of the graph publishes it (add a remap)");
}

TEST(GraphLoad, OnlyWithUnknownName) {
  test::isolate_dds();
  GraphSpec spec = parse_graph("components:\n  - {name: talker, library: tabv_example_talker}\n", "g.yaml");
  RunOptions opts;
  opts.library_dirs = {test::lib_dir()};
  opts.only = {"nobody"};
  try {
    Graph g(std::move(spec), opts);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "g.yaml: --only names 'nobody', which is neither a component nor a process of the graph (known: "
                 "talker)");
  }
}

}  // namespace
}  // namespace tabv
