// libFuzzer target: the scenario YAML loader with --set overrides
// (geoloc::scenes::LoadScenarioFromString, which also runs Scenario::Check()).
//
// Input layout: the YAML text up to the first NUL byte; after it, up to
// kMaxOverrides override strings ("path.to.key=value"), one per line. Seeds
// without a NUL are plain scenario files.
//
// Expected: a Scenario, or geoloc::scenes::InputError (ScenarioError is one).
// Anything else — another exception, a crash, a sanitizer report, a hang —
// is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/scenario_loader.h"

namespace {
constexpr std::size_t kMaxOverrides = 8;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const std::string yaml = input.substr(0, nul);
  std::vector<std::string> overrides;
  if (nul != std::string::npos) {
    std::size_t start = nul + 1;
    while (start <= input.size() && overrides.size() < kMaxOverrides) {
      std::size_t end = input.find('\n', start);
      if (end == std::string::npos) end = input.size();
      overrides.push_back(input.substr(start, end - start));
      start = end + 1;
    }
  }
  try {
    const geoloc::scenes::Scenario scenario =
        geoloc::scenes::LoadScenarioFromString(yaml, "fuzz.yaml", overrides);
    (void)scenario;
    geoloc::fuzz::Accepted();
  } catch (const geoloc::scenes::InputError& e) {
    geoloc::fuzz::Rejected(e);
    // A clear rejection of bad input: what the loader should do.
  }
  return 0;
}
