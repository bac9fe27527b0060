#pragma once
// Block readers of the scenario format that another format of geoloc_scenes
// shares (private to geoloc_scenes): the dataset manifest
// (docs/dataset-format.md) takes the scenario's `estimator:` and `detector:`
// blocks with the same keys, defaults and messages.
#include <string>
#include <vector>

#include "checked_yaml.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::scenes {

// The keys of `estimator:` and `detector:` (docs/scenario-format.md).
const std::vector<std::string>& EstimatorKeys();
const std::vector<std::string>& DetectorKeys();

// Read the keys present into `*out` (absent keys keep its values); value
// ranges are EstimatorSpec::Check's and DetectorSpec::Check's.
void ReadEstimatorBlock(const checked_yaml::Block& block, EstimatorSpec* out);
void ReadDetectorBlock(const checked_yaml::Block& block, DetectorSpec* out);

// The keys of `flight:`, and its reader (flight_reader.cpp). `origin` is the
// scenario's geodetic_origin, or null when the file gives none (then a
// latitude/longitude is an error).
const std::vector<std::string>& FlightKeys();
void ReadFlightBlock(const checked_yaml::Block& block, const GeodeticOrigin* origin,
                     FlightSpec* out);

// camera.mount (forward, side, fixed, gimbal) with the keys that go with it:
// azimuth_deg and roll_deg (fixed), the camera.gimbal block (gimbal)
// (camera_mount_reader.cpp). CameraMountKeys are camera's extra keys.
const std::vector<std::string>& CameraMountKeys();
const std::vector<std::string>& GimbalKeys();
const std::vector<std::string>& GimbalReportKeys();
void ReadCameraMount(const checked_yaml::Block& camera_block, CameraSpec* camera);

// North and east of a latitude/longitude pair in the block (lat_key,
// lon_key), through geodetic_origin's LocalCartesian; both keys or neither,
// never with north_key/east_key; nothing is written when neither is there
// (flight_reader.cpp).
void ReadGeodetic(const checked_yaml::Block& b, const std::string& lat_key,
                  const std::string& lon_key, const std::string& north_key,
                  const std::string& east_key, const GeodeticOrigin* origin, double* north_m,
                  double* east_m);

// The `target:` block (the primary) and the `targets:` list (target_reader.cpp).
const std::vector<std::string>& TargetKeys();
void ReadTargetBlock(const checked_yaml::Block& block, const GeodeticOrigin* origin,
                     TargetRole role, TargetSpec* out);
void ReadTargetList(const checked_yaml::Block& top, const GeodeticOrigin* origin,
                    std::vector<TargetSpec>* out);

// north_m, east_m, down_m of a point block.
void ReadNedPoint(const checked_yaml::Block& block, Eigen::Vector3d* p_in_nav);

}  // namespace geoloc::scenes
