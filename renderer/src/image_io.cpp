#include "geoloc/renderer/image_io.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "geoloc/scenes/input_file.h"

namespace geoloc::renderer {

std::size_t CheckImageHeader(const std::string& where, int width, int height, int depth,
                             int channels) {
  using scenes::InputError;
  const std::string size = std::to_string(width) + " x " + std::to_string(height) + " pixels";
  if (width <= 0 || height <= 0 || depth != 1) {
    throw InputError(where + ": the image header gives a size of " + size + " and depth " +
                     std::to_string(depth) + "; a 2-D image of at least 1 x 1 pixels is needed");
  }
  if (width > kMaxImageSide || height > kMaxImageSide) {
    throw InputError(where + ": the image is " + size + ", over the limit of " +
                     std::to_string(kMaxImageSide) + " pixels a side; downscale the image");
  }
  std::size_t pixels = 0;
  std::size_t values = 0;
  if (__builtin_mul_overflow(static_cast<std::size_t>(width), static_cast<std::size_t>(height),
                             &pixels) ||
      pixels > kMaxImagePixels) {
    throw InputError(where + ": the image is " + size + ", over the limit of " +
                     std::to_string(kMaxImagePixels) + " (2^26) pixels; downscale the image");
  }
  if (channels < 1 || channels > 4) {
    throw InputError(where + ": the image has " + std::to_string(channels) +
                     " channels; 1 to 4 channels (grey, grey + alpha, RGB, RGBA) are read");
  }
  if (__builtin_mul_overflow(pixels, static_cast<std::size_t>(channels), &values)) {
    throw InputError(where + ": the image's size overflows; downscale the image");
  }
  return values;
}

std::string ImageFormatOf(const unsigned char* bytes, std::size_t size) {
  static const unsigned char kPng[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static const unsigned char kJpeg[] = {0xff, 0xd8, 0xff};
  if (size >= sizeof kPng && std::memcmp(bytes, kPng, sizeof kPng) == 0) return "png";
  if (size >= sizeof kJpeg && std::memcmp(bytes, kJpeg, sizeof kJpeg) == 0) return "jpeg";
  return "";
}

void CheckImageFormat(const std::string& path, const std::string& what) {
  unsigned char head[8] = {};
  std::FILE* f = std::fopen(path.c_str(), "rb");
  const size_t got = f ? std::fread(head, 1, sizeof head, f) : 0;
  if (f) std::fclose(f);
  if (ImageFormatOf(head, got).empty()) {
    throw scenes::InputError(path + ": the " + what +
                             " is not a PNG or JPEG file (by its first bytes); save it as PNG "
                             "(8 or 16 bit, grey or colour) or JPEG");
  }
}

void WriteImageAtomically(const std::string& path, int width, int height, int channels,
                          const std::string& type, const void* data) {
  const std::filesystem::path target(path);
  if (target.has_parent_path() && !std::filesystem::is_directory(target.parent_path())) {
    throw std::runtime_error("cannot write " + path + ": directory " +
                             target.parent_path().string() + " does not exist");
  }
  OIIO::TypeDesc format = OIIO::TypeDesc::UINT8;
  if (type == "uint16") {
    format = OIIO::TypeDesc::UINT16;
  } else if (type == "float") {
    format = OIIO::TypeDesc::FLOAT;
  } else if (type != "uint8") {
    throw std::invalid_argument("WriteImageAtomically: unknown type " + type);
  }
  // The temporary keeps the extension: OpenImageIO picks the format from it.
  const std::string tmp = (target.parent_path() / (".tmp." + std::to_string(::getpid()) + "." +
                                                   target.filename().string()))
                              .string();
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw std::runtime_error("cannot write " + path + ": " + OIIO::geterror());
  OIIO::ImageSpec spec(width, height, channels, format);
  if (target.extension() == ".png") {
    spec.attribute("png:compressionLevel", 1);
    spec.attribute("png:filter", 0x20);  // PNG_FILTER_UP
  } else if (target.extension() == ".exr") {
    // OpenImageIO's OpenEXR writer stamps a missing DateTime with the clock
    // (the capDate attribute); an empty one keeps the bytes a function of the
    // pixels (same scenario and seed, same files).
    spec.attribute("DateTime", "");
  }
  if (!out->open(tmp, spec) || !out->write_image(format, data) || !out->close()) {
    const std::string why = out->geterror();
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + why);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + why);
  }
}

void WritePng(const std::string& path, const ImageU8& image) {
  WriteImageAtomically(path, image.width, image.height, image.channels, "uint8",
                       image.pixels.data());
}

std::string EncodePng(const ImageU8& image) {
  if (image.width <= 0 || image.height <= 0 || image.channels < 1 || image.channels > 4 ||
      image.pixels.size() !=
          static_cast<std::size_t>(image.width) * image.height * image.channels) {
    throw std::runtime_error("EncodePng: an empty image, or its pixels do not match its size");
  }
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
  void* proxy_ptr = &proxy;
  spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy_ptr);
  auto out = OIIO::ImageOutput::create("png");
  if (!out || !out->open("memory.png", spec) ||
      !out->write_image(OIIO::TypeDesc::UINT8, image.pixels.data()) || !out->close()) {
    throw std::runtime_error("cannot encode a PNG in memory: " +
                             (out ? out->geterror() : OIIO::geterror()));
  }
  return std::string(bytes.begin(), bytes.end());
}

std::string PngDataUri(const ImageU8& image) {
  return "data:image/png;base64," + OIIO::Strutil::base64_encode(EncodePng(image));
}

ImageFileInfo ReadImageInfo(const std::string& path) {
  scenes::CheckInputFile(path, scenes::kMaxImageFileBytes, "image file");
  CheckImageFormat(path, "image file");
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw scenes::InputError(path + ": cannot read the image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  CheckImageHeader(path, spec.width, spec.height, spec.depth, spec.nchannels);
  ImageFileInfo info;
  info.width = spec.width;
  info.height = spec.height;
  info.channels = spec.nchannels;
  info.bits = static_cast<int>(spec.format.size()) * 8;
  return info;
}

ImageU8 ReadImageU8(const std::string& path) {
  // Refuses a FIFO or device (which would hang OpenImageIO) and huge files.
  scenes::CheckInputFile(path, scenes::kMaxImageFileBytes, "image file");
  CheckImageFormat(path, "image file");
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw scenes::InputError(path + ": cannot read the image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  // The header alone, before anything is allocated or decoded.
  const std::size_t values =
      CheckImageHeader(path, spec.width, spec.height, spec.depth, spec.nchannels);
  ImageU8 image;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  image.pixels.resize(values);
  if (!in->read_image(0, 0, 0, image.channels, OIIO::TypeDesc::UINT8, image.pixels.data())) {
    throw scenes::InputError(path + ": cannot decode the image: " + in->geterror());
  }
  return image;
}

}  // namespace geoloc::renderer
