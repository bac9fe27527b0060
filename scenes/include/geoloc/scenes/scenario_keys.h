#pragma once
// The keys of the scenario format as the loader reads them, block by block:
// what tests/scenes/scenario_doc_test.cpp holds docs/scenario-format.md to.
#include <map>
#include <string>
#include <vector>

namespace geoloc::scenes {

// Loads `yaml_text` like LoadScenarioFromString (throwing ScenarioError the
// same way) and returns, for every block it read, the keys that block may
// hold: "" for the top level, "camera", "flight.line", "world.tags[]" for
// each item of a list. Blocks the text does not reach are not listed.
std::map<std::string, std::vector<std::string>> ScenarioKeysRead(const std::string& yaml_text,
                                                                 const std::string& source_name);

}  // namespace geoloc::scenes
