#pragma once
// The independent MCAP reader of the bag tests: tests/bag/read_mcap.js with the @mcap/core npm
// package (tools/setup.sh installs it into build/npm), the checks every tabv recording must pass,
// and tests/bag/check_foxglove.js, which validates Foxglove channels against @foxglove/schemas.
// Needs TABV_NODE_EXE, TABV_SOURCE_DIR and TABV_BINARY_DIR defined by the test's CMake.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../process.hpp"

namespace tabv::test {

inline const std::string kMcapCoreModules = TABV_BINARY_DIR "/npm/node_modules";

/// Whether the reader can run; else *why says what is missing (the test skips with it).
inline bool mcap_core_available(std::string* why) {
  const std::string node = TABV_NODE_EXE;
  if (node.empty()) {
    *why = "node is not installed (tools/setup.sh installs Debian's nodejs and npm where there are none)";
    return false;
  }
  if (!std::filesystem::exists(kMcapCoreModules + "/@mcap/core/package.json")) {
    *why = "@mcap/core is not installed in " + kMcapCoreModules +
           " (tools/setup.sh installs it with npm; was the npm registry unreachable?)";
    return false;
  }
  return true;
}

/// The JSON that `node tests/bag/SCRIPT build/npm/node_modules FILE` prints (null, and a failure,
/// if it fails or prints no JSON).
inline nlohmann::json run_bag_script(const char* script, const std::string& file) {
  using namespace std::chrono_literals;
  ProcessResult r =
      run_process({TABV_NODE_EXE, std::string(TABV_SOURCE_DIR "/tests/bag/") + script, kMcapCoreModules, file}, 120s);
  EXPECT_EQ(r.code, 0) << script << ": " << r.out;
  if (r.code != 0) return {};
  try {
    return nlohmann::json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << script << "'s output is no JSON: " << e.what() << "\n" << r.out;
    return {};
  }
}

/// The file as the independent reader sees it (call mcap_core_available() first): magic, header,
/// schemas (their data parsed), channels, statistics, chunk indexes and every message's text.
inline nlohmann::json read_with_mcap_core(const std::string& file) { return run_bag_script("read_mcap.js", file); }

/// Whether Foxglove's JSON Schemas and the validator are installed too; else *why says what is
/// missing (the test skips with it).
inline bool foxglove_schemas_available(std::string* why) {
  if (!mcap_core_available(why)) return false;
  for (const char* package : {"@foxglove/schemas", "ajv"}) {
    if (!std::filesystem::exists(kMcapCoreModules + "/" + package + "/package.json")) {
      *why = std::string(package) + " is not installed in " + kMcapCoreModules +
             " (tools/setup.sh installs it with npm; was the npm registry unreachable?)";
      return false;
    }
  }
  return true;
}

/// Every foxglove.* channel of the file validated against Foxglove's own JSON Schema
/// (tests/bag/check_foxglove.js; call foxglove_schemas_available() first): per topic, "schema",
/// "messages", "invalid" and "first_error".
inline nlohmann::json validate_foxglove_channels(const std::string& file) {
  return run_bag_script("check_foxglove.js", file);
}

/// Expects every one of `topics` among the file's Foxglove channels, with messages, and no invalid
/// message on any Foxglove channel.
inline void expect_valid_foxglove(const std::string& file, const std::vector<std::string>& topics) {
  std::string why;
  if (!foxglove_schemas_available(&why)) {
    std::printf("skipping the check against Foxglove's schemas: %s\n", why.c_str());
    return;
  }
  const nlohmann::json v = validate_foxglove_channels(file);
  for (const std::string& topic : topics) {
    ASSERT_TRUE(v.contains(topic)) << topic << " is no Foxglove channel: " << v;
    EXPECT_GT(v.at(topic).at("messages").get<int>(), 0) << topic;
  }
  for (const auto& [topic, channel] : v.items()) {  // every Foxglove channel, listed or not
    EXPECT_EQ(channel.at("invalid").get<int>(), 0) << topic << ": " << channel.at("first_error");
  }
}

/// Checks what every tabv recording must satisfy (magic, index, statistics against the messages,
/// JSON Schemas titled by their names, JSON messages); returns the parsed messages of `topic`.
inline std::vector<nlohmann::json> check_file(const nlohmann::json& f, const std::string& topic) {
  using nlohmann::json;
  EXPECT_TRUE(f.at("magic").get<bool>());
  EXPECT_GE(f.at("chunkIndexes").get<int>(), 1);
  const json& st = f.at("statistics");
  EXPECT_FALSE(st.is_null());
  EXPECT_EQ(st.at("messageCount").get<std::size_t>(), f.at("messages").size());
  EXPECT_EQ(st.at("channelCount").get<std::size_t>(), f.at("channels").size());
  EXPECT_EQ(st.at("schemaCount").get<std::size_t>(), f.at("schemas").size());
  for (const json& s : f.at("schemas")) {
    EXPECT_EQ(s.at("encoding"), "jsonschema");
    EXPECT_EQ(s.at("data").at("title"), s.at("name"));
    EXPECT_EQ(s.at("data").at("type"), "object");
  }
  std::map<int, std::size_t> counted;
  std::vector<json> out;
  for (const json& m : f.at("messages")) {
    for (const json& c : f.at("channels")) {
      if (c.at("topic") == m.at("topic")) ++counted[c.at("id").get<int>()];
    }
    EXPECT_LE(std::stoull(m.at("publishTime").get<std::string>()), std::stoull(m.at("logTime").get<std::string>()));
    if (m.at("topic") == topic) out.push_back(json::parse(m.at("text").get<std::string>()));
  }
  for (const json& c : f.at("channels")) {
    const int id = c.at("id").get<int>();
    EXPECT_EQ(st.at("channelMessageCounts").value(std::to_string(id), std::size_t{0}), counted[id]) << c;
    EXPECT_EQ(c.at("messageEncoding"), "json");
  }
  return out;
}

}  // namespace tabv::test
