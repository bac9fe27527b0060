#include "geoloc/renderer/film.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include "geoloc/renderer/image_io.h"
#include "renderer_test_support.h"

namespace geoloc::renderer {
namespace {

using ::testing::HasSubstr;
using namespace test;

TEST(Film, WritesDepthAndMaskFiles) {
  const EmbreeFrameRenderer r(Bundled(), 2);
  const RenderedFrame frame = r.Render(50);
  const std::string dir = TempDir("files");
  frame.films.at(0).WriteDepthExr(dir + "/depth.exr");
  frame.films.at(0).WriteTagMask(dir + "/mask.png");
  WritePng(dir + "/frame.png", frame.image);
  const ImageU8 back = ReadImageU8(dir + "/frame.png");
  EXPECT_EQ(back.pixels, frame.image.pixels);
  EXPECT_TRUE(std::filesystem::file_size(dir + "/depth.exr") > 0);
  EXPECT_TRUE(std::filesystem::file_size(dir + "/mask.png") > 0);
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    EXPECT_THAT(entry.path().filename().string(), ::testing::Not(HasSubstr(".tmp.")));
  }
  std::filesystem::remove_all(dir);
}

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Determinism covers image bytes: OpenEXR would stamp each file with the
// wall-clock time (its capDate attribute) unless told otherwise, so two
// writes of one depth buffer a second apart must be the same file.
TEST(Film, DepthExrBytesDoNotDependOnTheTimeOfWriting) {
  const EmbreeFrameRenderer r(Bundled(), 2);
  const RenderedFrame frame = r.Render(50);
  const std::string dir = TempDir("exr_bytes");
  frame.films.at(0).WriteDepthExr(dir + "/a.exr");
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // the stamp's resolution: 1 s
  frame.films.at(0).WriteDepthExr(dir + "/b.exr");
  const std::string a = Bytes(dir + "/a.exr");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, Bytes(dir + "/b.exr"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace geoloc::renderer
