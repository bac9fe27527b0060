// docs/scenario-format.md is the contract of the scenario format: every key
// the loader reads is in the doc's table for its block, every key a table
// lists is one the loader reads, and every example loads. The loader's own
// lists (what each checked_yaml::Block accepts) come from
// ScenarioKeysRead over the doc's examples and every bundled scenario; the
// doc is parsed here, heading by heading.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "geoloc/scenes/scenario_keys.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::scenes {
namespace {

const std::string kDoc = "docs/scenario-format.md";

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

struct DocTable {
  int heading_line = 0;  // 1-based
  std::string heading;
  std::map<std::string, int> keys;  // key -> line
};

// The key tables of the doc: a heading that names a block in backticks
// ("### `camera`", "#### `world.tags[]`", or "### Top level" for the top
// level), then the first table whose header starts with "| key"; its
// first column's backticked words are the keys.
std::map<std::string, DocTable> ParseKeyTables(const std::string& text) {
  std::map<std::string, DocTable> tables;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  std::string block;
  bool have_block = false, in_table = false, in_fence = false;
  const std::regex heading(R"(^#{2,4} +(.*)$)");
  const std::regex named(R"(^`([a-z_.\[\]]+)`)");
  const std::regex word("`([a-z_0-9]+)`");
  while (std::getline(in, line)) {
    ++number;
    if (line.rfind("```", 0) == 0) in_fence = !in_fence;
    if (in_fence) continue;
    std::smatch m;
    if (std::regex_match(line, m, heading)) {
      const std::string title = m[1];
      std::smatch n;
      in_table = false;
      have_block = true;
      if (title == "Top level") {
        block = "";
      } else if (std::regex_search(title, n, named)) {
        block = n[1];
      } else {
        have_block = false;
      }
      if (have_block) {
        EXPECT_EQ(tables.count(block), 0u)
            << kDoc << ":" << number << ": a second table for '" << block << "'";
        tables[block].heading_line = number;
        tables[block].heading = line;
      }
      continue;
    }
    if (!have_block) continue;
    if (line.rfind("| key", 0) == 0 && tables[block].keys.empty()) {
      in_table = true;
      continue;
    }
    if (in_table && line.rfind("|", 0) != 0) {
      in_table = false;
      have_block = false;  // the first table only
      continue;
    }
    if (!in_table || line.rfind("|---", 0) == 0) continue;
    const std::string first = line.substr(1, line.find('|', 1) - 1);
    for (std::sregex_iterator it(first.begin(), first.end(), word), end; it != end; ++it) {
      tables[block].keys[(*it)[1]] = number;
    }
  }
  for (auto it = tables.begin(); it != tables.end();) {
    it = it->second.keys.empty() ? tables.erase(it) : std::next(it);
  }
  return tables;
}

// The doc's ```yaml examples, each with its first line.
std::vector<std::pair<int, std::string>> YamlExamples(const std::string& text) {
  std::vector<std::pair<int, std::string>> examples;
  std::istringstream in(text);
  std::string line;
  int number = 0, start = 0;
  bool in_yaml = false;
  std::string body;
  while (std::getline(in, line)) {
    ++number;
    if (!in_yaml && line == "```yaml") {
      in_yaml = true;
      start = number + 1;
      body.clear();
    } else if (in_yaml && line.rfind("```", 0) == 0) {
      in_yaml = false;
      examples.emplace_back(start, body);
    } else if (in_yaml) {
      body += line + "\n";
    }
  }
  return examples;
}

std::string Name(const std::string& block) { return block.empty() ? "(top level)" : block; }

// The doc's examples of each flight path are `flight:` blocks alone; they
// are completed into a scenario as tests/scenes/flight_paths_loader_test.cpp
// completes them.
std::string Whole(const std::string& example) {
  if (example.rfind("flight:", 0) != 0) return example;
  return "maneuver: loiter\n"
         "geodetic_origin: {latitude_deg: 1.2966, longitude_deg: 103.7764, height_m: 10}\n"
         "camera: {mount: side, width_px: 640, height_px: 480, fov_deg: 60}\n"
         "goi: {}\n"
         "target: {shot_time_s: 0}\n" +
         example;
}

TEST(ScenarioDoc, EveryKeyTheLoaderReadsIsDocumentedAndTheReverse) {
  const std::string root = GEOLOC_SOURCE_DIR;
  const std::string doc_text = ReadText(root + "/" + kDoc);
  const std::map<std::string, DocTable> doc = ParseKeyTables(doc_text);
  ASSERT_GE(doc.size(), 15u) << "the parser found too few key tables in " << kDoc;

  // What the loader reads, over every example of the doc (each must load)
  // and every bundled scenario.
  std::map<std::string, std::vector<std::string>> loader;
  auto read = [&loader](const std::string& text, const std::string& name) {
    try {
      for (const auto& [block, keys] : ScenarioKeysRead(text, name)) loader[block] = keys;
    } catch (const ScenarioError& e) {
      ADD_FAILURE() << "an example does not load: " << e.what();
    }
  };
  const auto examples = YamlExamples(doc_text);
  ASSERT_GE(examples.size(), 3u);
  for (const auto& [line, text] : examples) read(Whole(text), kDoc + ":" + std::to_string(line));
  namespace fs = std::filesystem;
  for (const char* dir : {"scenes/paper", "scenes/tags", "scenes/templates"}) {
    for (const auto& entry : fs::directory_iterator(fs::path(root) / dir)) {
      if (entry.path().extension() == ".yaml")
        read(ReadText(entry.path().string()), entry.path().string());
    }
  }

  for (const auto& [block, keys] : loader) {
    const auto table = doc.find(block);
    if (table == doc.end()) {
      ADD_FAILURE() << "block '" << Name(block) << "' (read by the loader) has no key table in "
                    << kDoc << ": add a heading #### `" << block
                    << "` followed by a | key | type | unit | default | range | table";
      continue;
    }
    for (const std::string& key : keys) {
      EXPECT_EQ(table->second.keys.count(key), 1u)
          << "key '" << key << "' of '" << Name(block)
          << "' is read by the loader but missing from " << kDoc << ": add a row `" << key
          << "` to the table under '" << table->second.heading << "' (line "
          << table->second.heading_line << ")";
    }
  }
  for (const auto& [block, table] : doc) {
    const auto read_keys = loader.find(block);
    if (read_keys == loader.end()) {
      ADD_FAILURE() << kDoc << ":" << table.heading_line << ": block '" << Name(block)
                    << "' is documented, but no example or bundled scenario reaches it (or the "
                       "loader has no such block): add a ```yaml example that uses it";
      continue;
    }
    const std::set<std::string> known(read_keys->second.begin(), read_keys->second.end());
    for (const auto& [key, line] : table.keys) {
      EXPECT_EQ(known.count(key), 1u)
          << kDoc << ":" << line << ": documents '" << Name(block) << "." << key
          << "', which the loader does not read: remove the row or correct the key's name";
    }
  }
}

TEST(ScenarioDoc, KeysReadAreThoseOfEachBlockVisited) {
  const auto keys = ScenarioKeysRead(
      "maneuver: overflight\n"
      "camera: {mount: forward, width_px: 64, height_px: 48, fov_deg: 60}\n"
      "flight: {path: line, line: {}}\n"
      "goi: {}\n"
      "target: {shot_time_s: 1}\n"
      "world: {tags: [{id: 0, size_m: 1}, {id: 1, size_m: 1, north_m: 5}]}\n",
      "x.yaml");
  EXPECT_EQ(keys.count("flight.arc"), 0u);  // not in this file
  ASSERT_EQ(keys.count("world.tags[]"), 1u);
  ASSERT_EQ(keys.count("flight.line"), 1u);
  EXPECT_EQ(keys.at("flight.line"),
            (std::vector<std::string>{"start_north_m", "start_east_m", "heading_deg", "length_m"}));
  EXPECT_THROW(ScenarioKeysRead("maneuver: overflight\n", "x.yaml"), ScenarioError);
}

}  // namespace
}  // namespace geoloc::scenes
