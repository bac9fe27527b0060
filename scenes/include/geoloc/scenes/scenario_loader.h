#pragma once
// Reads a scenario YAML file (docs/scenario-format.md). Unknown keys, wrong
// types and out-of-range values are errors that name the file, the line and
// the key, and say what would fix them.
#include <stdexcept>
#include <string>
#include <vector>

#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::scenes {

// Thrown for any problem with a scenario file or an override.
class ScenarioError : public InputError {
 public:
  using InputError::InputError;
};

// `overrides` are "path.to.key=value" strings (the CLI's --set), applied to
// the YAML tree before it is read, so they are checked like file content.
// An override naming an unknown key is an error. A path may address a list
// item by its index, "world.tags[1].size_m=2" (an index past the end, or
// into something that is not a list, is an error naming the override).
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

// The same, from YAML text; `source_name` stands in for the file name in errors.
Scenario LoadScenarioFromString(const std::string& yaml_text, const std::string& source_name,
                                const std::vector<std::string>& overrides = {});

// The scenario text as read: the YAML tree of `yaml_text` with `overrides`
// applied, written back as YAML (comments and layout are not kept). It loads
// to the same scenario, so a study can record exactly what it ran. Throws
// ScenarioError like LoadScenarioFromString for a syntax error or a bad
// override; it does not check the keys (load it for that).
std::string OverriddenScenarioText(const std::string& yaml_text, const std::string& source_name,
                                   const std::vector<std::string>& overrides);

}  // namespace geoloc::scenes
