#pragma once
// Camera calibration files as other tools write them, read into the one
// camera model (camera_model.h) and written back:
//  * ROS camera_info YAML, the layout of ROS's camera_calibration_parsers
//    (image_width, image_height, camera_name, camera_matrix {rows, cols,
//    data}, distortion_model, distortion_coefficients, rectification_matrix,
//    projection_matrix);
//  * OpenCV FileStorage YAML ("%YAML:1.0", !!opencv-matrix nodes), read with
//    cv::FileStorage: camera_matrix and distortion_coefficients (as OpenCV's
//    calibration sample writes them; its tutorial's Camera_Matrix and
//    Distortion_Coefficients too) and image_width, image_height.
// Both use OpenCV's pixel convention (docs/conventions.md), so K and the
// plumb_bob coefficients (k1, k2, p1, p2, k3) are taken as they are. The
// file is bounded before it is read; every error names the file (and, for
// ROS YAML, the line and column) and says what would fix it.
#include <cstdint>
#include <string>

#include "geoloc/scenes/camera_model.h"

namespace geoloc::scenes {

inline constexpr std::uint64_t kMaxCalibrationBytes = 1ull << 20;  // 1 MiB of YAML

enum class CalibrationFormat { kRosCameraInfo, kOpenCvFileStorage };
const char* CalibrationFormatName(CalibrationFormat format);  // "ros_camera_info", "opencv"

struct CameraCalibration {
  std::string camera_name;  // ROS camera_name ("" when the file has none)
  CameraIntrinsics intrinsics;
  CalibrationFormat format = CalibrationFormat::kRosCameraInfo;  // the file it was read from
  // Where image_width is, "FILE:LINE:COLUMN" (or "FILE" for OpenCV files),
  // for an error about the image size found later.
  std::string size_where;
};

// Reads `path` (at most kMaxCalibrationBytes), telling the format by its
// content: OpenCV's "%YAML:1.0" header or an !!opencv-matrix node, else ROS.
// Throws InputError naming the path.
CameraCalibration ReadCameraCalibration(const std::string& path);

// The same from text; `source_name` stands for the file in errors.
CameraCalibration ParseCameraCalibration(const std::string& text, const std::string& source_name);

// ROS camera_info YAML in camera_calibration_parsers' layout, every number
// with the digits to read back the same double (the same camera).
// rectification_matrix is the identity and projection_matrix [K | 0], as for
// a monocular camera. Throws std::invalid_argument for invalid intrinsics.
std::string FormatRosCameraInfo(const CameraIntrinsics& intrinsics, const std::string& camera_name);

// OpenCV FileStorage YAML (cv::FileStorage, as cv::calibrateCamera's callers
// write it): image_width, image_height, camera_matrix, distortion_coefficients.
std::string FormatOpenCvCalibration(const CameraIntrinsics& intrinsics);

}  // namespace geoloc::scenes
