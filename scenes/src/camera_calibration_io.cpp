#include "geoloc/scenes/camera_calibration_io.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <vector>

#include "checked_yaml.h"
#include "geoloc/scenes/input_file.h"

namespace geoloc::scenes {
namespace {

using checked_yaml::Block;
using checked_yaml::Context;
using checked_yaml::Describe;

// The largest matrix either format may hold here (14 distortion
// coefficients, a 3 x 4 projection): bounded before OpenCV allocates one.
constexpr int kMaxMatrixSide = 16;

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string Short(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

bool LooksLikeOpenCv(const std::string& text) {
  return text.rfind("%YAML:1.", 0) == 0 || text.find("!!opencv-matrix") != std::string::npos;
}

// The coefficients past k1, k2, p1, p2, k3 (rational, thin prism, tilt)
// must be zero: the camera model has none of them.
void TakeDistortion(const std::vector<double>& d, const std::string& where, Distortion* out) {
  const size_t n = d.size();
  if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14) {
    throw InputError(where + ": distortion_coefficients: " + std::to_string(n) +
                     " coefficients; OpenCV's model has 4, 5, 8, 12 or 14 (k1, k2, p1, p2[, k3, "
                     "...]); give the 5 plumb_bob coefficients");
  }
  for (size_t i = 5; i < n; ++i) {
    if (d[i] != 0.0) {
      throw InputError(where + ": distortion_coefficients[" + std::to_string(i) + "] is " +
                       Short(d[i]) +
                       ": only k1, k2, p1, p2, k3 (plumb_bob) are modelled, not the rational or "
                       "thin-prism terms; recalibrate with the 5-coefficient model");
    }
  }
  const double* v = d.data();
  out->k1 = n > 0 ? v[0] : 0.0;
  out->k2 = n > 1 ? v[1] : 0.0;
  out->p1 = n > 2 ? v[2] : 0.0;
  out->p2 = n > 3 ? v[3] : 0.0;
  out->k3 = n > 4 ? v[4] : 0.0;
}

// K row-major: fx 0 cx / 0 fy cy / 0 0 1. No skew in the camera model.
void TakeCameraMatrix(const std::vector<double>& k, const std::string& where,
                      CameraIntrinsics* out) {
  const double skew_tolerance = 1e-9 * std::max(1.0, std::abs(k[0]));
  if (std::abs(k[1]) > skew_tolerance) {
    throw InputError(where + ": camera_matrix has a skew of " + Short(k[1]) +
                     " (data[1]); the camera model has square-axis pixels (no skew): recalibrate "
                     "with the skew fixed at 0, as OpenCV and ROS do by default");
  }
  if (k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0) {
    throw InputError(where +
                     ": camera_matrix must be [fx, 0, cx, 0, fy, cy, 0, 0, 1] row by row "
                     "(got a bottom row or data[3] that is not so)");
  }
  out->fx_px = k[0];
  out->cx_px = k[2];
  out->fy_px = k[4];
  out->cy_px = k[5];
}

void CheckIntrinsics(const CameraIntrinsics& k, const std::string& where) {
  if (const std::string bad = k.Check(); !bad.empty()) {
    throw InputError(where + ": " + bad);
  }
  if (const std::string bad = CameraModel(k).CheckInvertible(); !bad.empty()) {
    throw InputError(where + ": distortion_coefficients: " + bad);
  }
}

// ---- ROS camera_info YAML -----------------------------------------------

// A {rows, cols, data} matrix of the expected shape (rows x any cols when
// `cols` < 0), as its data row-major.
std::vector<double> RosMatrix(const Context& ctx, const Block& top, const YAML::Node& root,
                              const std::string& key, int rows, int cols) {
  const Block m = top.Child(key, {"rows", "cols", "data"});
  m.Require("rows");
  m.Require("cols");
  m.Require("data");
  int r = 0;
  int c = 0;
  m.Int("rows", &r);
  m.Int("cols", &c);
  if (r != rows || (cols >= 0 && c != cols) || c < 0 || c > kMaxMatrixSide) {
    m.Fail("rows", key + ": a " + std::to_string(r) + " x " + std::to_string(c) +
                       " matrix; camera_info has a " + std::to_string(rows) + " x " +
                       (cols >= 0 ? std::to_string(cols) : std::string("N")) + " " + key);
  }
  const YAML::Node data = root[key]["data"];
  const std::string where = ctx.Where(key + ".data", data.Mark());
  if (!data.IsSequence()) {
    throw InputError(where + ": " + key + ".data: expected a list of " + std::to_string(r * c) +
                     " numbers, got " + Describe(data));
  }
  if (data.size() != static_cast<size_t>(r * c)) {
    throw InputError(where + ": " + key + ".data: " + std::to_string(data.size()) +
                     " numbers for a " + std::to_string(r) + " x " + std::to_string(c) +
                     " matrix (rows x cols = " + std::to_string(r * c) + ")");
  }
  std::vector<double> values;
  for (size_t i = 0; i < data.size(); ++i) {
    const YAML::Node item = data[i];
    double v = 0.0;
    bool ok = item.IsScalar();
    if (ok) {
      try {
        v = item.as<double>();
      } catch (const YAML::Exception&) {
        ok = false;
      }
    }
    if (!ok || !std::isfinite(v)) {
      throw InputError(ctx.Where(key + ".data", item.Mark()) + ": " + key + ".data[" +
                       std::to_string(i) + "]: expected a finite number, got " + Describe(item));
    }
    values.push_back(v);
  }
  return values;
}

CameraCalibration ParseRos(const std::string& text, const std::string& source) {
  const YAML::Node root = checked_yaml::ParseDocument(text, source);
  const Context ctx(source, /*columns=*/true);
  if (!root.IsMap()) {
    throw InputError(source +
                     ": expected a ROS camera_info map (image_width, image_height, "
                     "camera_matrix, ...), got " +
                     Describe(root));
  }
  const Block top(
      ctx, root, "", root.Mark(),
      {"image_width", "image_height", "camera_name", "camera_matrix", "distortion_model",
       "distortion_coefficients", "rectification_matrix", "projection_matrix"});
  CameraCalibration cal;
  cal.format = CalibrationFormat::kRosCameraInfo;
  top.Require("image_width");
  top.Require("image_height");
  top.Require("camera_matrix");
  top.Int("image_width", &cal.intrinsics.width_px);
  top.Int("image_height", &cal.intrinsics.height_px);
  cal.size_where = top.WhereIs("image_width");
  top.String("camera_name", &cal.camera_name);
  std::string model = "plumb_bob";  // files older than distortion_model
  top.String("distortion_model", &model);
  if (model != "plumb_bob") {
    top.Fail("distortion_model",
             "distortion_model '" + model +
                 "': only plumb_bob (OpenCV's k1, k2, p1, p2, k3) is modelled; "
                 "rational_polynomial and equidistant (fisheye) are not; recalibrate with "
                 "plumb_bob");
  }
  const std::vector<double> k = RosMatrix(ctx, top, root, "camera_matrix", 3, 3);
  TakeCameraMatrix(k, top.WhereIs("camera_matrix"), &cal.intrinsics);
  if (top.Has("distortion_coefficients")) {
    TakeDistortion(RosMatrix(ctx, top, root, "distortion_coefficients", 1, -1),
                   top.WhereIs("distortion_coefficients"), &cal.intrinsics.distortion);
  }
  // A monocular camera's R is the identity and P is [K' | 0]; both describe
  // the rectified image, and geoloc works on the raw one: checked for shape,
  // not used.
  if (top.Has("rectification_matrix")) RosMatrix(ctx, top, root, "rectification_matrix", 3, 3);
  if (top.Has("projection_matrix")) RosMatrix(ctx, top, root, "projection_matrix", 3, 4);
  CheckIntrinsics(cal.intrinsics, top.WhereIs("camera_matrix"));
  return cal;
}

// ---- OpenCV FileStorage YAML --------------------------------------------

// The first of `names` the file has.
cv::FileNode FirstNode(const cv::FileStorage& fs, std::initializer_list<const char*> names,
                       std::string* found) {
  for (const char* name : names) {
    cv::FileNode node = fs[name];
    if (!node.empty()) {
      *found = name;
      return node;
    }
  }
  return cv::FileNode();
}

std::vector<double> OpenCvMatrix(const cv::FileNode& node, const std::string& source,
                                 const std::string& name) {
  if (!node.isMap()) {
    throw InputError(source + ": " + name +
                     " is not an !!opencv-matrix (a map of rows, cols, dt and data)");
  }
  // Bounded before OpenCV allocates rows x cols values.
  const int rows = node["rows"].empty() ? -1 : static_cast<int>(node["rows"]);
  const int cols = node["cols"].empty() ? -1 : static_cast<int>(node["cols"]);
  if (rows < 1 || cols < 1 || rows > kMaxMatrixSide || cols > kMaxMatrixSide) {
    throw InputError(source + ": " + name + ": a " + std::to_string(rows) + " x " +
                     std::to_string(cols) + " matrix; give rows and cols of at most " +
                     std::to_string(kMaxMatrixSide));
  }
  cv::Mat m;
  node >> m;
  if (m.empty()) throw InputError(source + ": " + name + ": cannot read the matrix");
  cv::Mat d;
  m.convertTo(d, CV_64F);
  std::vector<double> values(d.begin<double>(), d.end<double>());
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw InputError(source + ": " + name + ".data[" + std::to_string(i) +
                       "] is not a finite number");
    }
  }
  return values;
}

