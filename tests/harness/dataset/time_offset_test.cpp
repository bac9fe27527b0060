// FitTimeOffset against an offset put into synthetic observations: frames
// whose times run 0.25 s late against the navigation log.
#include "geoloc/harness/dataset/time_offset.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "geoloc/harness/sources/synthetic_source.h"
#include "geoloc/scenes/scenario_loader.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::harness {
namespace {

// The paper's overflight with quiet navigation, so that 0.25 s (0.86 m
// along the track) shows in the GOI's bearings.
scenes::Scenario Quiet(const std::vector<std::string>& more = {}) {
  std::vector<std::string> sets = {"sensors.sigma_horizontal_m=0.05", "sensors.sigma_baro_m=0.05",
                                   "sensors.sigma_yaw_deg=0.1",       "sensors.sigma_pitch_deg=0.1",
                                   "sensors.sigma_roll_deg=0.1",      "sensors.sigma_px=0.2"};
  sets.insert(sets.end(), more.begin(), more.end());
  return scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/overflight.yaml",
                              sets);
}

struct Flight {
  Observations obs;
  NavTimeline nav;
};

// The synthetic flight, its frame times moved by `late_s` (the camera's
// clock late against the log's; the log itself untouched).
Flight Fly(const scenes::Scenario& s, double late_s) {
  SyntheticObservationSource source(s, 1, 0);
  Flight f{CollectObservations(s, source),
           SimulateNavigation(scenes::Trajectory(s.flight), s.sensors, 1, 0)};
  for (FrameObservation& frame : f.obs.frames) frame.time_s += late_s;
  return f;
}

TEST(TimeOffset, FindsAQuarterSecondWithinAFramePeriod) {
  const scenes::Scenario s = Quiet();
  const Flight late = Fly(s, 0.25);
  const TimeOffsetFit fit = FitTimeOffset(s, late.obs, late.nav, 0.0);
  ASSERT_TRUE(fit.searched) << fit.message;
  EXPECT_TRUE(fit.against_truth);
  EXPECT_TRUE(fit.suggests_offset) << fit.message;
  EXPECT_NEAR(fit.best_offset_s, -0.25, 1.0 / s.camera.frame_rate_hz) << fit.message;
  EXPECT_THAT(fit.message, ::testing::HasSubstr("rerun with --time-offset"));
  // The given offset that undoes it: nothing to warn about.
  const TimeOffsetFit corrected = FitTimeOffset(s, late.obs, late.nav, -0.25);
  EXPECT_FALSE(corrected.suggests_offset) << corrected.message;
}

TEST(TimeOffset, NoWarningWithoutAnOffset) {
  for (const bool quiet : {true, false}) {
    const scenes::Scenario s = quiet ? Quiet()
                                     : scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) +
                                                            "/scenes/paper/overflight.yaml");
    const Flight f = Fly(s, 0.0);
    const TimeOffsetFit fit = FitTimeOffset(s, f.obs, f.nav, 0.0);
    ASSERT_TRUE(fit.searched) << fit.message;
    EXPECT_FALSE(fit.suggests_offset) << fit.message;
  }
}

TEST(TimeOffset, AStraightFlightAtConstantSpeedCannotShowOneWithoutASurveyedGoi) {
  // Without the GOI's truth a time shift of a straight, level flight at
  // constant speed is a translation of the whole track: the fitted GOI moves
  // with it and the bearings agree as well as before. No warning, however
  // large the offset.
  const scenes::Scenario s = Quiet();
  Flight late = Fly(s, 0.5);
  late.obs.truth_known.points = false;
  const TimeOffsetFit fit = FitTimeOffset(s, late.obs, late.nav, 0.0);
  ASSERT_TRUE(fit.searched) << fit.message;
  EXPECT_FALSE(fit.against_truth);
  EXPECT_FALSE(fit.suggests_offset) << fit.message;
}

TEST(TimeOffset, OptionsAreChecked) {
  TimeOffsetSearchOptions o;
  o.half_range_s = 0;
  EXPECT_THAT(o.Check(), ::testing::HasSubstr("half_range_s"));
  const scenes::Scenario s = Quiet();
  const Flight f = Fly(s, 0.0);
  EXPECT_THROW(FitTimeOffset(s, f.obs, f.nav, 0.0, o), scenes::InputError);
}

}  // namespace
}  // namespace geoloc::harness
