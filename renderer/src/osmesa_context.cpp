#include "geoloc/renderer/osmesa_context.h"

#include <GL/gl.h>
#include <GL/glext.h>

#include <cstdlib>
#include <cstring>
#include <vector>

namespace geoloc::renderer {
namespace {

constexpr const char* kAdvice =
    " The OSMesa backend needs Mesa's software rasteriser (Debian: libosmesa6, "
    "llvmpipe); use `renderer: embree` (or --renderer embree) for the Embree ray tracer.";

}  // namespace

std::string OsmesaErrorMessage(const std::string& what) {
  return "renderer: osmesa: " + what + kAdvice;
}

OsmesaContext::OsmesaContext(int llvmpipe_threads, GLenum format) {
  if (llvmpipe_threads > 0) {
    setenv("LP_NUM_THREADS", std::to_string(llvmpipe_threads).c_str(), 1);
  }
  context_ = OSMesaCreateContextExt(format, 24, 0, 0, nullptr);
  if (!context_) {
    throw OsmesaError(OsmesaErrorMessage(
        std::string("OSMesaCreateContextExt(") +
        (format == OSMESA_RGBA ? "OSMESA_RGBA" : "format " + std::to_string(format)) +
        ", 24-bit depth) failed: no OSMesa context (is a Mesa driver such as llvmpipe "
        "available?)."));
  }
  Park();
  OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_width_);
  OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_height_);
  const auto str = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
  };
  renderer_ = str(GL_RENDERER);
  version_ = str(GL_VERSION);
  const std::string extensions = str(GL_EXTENSIONS);
  if (extensions.find("GL_EXT_texture_filter_anisotropic") != std::string::npos ||
      extensions.find("GL_ARB_texture_filter_anisotropic") != std::string::npos) {
    GLfloat a = 1.0f;
    glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY_EXT, &a);
    max_anisotropy_ = a >= 1.0f ? a : 1.0f;
  }
  if (extensions.find("GL_ARB_texture_float") == std::string::npos) {
    OSMesaDestroyContext(context_);
    throw OsmesaError(OsmesaErrorMessage("the GL driver (" + renderer_ + ", " + version_ +
                                         ") has no float textures (GL_ARB_texture_float)."));
  }
}

OsmesaContext::~OsmesaContext() {
  if (context_) OSMesaDestroyContext(context_);
}

void OsmesaContext::Park() const { MakeCurrent(parking_.data(), kParkingPx, kParkingPx); }

void OsmesaContext::MakeCurrent(float* rgba, int width, int height) const {
  if (!OSMesaMakeCurrent(context_, rgba, GL_FLOAT, width, height)) {
    throw OsmesaError(OsmesaErrorMessage("OSMesaMakeCurrent(" + std::to_string(width) + " x " +
                                         std::to_string(height) + ", GL_FLOAT) failed."));
  }
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 of the buffer at the top of the image
}

}  // namespace geoloc::renderer
