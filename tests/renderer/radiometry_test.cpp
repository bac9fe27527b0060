// Radiometry against an analytic value, in the spirit of pbrt-v4's
// cpu/integrators_test.cpp: a flat ground plane of uniform albedo (no
// texture, no tags, no models), lit by the SunSky model, must come out of
// both image backends at the grey level derived on paper from the model's
// formulas, for several sun elevations, exposures and gammas.
//
// The derivation, from the code's model (not from its output):
//
// 1. Integrator (renderer/include/geoloc/renderer/integrator.h,
//    SunSkyIntegrator; renderer/src/integrator.cpp): a Lambertian surface of
//    albedo rho, normal n facing the ray, lit by a directional sun of
//    irradiance E_sun (on a surface facing it) in direction s, visibility V,
//    and a uniform sky irradiance E_sky, sends towards the camera
//      L = rho * (E_sun * max(0, n . s) * V + E_sky).
//    The model is unitless and folds the Lambertian 1/pi into E: a white
//    surface facing the sun has L = E_sun + E_sky (no 1/pi anywhere in
//    Shade/ShadeGrey).
//    The sun at azimuth az (clockwise from north) and elevation el is
//      s = (cos el cos az, cos el sin az, -sin el)  in NED,
//    the ground's normal facing a camera above it is n = (0, 0, -1), so
//      n . s = sin el  (> 0 for el in (0, 90]),
//    and with nothing above the plane to cast a shadow V = 1:
//      L = rho * (E_sun * sin el + E_sky),  the same for every pixel.
// 2. Film (film.h): the pixel's value is the mean of its spp samples, each L.
// 3. Sensor (renderer/src/develop.cpp, Develop and Encode), noise off
//    (electrons_at_white = 0):
//      linear  = max(0, exposure * L), clamped to [0, 1];
//      encoded = linear^(1 / gamma);
//      level   = round(255 * encoded), half up, as an 8-bit integer.
//    Grey output of a grey world is the grey channel itself; RGB output of
//    grey albedo has r = g = b = that level.
// So every pixel must be the continuous prediction 255 * (clamp(exposure *
// rho * (E_sun sin el + E_sky)))^(1/gamma) rounded: within 0.5 grey level
// of it (plus 1e-3 for float rounding where the prediction sits on a half).
// Before quantisation the film's mean radiance must equal L itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "geoloc/renderer/frame_renderer.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::renderer {
namespace {

struct Light {
  double elevation_deg;
  double azimuth_deg;
  double exposure;
  double gamma;
  const char* output;  // grey | rgb
  int spp;
};

constexpr double kAlbedo = 0.6;
constexpr double kSunIrradiance = 0.8;  // the scenario defaults, written out
constexpr double kSkyAmbient = 0.35;

// L = rho * (E_sun * sin(el) + E_sky), step 1 above.
double PredictedRadiance(const Light& l) {
  const double el = l.elevation_deg * M_PI / 180.0;
  return kAlbedo * (kSunIrradiance * std::sin(el) + kSkyAmbient);
}

// 255 * clamp(exposure * L, 0, 1)^(1/gamma), step 3 before rounding.
double PredictedLevel(const Light& l) {
  const double linear = std::clamp(l.exposure * PredictedRadiance(l), 0.0, 1.0);
  return 255.0 * std::pow(linear, 1.0 / l.gamma);
}

// A forward camera 45 m up, 60 deg down, 30 deg FOV: every ray meets the
// ground within about 65 m (the plane spans +-4 km). No lens distortion, so
// no pixel of the image is outside the lens's valid field.
std::string Yaml(const Light& l, const char* backend) {
  char render[512];
  std::snprintf(render, sizeof render,
                "render: {spp: %d, seed: 1, exposure: %.17g, gamma: %.17g, "
                "sun_azimuth_deg: %.17g, sun_elevation_deg: %.17g, sun_irradiance: %.17g, "
                "sky_ambient: %.17g, shadows: true, noise: {electrons_at_white: 0, "
                "read_noise_e: 0}, output: %s}\n",
                l.spp, l.exposure, l.gamma, l.azimuth_deg, l.elevation_deg, kSunIrradiance,
                kSkyAmbient, l.output);
  return std::string(
             "name: radiometry\n"
             "maneuver: overflight\n"
             "renderer: ") +
         backend +
         "\n"
         "camera: {mount: forward, depression_deg: 60, frame_rate_hz: 1, width_px: 96, "
         "height_px: 72, fov_deg: 30, fov_axis: horizontal, "
         "distortion: {k1: 0, k2: 0, p1: 0, p2: 0, k3: 0}}\n"
         "flight: {path: line, altitude_m: 45, speed_mps: 3.44, "
         "line: {start_north_m: -100, start_east_m: 0, heading_deg: 0, length_m: 115}}\n"
         "goi: {north_m: 0, east_m: 0, down_m: 0}\n"
         "target: {north_m: 58, east_m: 5, down_m: 0, shot_time_s: 31.98}\n"
         "world: {ground: {kind: plane, albedo: " +
         std::to_string(kAlbedo) + "}}\n" + render;
}

// The largest |pixel - prediction| over every channel of every pixel, and
// the largest relative error of the film's mean radiance against L.
struct Deviation {
  double level = 0.0;
  double radiance = 0.0;
  int channels = 0;
  size_t pixels = 0;
};

Deviation Measure(const RenderedFrame& f, const Light& l) {
  Deviation d;
  const double level = PredictedLevel(l), radiance = PredictedRadiance(l);
  d.channels = f.image.channels;
  d.pixels = f.image.pixels.size();
  for (const std::uint8_t p : f.image.pixels) d.level = std::max(d.level, std::abs(p - level));
  for (int y = 0; y < f.films.at(0).height(); ++y) {
    for (int x = 0; x < f.films.at(0).width(); ++x) {
      const Rgb m = f.films.at(0).Mean(x, y);
      for (const float c : {m.r, m.g, m.b}) {
        d.radiance = std::max(d.radiance, std::abs(c - radiance) / radiance);
      }
    }
  }
  return d;
}

constexpr double kLevelBound = 0.5 + 1e-3;
constexpr double kRadianceBound = 1e-5;  // float arithmetic on the way (2^-23 = 1.2e-7 a step)

class Radiometry : public ::testing::TestWithParam<const char*> {};

// Each light is one renderer (the scenario fixes lighting and sensor alike),
// and an OSMesa renderer's first frame costs about a second of llvmpipe
// compilation, so the cases cover the factors rather than cross them: four
// sun elevations, each at two or three exposures; gamma 1 and 2.2; grey and
// RGB output; 1 and 4 spp; a level just under a half; and clipping.
TEST_P(Radiometry, FlatGroundIsTheSunSkyModelsGreyLevel) {
  const char* backend = GetParam();
  const Light lights[] = {
      {20, 135, 0.6, 1.0, "grey", 1},  //  57.248
      {20, 300, 1.0, 2.2, "rgb", 4},   // 163.110
      {45, 10, 1.0, 1.0, "grey", 4},   // 140.100
      {45, 200, 1.3, 1.0, "rgb", 1},   // 182.130
      {45, 135, 1.8, 2.2, "grey", 4},  // 253.714
      {70, 90, 0.6, 2.2, "grey", 4},   // 167.490, next to a half
      {70, 135, 1.3, 1.0, "grey", 1},  // 219.139
      {90, 0, 1.0, 1.0, "rgb", 4},     // 175.950
      {90, 135, 2.0, 1.0, "grey", 4},  // 1.38 x full scale: clipped to 255
  };
  for (const Light& l : lights) {
    const scenes::Scenario s = scenes::LoadScenarioFromString(Yaml(l, backend), "radiometry");
    const std::unique_ptr<FrameRenderer> renderer = MakeFrameRenderer(s, 2);
    for (const int frame : {0, 30}) {
      const RenderedFrame f = renderer->Render(frame);
      const Deviation d = Measure(f, l);
      char at[160];
      std::snprintf(at, sizeof at, "%s el %g az %g exposure %g gamma %g %s spp %d frame %d",
                    backend, l.elevation_deg, l.azimuth_deg, l.exposure, l.gamma, l.output, l.spp,
                    frame);
      ASSERT_EQ(d.channels, std::string(l.output) == "rgb" ? 3 : 1) << at;
      ASSERT_EQ(d.pixels, static_cast<size_t>(96 * 72 * d.channels)) << at;
      EXPECT_LE(d.level, kLevelBound)
          << at << ": predicted " << PredictedLevel(l) << ", L " << PredictedRadiance(l);
      EXPECT_LE(d.radiance, kRadianceBound) << at << ": L " << PredictedRadiance(l);
      if (frame == 0) {
        std::printf(
            "[ radiometry ] %s: predicted %7.3f, max |pixel - predicted| %.3f, film "
            "radiance rel. error %.1e\n",
            at, PredictedLevel(l), d.level, d.radiance);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, Radiometry, ::testing::Values("embree", "osmesa"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace geoloc::renderer
