// renderer::EncodePng / PngDataUri: the bytes decode (libpng through
// OpenImageIO's file reader) to the same pixels; the data URI is the
// RFC 2397 base64 form of those bytes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "geoloc/renderer/image_io.h"

namespace geoloc::renderer {
namespace {

// RFC 4648 base64 decoding, written for this test only.
std::string DecodeBase64(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned bits = 0;
  int count = 0;
  for (char c : text) {
    if (c == '=') break;
    bits = (bits << 6) | static_cast<unsigned>(alphabet.find(c));
    count += 6;
    if (count >= 8) {
      count -= 8;
      out += static_cast<char>((bits >> count) & 0xff);
    }
  }
  return out;
}

TEST(EncodePng, DecodesToTheSamePixelsAndTheDataUriCarriesTheBytes) {
  for (int channels : {1, 3}) {
    ImageU8 image;
    image.width = 37;
    image.height = 11;
    image.channels = channels;
    for (int i = 0; i < 37 * 11 * channels; ++i) {
      image.pixels.push_back(static_cast<std::uint8_t>(i * 31 + 7));
    }
    const std::string png = EncodePng(image);
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("encode_png_" + std::to_string(::getpid()) + ".png"))
                                 .string();
    std::ofstream(path, std::ios::binary) << png;
    const ImageU8 back = ReadImageU8(path);
    std::remove(path.c_str());
    EXPECT_EQ(back.width, image.width);
    EXPECT_EQ(back.height, image.height);
    EXPECT_EQ(back.channels, channels);
    EXPECT_EQ(back.pixels, image.pixels);
    const std::string uri = PngDataUri(image);
    const std::string prefix = "data:image/png;base64,";
    ASSERT_EQ(uri.rfind(prefix, 0), 0u);
    EXPECT_EQ(DecodeBase64(uri.substr(prefix.size())), png);
  }
}

TEST(EncodePng, RefusesAnImageWhosePixelsDoNotMatchItsSize) {
  ImageU8 image;
  image.width = 4;
  image.height = 4;
  image.pixels.resize(3);
  EXPECT_THROW(EncodePng(image), std::runtime_error);
  EXPECT_THROW(EncodePng(ImageU8{}), std::runtime_error);
}

}  // namespace
}  // namespace geoloc::renderer
