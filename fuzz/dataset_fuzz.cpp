// libFuzzer target: a flight dataset's text files read together
// (geoloc::harness::ReadDataset: the manifest, frames.csv, the navigation log,
// the camera calibration, checked against each other; docs/dataset-format.md).
//
// Input layout: four sections separated by NUL bytes, written as dataset.yaml,
// frames.csv, navigation.csv and camera.yaml in one private directory; a
// missing section is an empty file. Beside them the harness keeps one valid
// 320 x 240 grey PNG, frame.png, so that a frame list naming it gets past the
// frame-header check to the matching of frames to the log (the seeds,
// fuzz/make_seeds.py, name it; the example dataset's calibration is 320 x 240).
//
// Expected: a Dataset, or geoloc::scenes::InputError. Anything else — another
// exception, a crash, a sanitizer report, a hang — is a finding.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "geoloc/harness/dataset/dataset.h"
#include "geoloc/renderer/image_io.h"
#include "geoloc/scenes/input_file.h"

namespace {

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

// The directory WriteTempFile made (its returned path's parent).
std::string DirOf(const std::string& path) { return path.substr(0, path.rfind('/')); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> sections;
  std::size_t start = 0;
  while (sections.size() < 4) {
    const std::size_t nul = input.find('\0', start);
    if (nul == std::string::npos) {
      sections.push_back(start <= input.size() ? input.substr(start) : std::string());
      start = input.size() + 1;
    } else {
      sections.push_back(input.substr(start, nul - start));
      start = nul + 1;
    }
  }
  const std::string manifest_path = geoloc::fuzz::WriteTempFile(
      reinterpret_cast<const std::uint8_t*>(sections[0].data()), sections[0].size(), ".yaml");
  const std::string dir = DirOf(manifest_path);
  static const bool frame_written = [&dir] {
    geoloc::renderer::ImageU8 frame;
    frame.width = 320;
    frame.height = 240;
    frame.pixels.assign(320 * 240, 128);
    geoloc::renderer::WritePng(dir + "/frame.png", frame);
    return true;
  }();
  (void)frame_written;
  WriteFile(dir + "/frames.csv", sections[1]);
  WriteFile(dir + "/navigation.csv", sections[2]);
  WriteFile(dir + "/camera.yaml", sections[3]);
  try {
    const geoloc::harness::Dataset dataset = geoloc::harness::ReadDataset(manifest_path);
    (void)dataset;
    geoloc::fuzz::Accepted();
  } catch (const geoloc::scenes::InputError& e) {
    geoloc::fuzz::Rejected(e);
  }
  return 0;
}
