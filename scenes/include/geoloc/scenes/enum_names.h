#pragma once
// The scenario format's words for its enums (docs/scenario-format.md), one
// table each: the YAML readers accept exactly these (checked_yaml's Enum
// takes the table), and the printers, the dataset writer and the outputs
// write them from it. The order of a table is the order an error message
// lists the allowed values in.
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "geoloc/scenes/camera_mount.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::scenes {

template <typename E>
using NameTable = std::vector<std::pair<std::string, E>>;

const NameTable<Maneuver>& ManeuverNames();            // overflight, loiter
const NameTable<TagRole>& TagRoleNames();              // goi, target, clutter
const NameTable<CameraMountKind>& CameraMountNames();  // forward, side, fixed, gimbal

const char* ManeuverName(Maneuver maneuver);
std::optional<Maneuver> ManeuverFromName(std::string_view name);
const char* TagRoleName(TagRole role);
std::optional<TagRole> TagRoleFromName(std::string_view name);
const char* CameraMountName(CameraMountKind mount);
std::optional<CameraMountKind> CameraMountFromName(std::string_view name);

// The name of `value` in `table` ("" when the table lacks it, which the
// tables' tests rule out for every enumerator).
template <typename E>
const char* NameIn(const NameTable<E>& table, E value) {
  for (const auto& [name, e] : table) {
    if (e == value) return name.c_str();
  }
  return "";
}

// The enumerator named `name` in `table`, exactly (case-sensitive).
template <typename E>
std::optional<E> FromNameIn(const NameTable<E>& table, std::string_view name) {
  for (const auto& [n, e] : table) {
    if (n == name) return e;
  }
  return std::nullopt;
}

}  // namespace geoloc::scenes
