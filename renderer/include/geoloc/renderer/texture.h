#pragma once
// Mip-mapped textures with footprint filtering: a sample averages the
// texture over the pixel's footprint (from ray differentials), anisotropic
// along the footprint's long axis, so that textures do not alias at range.
//
// Texture coordinates (u, v): u to the right, v down the image, [0, 1]
// across the whole image; texel (i, j) of level 0 covers
// [i, i + 1] / width x [j, j + 1] / height.
#include <cstdint>
#include <string>
#include <vector>

namespace geoloc::renderer {

struct Rgb {
  float r = 0.0f;  // linear, unitless
  float g = 0.0f;
  float b = 0.0f;
  Rgb() = default;
  constexpr Rgb(float r_, float g_, float b_) : r(r_), g(g_), b(b_) {}
  explicit constexpr Rgb(float grey) : r(grey), g(grey), b(grey) {}
  Rgb operator+(const Rgb& o) const { return {r + o.r, g + o.g, b + o.b}; }
  Rgb operator*(const Rgb& o) const { return {r * o.r, g * o.g, b * o.b}; }
  Rgb operator*(float s) const { return {r * s, g * s, b * s}; }
  Rgb& operator+=(const Rgb& o) {
    r += o.r;
    g += o.g;
    b += o.b;
    return *this;
  }
  float Luminance() const { return 0.2126f * r + 0.7152f * g + 0.0722f * b; }
};

enum class TextureWrap { kRepeat, kClamp };

constexpr int kTextureLanes = 16;               // samples per SampleGrey call (one Embree packet)
enum class TextureKernel { kAuto, kPortable };  // kAuto: the AVX2 kernel where the CPU has it

namespace detail {
// A texture's mip levels as flat arrays, for SampleGrey's per-lane look-ups
// (built once with the chain).
struct TextureLevelTable {
  static constexpr int kMaxLevels = 32;  // levels looked at (a 2^31-texel side has 32)
  float fwidth[kMaxLevels] = {};         // texels across, as float
  float fheight[kMaxLevels] = {};        // texels down, as float
  int width[kMaxLevels] = {};
  int height[kMaxLevels] = {};
  int offset[kMaxLevels] = {};  // first texel of the level
  // The padded copy (MipTexture::lane_pairs_): rows of width + 2 texels, so
  // that texels x and x + 1 of a bilinear tap are adjacent for every x.
  int pair_offset[kMaxLevels] = {};  // first float of the level's padded rows
  int count = 0;
};
}  // namespace detail

// Up to kTextureLanes texture samples in structure-of-arrays form: the
// coordinates and the footprint axes of Sample(), one entry per lane.
struct TextureLanes {
  alignas(64) float u[kTextureLanes];
  alignas(64) float v[kTextureLanes];
  alignas(64) float dudx[kTextureLanes];
  alignas(64) float dvdx[kTextureLanes];
  alignas(64) float dudy[kTextureLanes];
  alignas(64) float dvdy[kTextureLanes];
};

// sRGB transfer function, encoded [0, 1] -> linear [0, 1].
float SrgbToLinear(float encoded);

class MipTexture {
 public:
  // `linear` holds width * height texels, row 0 at the top. The mip chain
  // halves while both sizes are even (2x2 box averages, exact for
  // power-of-two blocks), so odd-sized images filter less well at range.
  MipTexture(int width, int height, std::vector<Rgb> linear, TextureWrap wrap);
  // One-channel texture (grey texels; Sample and Bilinear return r = g = b).
  MipTexture(int width, int height, std::vector<float> grey, TextureWrap wrap);

  // The one-channel texture of Rec. 709 luminance(factor * texel): what a
  // grey render sees, at a third of the texel traffic.
  MipTexture GreyScaled(const Rgb& factor) const;

  int width() const { return levels_[0].width; }
  int height() const { return levels_[0].height; }
  int channels() const { return channels_; }  // 1 (grey) or 3 (RGB)
  int level_count() const { return static_cast<int>(levels_.size()); }

  // Filtered value at (u, v) for a footprint whose axes are the texture
  // coordinate differentials (du/dx, dv/dx) and (du/dy, dv/dy) of one sample.
  Rgb Sample(float u, float v, float dudx, float dvdx, float dudy, float dvdy) const;
  // Bilinear value at one level (no footprint).
  Rgb Bilinear(int level, float u, float v) const;

  // The filter of Sample() for all kTextureLanes lanes of a one-channel
  // texture at once (AVX2 where the CPU has it, else a portable kernel; the
  // two give the same bits). Callers fill unused lanes with a copy of a used
  // one. Throws std::logic_error for a three-channel texture.
  void SampleGrey(const TextureLanes& lanes, float* out,
                  TextureKernel kernel = TextureKernel::kAuto) const;
  // One bilinear tap of level 0 for each of kTextureLanes lanes of a
  // one-channel texture (Bilinear(0, u[l], v[l]) to float rounding; AVX2 and
  // portable kernels give the same bits): the tap of render_bench's
  // same-work loop (EmbreeTracer::TraceAndTap). Throws std::logic_error for
  // a three-channel texture.
  void BilinearGrey(const float* u, const float* v, float* out,
                    TextureKernel kernel = TextureKernel::kAuto) const;

 private:
  struct Level {
    int width = 0;
    int height = 0;
    float fwidth = 0.0f;  // width as float
    float fheight = 0.0f;
    bool pow2 = false;  // both sizes powers of two (wrap by masking)
    size_t offset = 0;  // first float of the level in texels_
  };
  const float* LevelTexels(int level) const { return texels_.data() + levels_[level].offset; }
  void BuildChain();
  template <int kChannels>
  void BilinearInto(int level, float u, float v, float weight, float* out) const;
  template <int kChannels>
  Rgb SampleImpl(float u, float v, float dudx, float dvdx, float dudy, float dvdy) const;

  std::vector<Level> levels_;
  std::vector<float> texels_;              // every level, channels_ floats per texel, row-major
  detail::TextureLevelTable lane_levels_;  // one-channel textures (BuildChain)
  // One-channel textures: each level's rows with one texel more on either
  // side, what the wrap reads there (repeat: the far edge; clamp: the near
  // one). A bilinear tap's two texels of a row are then one 64-bit load at
  // padded column ix + 1, for ix in [-1, width - 1] (texture_lanes.cpp).
  std::vector<float> lane_pairs_;
  TextureWrap wrap_;
  int channels_ = 3;
};

// Reads an image file (PNG, JPEG, EXR, ... through OpenImageIO). 8- and
// 16-bit files are taken as sRGB-encoded and linearised; float files as
// linear. Grey images give r = g = b. Throws geoloc::scenes::InputError
// naming the file when it is not a regular file, is over
// scenes::kMaxImageFileBytes, claims more than kMaxImageSide pixels a side
// or kMaxImagePixels in all, or more than 4 channels (image_io.h; checked on
// the header, before decoding), or cannot be decoded.
MipTexture LoadTexture(const std::string& path, TextureWrap wrap);

}  // namespace geoloc::renderer
