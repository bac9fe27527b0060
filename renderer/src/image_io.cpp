#include "geoloc/renderer/image_io.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace geoloc::renderer {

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

ImageU8 ReadImageU8(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw std::runtime_error("cannot read " + path + ": " + OIIO::geterror());
  ImageU8 image;
  image.width = in->spec().width;
  image.height = in->spec().height;
  image.channels = in->spec().nchannels;
  image.pixels.resize(static_cast<size_t>(image.width) * image.height * image.channels);
  if (!in->read_image(0, 0, 0, image.channels, OIIO::TypeDesc::UINT8, image.pixels.data())) {
    throw std::runtime_error("cannot read " + path + ": " + in->geterror());
  }
  return image;
}

}  // namespace geoloc::renderer
