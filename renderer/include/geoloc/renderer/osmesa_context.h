#pragma once
// RAII of one headless OSMesa (Mesa's off-screen, software GL: llvmpipe)
// context rendering into a caller-owned float RGBA buffer. OSMesa exports GL
// itself; nothing else is linked. llvmpipe reads LP_NUM_THREADS once, when
// the first context of the process is created.
#include <GL/osmesa.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace geoloc::renderer {

// Thrown when OSMesa cannot give a context; the message names the backend
// ("renderer: osmesa") and suggests the other one ("renderer: embree").
class OsmesaError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The message of every OsmesaError: "renderer: osmesa: " + what + advice to
// install Mesa's llvmpipe or to use `renderer: embree` (--renderer embree).
std::string OsmesaErrorMessage(const std::string& what);

class OsmesaContext {
 public:
  // `llvmpipe_threads` > 0 sets LP_NUM_THREADS before the context is created
  // (effective for the first context of the process only); 0 leaves it alone.
  // Throws OsmesaError.
  // `format` is the OSMesa colour format (OSMESA_RGBA; another value is for
  // tests of the failure path: OSMesa refuses formats it does not know).
  explicit OsmesaContext(int llvmpipe_threads = 0, GLenum format = OSMESA_RGBA);
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  // Makes the context current in this thread, drawing into `rgba` (width *
  // height * 4 floats, row 0 at the top). Throws OsmesaError.
  void MakeCurrent(float* rgba, int width, int height) const;
  // Makes the context current on a small buffer of its own. Call it when the
  // caller's buffer goes away: OSMesa keeps writing to the current buffer
  // (making another context current flushes into it).
  void Park() const;

  // The largest buffer OSMesa takes, pixels.
  int max_width() const { return max_width_; }
  int max_height() const { return max_height_; }
  // GL_RENDERER and GL_VERSION, read at creation.
  const std::string& renderer_name() const { return renderer_; }
  const std::string& version() const { return version_; }
  // GL_EXT_texture_filter_anisotropic: the largest anisotropy, 1 without it.
  float max_anisotropy() const { return max_anisotropy_; }

 private:
  static constexpr int kParkingPx = 4;
  OSMesaContext context_ = nullptr;
  mutable std::vector<float> parking_ = std::vector<float>(4 * kParkingPx * kParkingPx);
  int max_width_ = 0;
  int max_height_ = 0;
  std::string renderer_;
  std::string version_;
  float max_anisotropy_ = 1.0f;
};

}  // namespace geoloc::renderer
