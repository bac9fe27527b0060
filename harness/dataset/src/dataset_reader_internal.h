#pragma once
// What ReadDataset (dataset_reader.cpp) shares with its navigation log's
// reader (navigation_reader.cpp). Private to the dataset module.
#include <string>
#include <vector>

#include "geoloc/harness/dataset/dataset.h"
#include "geoloc/harness/io/csv_table.h"
#include "geoloc/scenes/geodetic.h"

namespace geoloc::harness::dataset_internal {

// `v` to 10 significant digits, for the messages.
std::string Num(double v);

// The index of the one column of `names` the header has; throws when none or
// several are there. `hint` says what the column holds.
int OneOf(const csv::Table& t, const std::vector<std::string>& names, const std::string& hint);

// The navigation log at `path` (docs/dataset-format.md, "navigation"), every
// value checked; throws scenes::InputError naming the line and column.
// `gimbal`: the manifest's camera is a gimbal, whose angles the log carries.
// `*geodetic`: the log's positions are latitude/longitude/height, which go
// to `wgs84` (one per record, log.records' positions left for the caller to
// convert); else they are NED metres from geodetic_origin, in log.records.
NavigationLog ReadNavigation(const std::string& path, bool gimbal, bool* geodetic,
                             std::vector<scenes::Wgs84>* wgs84);

}  // namespace geoloc::harness::dataset_internal
