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
// An override naming an unknown key is an error.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

// The same, from YAML text; `source_name` stands in for the file name in errors.
Scenario LoadScenarioFromString(const std::string& yaml_text, const std::string& source_name,
                                const std::vector<std::string>& overrides = {});

}  // namespace geoloc::scenes
