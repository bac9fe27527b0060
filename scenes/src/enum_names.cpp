#include "geoloc/scenes/enum_names.h"

namespace geoloc::scenes {

const NameTable<Maneuver>& ManeuverNames() {
  static const NameTable<Maneuver> t = {{"overflight", Maneuver::kOverflight},
                                        {"loiter", Maneuver::kLoiter}};
  return t;
}

const NameTable<TagRole>& TagRoleNames() {
  static const NameTable<TagRole> t = {
      {"goi", TagRole::kGoi}, {"target", TagRole::kTarget}, {"clutter", TagRole::kClutter}};
  return t;
}

const NameTable<CameraMountKind>& CameraMountNames() {
  static const NameTable<CameraMountKind> t = {{"forward", CameraMountKind::kForward},
                                               {"side", CameraMountKind::kSide},
                                               {"fixed", CameraMountKind::kFixed},
                                               {"gimbal", CameraMountKind::kGimbal}};
  return t;
}

const char* ManeuverName(Maneuver m) { return NameIn(ManeuverNames(), m); }
std::optional<Maneuver> ManeuverFromName(std::string_view n) {
  return FromNameIn(ManeuverNames(), n);
}
const char* TagRoleName(TagRole r) { return NameIn(TagRoleNames(), r); }
std::optional<TagRole> TagRoleFromName(std::string_view n) { return FromNameIn(TagRoleNames(), n); }
const char* CameraMountName(CameraMountKind m) { return NameIn(CameraMountNames(), m); }
std::optional<CameraMountKind> CameraMountFromName(std::string_view n) {
  return FromNameIn(CameraMountNames(), n);
}

}  // namespace geoloc::scenes
