// Hostile image files for LoadTexture and ReadImageU8: each one is refused
// at once, on its file type, size or header, before anything is allocated
// or decoded, with an InputError naming the file and the limit.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "geoloc/renderer/image_io.h"
#include "geoloc/renderer/texture.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc_test/png_bytes.h"

namespace geoloc::renderer {
namespace {

using test::Bytes;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string TempDir() {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("geoloc_texture_hostile_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir.string();
}

// A valid 2x2 PNG whose IHDR then claims width x height (CRC fixed): the
// header of a decompression bomb, a few dozen bytes long.
std::string PngClaiming(const std::string& name, std::uint32_t width, std::uint32_t height) {
  const std::string path = TempDir() + "/" + name;
  const Bytes png = test::PngClaiming(width, height);
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  return path;
}

// The InputError's message from both readers (they must agree on what
// they refuse), failing the test for anything else or none, or for a
// refusal that is not immediate.
std::vector<std::string> ErrorsOf(const std::string& path) {
  std::vector<std::string> messages;
  const std::vector<std::function<void()>> readers = {
      [&] { LoadTexture(path, TextureWrap::kRepeat); }, [&] { ReadImageU8(path); }};
  for (const auto& read : readers) {
    const auto start = std::chrono::steady_clock::now();
    std::string message;
    try {
      read();
      ADD_FAILURE() << path << " was read";
    } catch (const scenes::InputError& e) {
      message = e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
    EXPECT_THAT(message, StartsWith(path));
    messages.push_back(message);
  }
  return messages;
}

void ExpectRefused(const std::string& path, const std::string& why) {
  SCOPED_TRACE(path);
  for (const std::string& m : ErrorsOf(path)) EXPECT_THAT(m, HasSubstr(why));
}

TEST(TextureHostile, DevicesFifosDirectoriesAndMissingFiles) {
  const std::string dir = TempDir();
  ExpectRefused("/dev/zero", "it is a character device; give a regular file");
  const std::string fifo = dir + "/fifo.png";
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ExpectRefused(fifo, "it is a FIFO");
  const std::string sub = dir + "/dir.png";
  std::filesystem::create_directories(sub);
  ExpectRefused(sub, "it is a directory");
  ExpectRefused(dir + "/missing.png", "No such file");
}

TEST(TextureHostile, HugeFilesAreNotOpened) {
  const std::string huge = TempDir() + "/huge.png";  // sparse: no disk used
  { std::ofstream touch(huge); }
  std::filesystem::resize_file(huge, scenes::kMaxImageFileBytes + 1);
  ExpectRefused(huge, "over the limit of 512 MiB");
  std::filesystem::remove(huge);
}

TEST(TextureHostile, ImageBombsAreRefusedOnTheirHeader) {
  ExpectRefused(PngClaiming("side.png", 30000, 30000),
                "30000 x 30000 pixels, over the limit of 16384 pixels a side");
  ExpectRefused(PngClaiming("wide.png", 16385, 1), "over the limit of 16384 pixels a side");
  ExpectRefused(PngClaiming("area.png", 10000, 10000), "over the limit of 67108864 (2^26) pixels");
}

TEST(TextureHostile, OnlyPngAndJpegAreRead) {
  // A 5-channel TIFF decodes fine, but only PNG and JPEG are read from user
  // files: the fuzzer found an EXR whose header makes OpenEXR allocate 2 GB.
  const std::string path = TempDir() + "/five.tif";
  const Bytes pixels(2 * 2 * 5, 9);
  WriteImageAtomically(path, 2, 2, 5, "uint8", pixels.data());
  ExpectRefused(path, "is not a PNG or JPEG file (by its first bytes)");
  const std::string exr =
      std::string(GEOLOC_SOURCE_DIR) + "/tests/renderer/data/exr_string_attribute_oom.exr";
  ExpectRefused(exr, "is not a PNG or JPEG file");
}

TEST(TextureHostile, MoreThanFourChannelsInTheHeader) {
  EXPECT_THROW(CheckImageHeader("x.png", 2, 2, 1, 5), scenes::InputError);
}

TEST(TextureHostile, UndecodableFiles) {
  const std::string path = TempDir() + "/garbage.png";
  std::ofstream(path) << "not an image at all";
  ExpectRefused(path, "is not a PNG or JPEG file");
  // A PNG signature followed by garbage: OpenImageIO's own error, as InputError.
  const std::string cut = TempDir() + "/cut.png";
  std::ofstream(cut, std::ios::binary) << "\x89PNG\r\n\x1a\ngarbage after the signature";
  ExpectRefused(cut, "cut.png: cannot");
}

TEST(TextureHostile, ImageHeaderBounds) {
  EXPECT_EQ(CheckImageHeader("x", kMaxImageSide, 4096, 1, 4), std::size_t{1} << 28);
  EXPECT_THROW(CheckImageHeader("x", 0, 1, 1, 1), scenes::InputError);
  EXPECT_THROW(CheckImageHeader("x", 1, -5, 1, 1), scenes::InputError);
  EXPECT_THROW(CheckImageHeader("x", 4, 4, 2, 1), scenes::InputError);
  EXPECT_THROW(CheckImageHeader("x", 4, 4, 1, 0), scenes::InputError);
  EXPECT_THROW(CheckImageHeader("x", kMaxImageSide, kMaxImageSide, 1, 1), scenes::InputError);
}

TEST(TextureHostile, BundledTexturesStillLoad) {
  const MipTexture t = LoadTexture(std::string(GEOLOC_SOURCE_DIR) + "/assets/ground_clutter.png",
                                   TextureWrap::kRepeat);
  EXPECT_EQ(t.width(), 512);
  EXPECT_EQ(t.height(), 512);
  const std::string path = TempDir() + "/round.png";
  const ImageU8 image{3, 2, 1, Bytes{0, 50, 100, 150, 200, 250}};
  WritePng(path, image);
  const ImageU8 back = ReadImageU8(path);
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.pixels, image.pixels);
}

}  // namespace
}  // namespace geoloc::renderer