int OpenCvInt(const cv::FileStorage& fs, std::initializer_list<const char*> names,
              const std::string& source) {
  std::string found;
  const cv::FileNode node = FirstNode(fs, names, &found);
  if (node.empty()) {
    throw InputError(source + ": missing " + *names.begin() +
                     " (the image size the camera was calibrated at)");
  }
  if (!node.isInt()) throw InputError(source + ": " + found + ": expected an integer");
  return static_cast<int>(node);
}

CameraCalibration ParseOpenCv(const std::string& text, const std::string& source) {
  CameraCalibration cal;
  cal.format = CalibrationFormat::kOpenCvFileStorage;
  cal.size_where = source;
  try {
    cv::FileStorage fs(
        text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw InputError(source + ": cannot read it as OpenCV FileStorage YAML");
    cal.intrinsics.width_px = OpenCvInt(fs, {"image_width", "image_Width"}, source);
    cal.intrinsics.height_px = OpenCvInt(fs, {"image_height", "image_Height"}, source);
    std::string k_name = "camera_matrix";
    const cv::FileNode k_node = FirstNode(fs, {"camera_matrix", "Camera_Matrix"}, &k_name);
    if (k_node.empty()) {
      throw InputError(source + ": missing camera_matrix (an !!opencv-matrix, 3 x 3)");
    }
    const std::vector<double> k = OpenCvMatrix(k_node, source, k_name);
    if (k.size() != 9) throw InputError(source + ": " + k_name + " must be 3 x 3");
    TakeCameraMatrix(k, source, &cal.intrinsics);
    std::string d_name = "distortion_coefficients";
    const cv::FileNode d_node =
        FirstNode(fs, {"distortion_coefficients", "Distortion_Coefficients"}, &d_name);
    if (!d_node.empty()) {
      TakeDistortion(OpenCvMatrix(d_node, source, d_name), source, &cal.intrinsics.distortion);
    }
  } catch (const cv::Exception& e) {
    throw InputError(source + ": cannot read it as OpenCV FileStorage YAML: " + e.what());
  }
  CheckIntrinsics(cal.intrinsics, source);
  return cal;
}

bool PlainYamlName(const std::string& s) {
  if (s.empty()) return false;
  for (const char c : s) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return !std::isdigit(static_cast<unsigned char>(s[0]));
}

std::string List(const std::vector<double>& values) {
  std::string out = "[";
  for (size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + Num(values[i]);
  return out + "]";
}

}  // namespace

const char* CalibrationFormatName(CalibrationFormat format) {
  return format == CalibrationFormat::kRosCameraInfo ? "ros_camera_info" : "opencv";
}

CameraCalibration ParseCameraCalibration(const std::string& text, const std::string& source_name) {
  return LooksLikeOpenCv(text) ? ParseOpenCv(text, source_name) : ParseRos(text, source_name);
}

CameraCalibration ReadCameraCalibration(const std::string& path) {
  return ParseCameraCalibration(ReadInputFile(path, kMaxCalibrationBytes, "camera calibration"),
                                path);
}

std::string FormatRosCameraInfo(const CameraIntrinsics& k, const std::string& camera_name) {
  if (const std::string bad = k.Check(); !bad.empty()) throw std::invalid_argument(bad);
  const Distortion& d = k.distortion;
  std::string name = camera_name.empty() ? "camera" : camera_name;
  if (!PlainYamlName(name)) {
    std::string quoted = "\"";
    for (const char c : name) {
      if (c == '"' || c == '\\') quoted += '\\';
      quoted += (static_cast<unsigned char>(c) < 0x20) ? ' ' : c;
    }
    name = quoted + "\"";
  }
  std::string out;
  out += "image_width: " + std::to_string(k.width_px) + "\n";
  out += "image_height: " + std::to_string(k.height_px) + "\n";
  out += "camera_name: " + name + "\n";
  out += "camera_matrix:\n  rows: 3\n  cols: 3\n  data: " +
         List({k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1}) + "\n";
  out += "distortion_model: plumb_bob\n";
  out += "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: " +
         List({d.k1, d.k2, d.p1, d.p2, d.k3}) + "\n";
  out +=
      "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: " + List({1, 0, 0, 0, 1, 0, 0, 0, 1}) +
      "\n";
  out += "projection_matrix:\n  rows: 3\n  cols: 4\n  data: " +
         List({k.fx_px, 0, k.cx_px, 0, 0, k.fy_px, k.cy_px, 0, 0, 0, 1, 0}) + "\n";
  return out;
}

std::string FormatOpenCvCalibration(const CameraIntrinsics& k) {
  if (const std::string bad = k.Check(); !bad.empty()) throw std::invalid_argument(bad);
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "image_width" << k.width_px;
  fs << "image_height" << k.height_px;
  fs << "camera_matrix" << cv::Mat(cv::Matx33d(k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1));
  const Distortion& d = k.distortion;
  fs << "distortion_coefficients" << cv::Mat(cv::Matx<double, 5, 1>(d.k1, d.k2, d.p1, d.p2, d.k3));
  return fs.releaseAndGetString();
}

}  // namespace geoloc::scenes
