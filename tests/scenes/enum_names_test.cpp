#include "geoloc/scenes/enum_names.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "geoloc/scenes/scenario_loader.h"
#include "geoloc_test/scenario_text.h"

namespace geoloc::scenes {
namespace {

// Every enumerator has its docs/scenario-format.md word, and the word reads
// back to it; anything else, a case change included, reads as nothing.
TEST(EnumNames, EveryEnumeratorHasTheFormatsWordAndReadsBack) {
  EXPECT_STREQ(ManeuverName(Maneuver::kOverflight), "overflight");
  EXPECT_STREQ(ManeuverName(Maneuver::kLoiter), "loiter");
  EXPECT_STREQ(TagRoleName(TagRole::kGoi), "goi");
  EXPECT_STREQ(TagRoleName(TagRole::kTarget), "target");
  EXPECT_STREQ(TagRoleName(TagRole::kClutter), "clutter");
  EXPECT_STREQ(CameraMountName(CameraMountKind::kForward), "forward");
  EXPECT_STREQ(CameraMountName(CameraMountKind::kSide), "side");
  EXPECT_STREQ(CameraMountName(CameraMountKind::kFixed), "fixed");
  EXPECT_STREQ(CameraMountName(CameraMountKind::kGimbal), "gimbal");
  for (const Maneuver m : {Maneuver::kOverflight, Maneuver::kLoiter}) {
    EXPECT_EQ(ManeuverFromName(ManeuverName(m)), m);
  }
  for (const TagRole r : {TagRole::kGoi, TagRole::kTarget, TagRole::kClutter}) {
    EXPECT_EQ(TagRoleFromName(TagRoleName(r)), r);
  }
  for (const CameraMountKind k : {CameraMountKind::kForward, CameraMountKind::kSide,
                                  CameraMountKind::kFixed, CameraMountKind::kGimbal}) {
    EXPECT_EQ(CameraMountFromName(CameraMountName(k)), k);
  }
  EXPECT_EQ(ManeuverFromName("Loiter"), std::nullopt);
  EXPECT_EQ(TagRoleFromName(""), std::nullopt);
  EXPECT_EQ(CameraMountFromName("gimbal "), std::nullopt);
  EXPECT_EQ(ManeuverNames().size(), 2u);
  EXPECT_EQ(TagRoleNames().size(), 3u);
  EXPECT_EQ(CameraMountNames().size(), 4u);
}

// The loader's allowed list is the table, in its order.
TEST(EnumNames, TheLoaderListsTheTable) {
  try {
    LoadScenario(test::PaperFile("overflight.yaml"), {"maneuver=orbit"});
    FAIL() << "maneuver=orbit loaded";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("(allowed: overflight, loiter)"), std::string::npos)
        << e.what();
  }
  try {
    LoadScenario(test::PaperFile("overflight.yaml"), {"camera.mount=below"});
    FAIL() << "camera.mount=below loaded";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("(allowed: forward, side, fixed, gimbal)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace geoloc::scenes
