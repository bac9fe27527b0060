// Hostile and oversized scenario input: every bound is hit at once with a
// message that names the file and the field, the limit and its unit, never a
// hang, a crash or an allocation sized by the input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::scenes {
namespace {

using ::testing::HasSubstr;

std::string Paper() { return std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/overflight.yaml"; }

std::string ErrorOf(const std::string& path, const std::vector<std::string>& overrides) {
  try {
    LoadScenario(path, overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(InputBounds, RatesLengthsAndCountsAreBoundedWithUnits) {
  EXPECT_THAT(ErrorOf(Paper(), {"camera.frame_rate_hz=1e12"}),
              HasSubstr("camera.frame_rate_hz must be in (0, 1000] Hz (got 1e+12)"));
  EXPECT_THAT(ErrorOf(Paper(), {"sensors.gps_rate_hz=1e12"}),
              HasSubstr("sensors.gps_rate_hz must be in (0, 1000] Hz"));
  EXPECT_THAT(ErrorOf(Paper(), {"flight.line.length_m=1e300"}),
              HasSubstr("flight.line.length_m must be in (0, 100000] m"));
  EXPECT_THAT(ErrorOf(Paper(), {"flight.speed_mps=1e-9"}),
              HasSubstr("s, over the limit of 36000 s; shorten flight.line.length_m"));
  // 100 km at 300 m/s is 333 s; at 1000 Hz that is 333,334 frames.
  EXPECT_THAT(ErrorOf(Paper(), {"flight.line.length_m=100000", "flight.speed_mps=300",
                                "camera.frame_rate_hz=1000"}),
              HasSubstr("camera frames, over the limit of 100000"));
  EXPECT_THAT(ErrorOf(Paper(), {"flight.line.length_m=100000", "flight.speed_mps=10",
                                "sensors.gps_rate_hz=1000", "target.shot_time_s=1"}),
              HasSubstr("GPS samples, over the limit of 1000000"));
}

TEST(InputBounds, ImageSizeIsBoundedBeforeAnyAllocation) {
  EXPECT_THAT(
      ErrorOf(Paper(), {"camera.width_px=100000"}),
      HasSubstr("camera.width_px x height_px: 100000 x 1024 px is over the limit of 16384 px a "
                "side"));
  EXPECT_THAT(ErrorOf(Paper(), {"camera.width_px=16000", "camera.height_px=16000"}),
              HasSubstr("64 Mpx"));
  EXPECT_THAT(ErrorOf(Paper(), {"camera.width_px=99999999999"}),
              HasSubstr("camera.width_px: expected an integer"));
}

TEST(InputBounds, ALensModelThatCannotBeInvertedIsRefusedByName) {
  EXPECT_THAT(ErrorOf(Paper(), {"camera.distortion.k1=1e300"}),
              HasSubstr("camera.distortion: the lens model cannot be inverted over the image"));
  // A real wide-angle lens passes.
  EXPECT_EQ(ErrorOf(Paper(), {"camera.distortion.k1=-0.28", "camera.distortion.k2=0.08"}), "");
}

TEST(InputBounds, NonUtf8TextIsRefusedOnLoad) {
  EXPECT_THAT(ErrorOf(Paper(), {"name=caf\xe9"}), HasSubstr("name: is not valid UTF-8 text"));
  EXPECT_THAT(ErrorOf(Paper(), {"name=\xc0\xaf"}), HasSubstr("not valid UTF-8"));      // overlong
  EXPECT_THAT(ErrorOf(Paper(), {"name=\xed\xa0\x80"}), HasSubstr("not valid UTF-8"));  // surrogate
  EXPECT_EQ(ErrorOf(Paper(), {"name=caf\xc3\xa9 \xe2\x9c\x88 \xf0\x9f\x9b\xa9"}), "");
}

TEST(InputBounds, ListsAreBounded) {
  std::string tags = "world.tags=[";
  for (int i = 0; i < 1001; ++i) tags += std::string(i ? "," : "") + "{id: 0, size_m: 1}";
  tags += "]";
  EXPECT_THAT(ErrorOf(Paper(), {tags}),
              HasSubstr("world.tags: 1001 items, over the limit of 1000"));
}

TEST(InputFile, DevicesFifosAndDirectoriesAreRefusedAtOnce) {
  EXPECT_THAT(ErrorOf("/dev/zero", {}),
              HasSubstr("/dev/zero: cannot read the scenario file: it is a character device"));
  EXPECT_THAT(ErrorOf("/tmp", {}), HasSubstr("/tmp: cannot read the scenario file: it is a "
                                             "directory"));
  const std::string fifo = ::testing::TempDir() + "geoloc_fifo_" + std::to_string(::getpid());
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // No writer: a plain open would block for ever.
  EXPECT_THAT(ErrorOf(fifo, {}), HasSubstr("it is a FIFO; give a regular file"));
  ::unlink(fifo.c_str());
  EXPECT_THAT(ErrorOf("/no/such/file.yaml", {}), HasSubstr("No such file or directory"));
}

TEST(InputFile, OversizedFilesAreRefusedBeforeReading) {
  const std::string path = ::testing::TempDir() + "geoloc_big_" + std::to_string(::getpid());
  { std::ofstream out(path); }
  // A sparse file: its size is checked, its bytes never read.
  ASSERT_EQ(::truncate(path.c_str(), static_cast<off_t>(kMaxScenarioBytes) + 1), 0);
  EXPECT_THAT(ErrorOf(path, {}), HasSubstr("over the limit of 4 MiB"));
  EXPECT_THROW(ReadInputFile(path, 10, "test file"), InputError);
  ::unlink(path.c_str());
}

}  // namespace
}  // namespace geoloc::scenes
