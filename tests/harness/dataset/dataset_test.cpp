// The dataset format (docs/dataset-format.md): calibration files in ROS's
// and OpenCV's layouts, the manifest, the CSV files, the checks between
// them, and a simulated flight written and read back.
#include "geoloc/harness/dataset/dataset.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "geoloc/geometry/rotation.h"
#include "geoloc/harness/imaging/recorded_source.h"
#include "geoloc/harness/sources/sensor_simulator.h"
#include "geoloc/renderer/image_io.h"
#include "geoloc/scenes/camera_calibration_io.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/dataset_manifest.h"
#include "geoloc/scenes/scenario_loader.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::harness {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const scenes::InputError& e) {
    return e.what();
  }
  return "";
}

void Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

// ---- camera calibration files ------------------------------------------------

// As ROS's camera_calibration_parsers write it (values of a real 640 x 480
// calibration, typed by hand).
const char* const kRosCameraInfo =
    "image_width: 640\n"
    "image_height: 480\n"
    "camera_name: narrow_stereo\n"
    "camera_matrix:\n"
    "  rows: 3\n"
    "  cols: 3\n"
    "  data: [1163.45, 0, 653.626, 0, 1164.79, 481.6, 0, 0, 1]\n"
    "distortion_model: plumb_bob\n"
    "distortion_coefficients:\n"
    "  rows: 1\n"
    "  cols: 5\n"
    "  data: [-0.2, 0.1, 0.001, -0.002, 0.03]\n"
    "rectification_matrix:\n"
    "  rows: 3\n"
    "  cols: 3\n"
    "  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
    "projection_matrix:\n"
    "  rows: 3\n"
    "  cols: 4\n"
    "  data: [1163.45, 0, 653.626, 0, 0, 1164.79, 481.6, 0, 0, 0, 1, 0]\n";

TEST(CameraCalibration, HandWrittenRosCameraInfoLoads) {
  const scenes::CameraCalibration c = scenes::ParseCameraCalibration(kRosCameraInfo, "cam.yaml");
  EXPECT_EQ(c.format, scenes::CalibrationFormat::kRosCameraInfo);
  EXPECT_EQ(c.camera_name, "narrow_stereo");
  const scenes::CameraIntrinsics& k = c.intrinsics;
  EXPECT_EQ(k.width_px, 640);
  EXPECT_EQ(k.height_px, 480);
  EXPECT_EQ(k.fx_px, 1163.45);
  EXPECT_EQ(k.fy_px, 1164.79);
  EXPECT_EQ(k.cx_px, 653.626);
  EXPECT_EQ(k.cy_px, 481.6);
  EXPECT_EQ(k.distortion.k1, -0.2);
  EXPECT_EQ(k.distortion.k2, 0.1);
  EXPECT_EQ(k.distortion.p1, 0.001);
  EXPECT_EQ(k.distortion.p2, -0.002);
  EXPECT_EQ(k.distortion.k3, 0.03);
  EXPECT_EQ(c.size_where, "cam.yaml:1:1");
}

TEST(CameraCalibration, OldRosFilesWithoutDistortionModelAreReadAsPlumbBob) {
  std::string text = kRosCameraInfo;
  text.erase(text.find("distortion_model: plumb_bob\n"), 28);
  EXPECT_EQ(scenes::ParseCameraCalibration(text, "cam.yaml").intrinsics.distortion.k3, 0.03);
}

TEST(CameraCalibration, WrittenByTheProjectAndReadBackIsTheSameCamera) {
  scenes::CameraIntrinsics k = scenes::CameraIntrinsics::FromFieldOfView(640, 480, 30, true);
  k.distortion = {-0.05, 0.01, 1.0 / 3e4, -2.0 / 7e4, 1e-3 / 3};  // not short decimals
  for (const bool ros : {true, false}) {
    const std::string text = ros ? scenes::FormatRosCameraInfo(k, "overflight-tags")
                                 : scenes::FormatOpenCvCalibration(k);
    const scenes::CameraCalibration c = scenes::ParseCameraCalibration(text, "cam.yaml");
    EXPECT_EQ(c.format, ros ? scenes::CalibrationFormat::kRosCameraInfo
                            : scenes::CalibrationFormat::kOpenCvFileStorage);
    const scenes::CameraIntrinsics& b = c.intrinsics;
    EXPECT_EQ(b.width_px, k.width_px);
    EXPECT_EQ(b.height_px, k.height_px);
    // Bit for bit: the same camera, not a near one.
    EXPECT_EQ(b.fx_px, k.fx_px);
    EXPECT_EQ(b.fy_px, k.fy_px);
    EXPECT_EQ(b.cx_px, k.cx_px);
    EXPECT_EQ(b.cy_px, k.cy_px);
    EXPECT_EQ(b.distortion.k1, k.distortion.k1);
    EXPECT_EQ(b.distortion.k2, k.distortion.k2);
    EXPECT_EQ(b.distortion.p1, k.distortion.p1);
    EXPECT_EQ(b.distortion.p2, k.distortion.p2);
    EXPECT_EQ(b.distortion.k3, k.distortion.k3);
    if (ros) {
      EXPECT_EQ(c.camera_name, "overflight-tags");
    }
  }
}

TEST(CameraCalibration, HandWrittenOpenCvFileStorageLoads) {
  // As OpenCV's calibration sample writes it (cv::FileStorage, YAML).
  const char* const text =
      "%YAML:1.0\n"
      "---\n"
      "image_width: 1280\n"
      "image_height: 720\n"
      "camera_matrix: !!opencv-matrix\n"
      "   rows: 3\n"
      "   cols: 3\n"
      "   dt: d\n"
      "   data: [ 900.5, 0., 640.25, 0., 901.75, 360.5, 0., 0., 1. ]\n"
      "distortion_coefficients: !!opencv-matrix\n"
      "   rows: 5\n"
      "   cols: 1\n"
      "   dt: d\n"
      "   data: [ -0.125, 0.0625, 0., 0., 0.015625 ]\n";
  const scenes::CameraCalibration c = scenes::ParseCameraCalibration(text, "cv.yaml");
  EXPECT_EQ(c.format, scenes::CalibrationFormat::kOpenCvFileStorage);
  EXPECT_EQ(c.intrinsics.width_px, 1280);
  EXPECT_EQ(c.intrinsics.height_px, 720);
  EXPECT_EQ(c.intrinsics.fx_px, 900.5);
  EXPECT_EQ(c.intrinsics.fy_px, 901.75);
  EXPECT_EQ(c.intrinsics.cx_px, 640.25);
  EXPECT_EQ(c.intrinsics.cy_px, 360.5);
  EXPECT_EQ(c.intrinsics.distortion.k1, -0.125);
  EXPECT_EQ(c.intrinsics.distortion.k3, 0.015625);
}

TEST(CameraCalibration, ErrorsNameTheLineAndColumnAndTheFix) {
  auto error = [](const std::string& from, const std::string& to) {
    std::string text = kRosCameraInfo;
    text.replace(text.find(from), from.size(), to);
    return ErrorOf([&] { scenes::ParseCameraCalibration(text, "cam.yaml"); });
  };
  EXPECT_THAT(error("distortion_model: plumb_bob", "distortion_model: rational_polynomial"),
              HasSubstr("cam.yaml:8:1: distortion_model 'rational_polynomial': only plumb_bob"));
  EXPECT_THAT(error("653.626, 0, 1164.79", "653.626, 1164.79"),
              HasSubstr("cam.yaml:7:9: camera_matrix.data: 8 numbers for a 3 x 3 matrix"));
  EXPECT_THAT(error("1163.45, 0, 653.626", "1163.45, 2.5, 653.626"),
              HasSubstr("has a skew of 2.5"));
  EXPECT_THAT(error("image_width: 640", "image_widht: 640"),
              HasSubstr("cam.yaml:1:1: unknown key 'image_widht'"));
  EXPECT_THAT(
      error("[-0.2, 0.1, 0.001, -0.002, 0.03]", "[-0.2, 0.1, 0.001, x, 0.03]"),
      HasSubstr("cam.yaml:12:28: distortion_coefficients.data[3]: expected a finite number"));
  EXPECT_THAT(error("cols: 5\n  data: [-0.2, 0.1, 0.001, -0.002, 0.03]",
                    "cols: 8\n  data: [-0.2, 0.1, 0.001, -0.002, 0.03, 0.5, 0, 0]"),
              HasSubstr("distortion_coefficients[5] is 0.5: only k1, k2, p1, p2, k3"));
}

// ---- the manifest ------------------------------------------------------------

const char* const kManifest =
    "geoloc_dataset: 1\n"                                                  // 1
    "name: hand-made\n"                                                    // 2
    "geodetic_origin: {latitude_deg: 0, longitude_deg: 0, height_m: 0}\n"  // 3
    "camera:\n"                                                            // 4
    "  calibration: camera_info.yaml\n"                                    // 5
    "  mount: forward\n"                                                   // 6
    "  depression_deg: 45\n"                                               // 7
    "shot_time_s: 1\n"                                                     // 8
    "tags:\n"                                                              // 9
    "  - {family: tag36h11, id: 0, size_m: 1.5, role: goi}\n"              // 10
    "  - {family: tag36h11, id: 1, size_m: 1.5, role: target}\n";          // 11

std::string ManifestError(const std::string& text, const std::vector<std::string>& sets = {}) {
  return ErrorOf([&] { scenes::LoadDatasetManifestFromString(text, "d.yaml", ".", sets); });
}

std::string EditedManifest(const std::string& from, const std::string& to) {
  std::string text = kManifest;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(DatasetManifest, MinimalManifestTakesTheDefaults) {
  const scenes::DatasetManifest m =
      scenes::LoadDatasetManifestFromString(kManifest, "d.yaml", "/x");
  EXPECT_EQ(m.name, "hand-made");
  EXPECT_FALSE(m.has_maneuver);
  EXPECT_EQ(m.frames_file, "frames.csv");
  EXPECT_EQ(m.navigation_file, "navigation.csv");
  EXPECT_EQ(m.max_nav_gap_s, 1.0);
  EXPECT_EQ(m.nav_rate_hz, 0.0);
  EXPECT_EQ(m.goi_tag, 0);
  EXPECT_EQ(m.target_tag, 1);
  EXPECT_FALSE(m.truth.has_points);
  // No truth: the baselines, which take the target's true altitude, do not run.
  EXPECT_EQ(m.estimator.methods, (std::vector<std::string>{"paper", "joint", "joint_fused"}));
  EXPECT_EQ(scenes::ResolveDatasetPath(m, "frames/a.png"), "/x/frames/a.png");
}

TEST(DatasetManifest, ErrorsNameTheLineAndColumn) {
  EXPECT_THAT(ManifestError(EditedManifest("  mount: forward\n", "  mount: forwrd\n")),
              HasSubstr("d.yaml:6:3: camera.mount: unknown value 'forwrd'"));
  EXPECT_THAT(ManifestError(EditedManifest("shot_time_s: 1\n", "shot_time: 1\n")),
              HasSubstr("d.yaml:8:1: unknown key 'shot_time'"));
  EXPECT_THAT(ManifestError(EditedManifest("role: target", "role: goi")),
              HasSubstr("d.yaml:11:44: tags[1].role: a second tag with role goi (the first is "
                        "at d.yaml:10:24)"));
  EXPECT_THAT(ManifestError(EditedManifest("geoloc_dataset: 1", "geoloc_dataset: 2")),
              HasSubstr("d.yaml:1:1: geoloc_dataset: format version 2"));
  EXPECT_THAT(ManifestError(std::string(kManifest) + "estimator: {l1: -1}\n"),
              HasSubstr("d.yaml:12:13: estimator.l1 must be >= 0 (got -1)"));
  EXPECT_THAT(ManifestError(std::string(kManifest) + "estimator: {methods: [usual, paper]}\n"),
              HasSubstr("d.yaml:12:13: estimator.methods: usual takes the target's true altitude"));
  EXPECT_THAT(ManifestError(kManifest, {"detector.max_hamming=7"}),
              HasSubstr("--set detector.max_hamming=7: detector.max_hamming must be in [0, 3]"));
  EXPECT_THAT(
      ManifestError(std::string(kManifest) + "truth: {goi: {north_m: 0, east_m: 0}, "
                                             "target: {north_m: 1, east_m: 0, down_m: 0}}\n"),
      HasSubstr("missing required key 'down_m' in 'truth.goi'"));
}

// ---- a dataset on disk ---------------------------------------------------------

// A hand-made dataset: two straight-flight records a second apart per line
// of `nav`, frames of 64 x 48 grey pixels.
struct HandMadeDataset {
  fs::path dir;
  explicit HandMadeDataset(const std::string& name) {
    dir = fs::temp_directory_path() / ("geoloc_dataset_test_" + name);
    fs::remove_all(dir);
    scenes::CameraIntrinsics k = scenes::CameraIntrinsics::FromFieldOfView(64, 48, 30, true);
    Write(dir / "camera_info.yaml", scenes::FormatRosCameraInfo(k, "test"));
    Write(dir / "dataset.yaml", kManifest);
    frames("file,time_s\nf0.png,0.5\nf1.png,1.0\nf2.png,1.5\n");
    nav("time_s,north_m,east_m,down_m,yaw_deg,pitch_deg,roll_deg\n"
        "0,0,0,-45,30,0,0\n"
        "1,3.5,0,-45,30,0,0\n"
        "2,7,0,-45,30,0,0\n");
    renderer::ImageU8 image;
    image.width = 64;
    image.height = 48;
    image.pixels.assign(64 * 48, 128);
    for (const char* f : {"f0.png", "f1.png", "f2.png"})
      renderer::WritePng((dir / f).string(), image);
  }
  ~HandMadeDataset() { fs::remove_all(dir); }
  void frames(const std::string& text) const { Write(dir / "frames.csv", text); }
  void nav(const std::string& text) const { Write(dir / "navigation.csv", text); }
  std::string Error(const DatasetReadOptions& o = {}) const {
    return ErrorOf([&] { ReadDataset(dir.string(), o); });
  }
  std::string path(const std::string& file) const { return (dir / file).string(); }
};

TEST(Dataset, HandMadeDatasetReads) {
  const HandMadeDataset h("read");
  const Dataset d = ReadDataset(h.dir.string());
  ASSERT_EQ(d.frames.size(), 3u);
  EXPECT_EQ(d.frames[1].time_s, 1.0);
  EXPECT_EQ(d.frames[1].where, h.path("frames.csv") + ":3:1");
  ASSERT_EQ(d.navigation.records.size(), 3u);
  EXPECT_EQ(d.navigation.records[1].p_in_nav, Eigen::Vector3d(3.5, 0, -45));
  EXPECT_NEAR(d.navigation.records[1].attitude.yaw_rad, M_PI / 6, 1e-15);
  EXPECT_EQ(d.nav_rate_hz, 1.0);
  EXPECT_EQ(d.speed_mps, 3.5);  // the log is shorter than the window: first to last record
  EXPECT_EQ(d.maneuver, scenes::Maneuver::kOverflight);
  EXPECT_THAT(d.maneuver_source, HasSubstr("a straight line"));
  EXPECT_EQ(d.shot_frame, 1);
}

TEST(Dataset, Wgs84LogBecomesNedAboutTheFirstRecord) {
  const HandMadeDataset h("wgs84");
  // At the equator a degree of latitude is 110574.3 m and one of longitude
  // 111319.5 m (WGS84); 1e-4 degrees are 11.057 m north and 11.132 m east.
  h.nav(
      "time_s,latitude_deg,longitude_deg,height_m,yaw_rad,pitch_rad,roll_rad\n"
      "100,0,0,45,0,0,0\n"
      "101,0.0001,0,45,0,0,0\n"
      "102,0.0001,0.0001,50,0,0,0\n");
  h.frames("file,time_s\nf0.png,100.5\nf1.png,101.5\n");
  std::string manifest = kManifest;
  manifest.erase(manifest.find("geodetic_origin"),
                 manifest.find("camera:") - manifest.find("geodetic_origin"));
  manifest.replace(manifest.find("shot_time_s: 1"), 14, "shot_time_s: 101.4");
  Write(h.dir / "dataset.yaml", manifest);
  const Dataset d = ReadDataset(h.dir.string());
  EXPECT_EQ(d.origin_source, "first navigation record");
  EXPECT_EQ(d.origin.height_m, 45.0);
  const std::vector<estimator::NavMeasurement>& r = d.navigation.records;
  EXPECT_NEAR(r[0].p_in_nav.norm(), 0.0, 1e-9);
  EXPECT_NEAR(r[1].p_in_nav.x(), 11.0574, 1e-3);
  EXPECT_NEAR(r[2].p_in_nav.y(), 11.1320, 1e-3);
  EXPECT_NEAR(r[2].p_in_nav.z(), -5.0, 1e-3);
  // Times count from the log's first record, in both files.
  EXPECT_EQ(r[0].time_s, 0.0);
  EXPECT_EQ(d.frames[0].time_s, 0.5);
  EXPECT_EQ(d.frames[0].file_time_s, 100.5);
  EXPECT_EQ(d.shot_frame, 1);
}

TEST(Dataset, NavigationLogErrorsNameFileLineAndColumn) {
  const HandMadeDataset h("nav_errors");
  const std::string nav = h.path("navigation.csv");
  h.nav("time_s,north_m,east_m,down_m,yaw_deg,roll_deg\n0,0,0,-45,30,0\n");
  EXPECT_THAT(h.Error(), HasSubstr(nav + ":1:1: missing column 'pitch_deg' (or pitch_rad)"));
  h.nav("time_s,north_m,east_m,down_m,yaw,pitch_deg,roll_deg\n0,0,0,-45,30,0,0\n");
  EXPECT_THAT(h.Error(), HasSubstr("the column 'yaw' has no unit: rename it yaw_deg or yaw_rad"));
  h.nav(
      "time_s,north_m,east_m,down_m,yaw_deg,pitch_deg,roll_deg\n"
      "0,0,0,-45,30,0,0\n"
      "1,3.5,0,-45,30,0,0\n"
      "0.5,7,0,-45,30,0,0\n");
  EXPECT_THAT(h.Error(), HasSubstr(nav + ":4:1: time_s 0.5 is before the previous record's 1 "
                                         "(line 3): time runs backwards"));
  h.nav(
      "time_s,north_m,east_m,down_m,yaw_deg,pitch_deg,roll_deg\n"
      "0,0,0,-45,30,0,0\n"
      "1,3.5,0,-45,thirty,0,0\n");
  EXPECT_THAT(h.Error(), HasSubstr(nav + ":3:13: yaw_deg: expected a finite number, got 'thirty'"));
  h.nav("time_s,north_m,east_m,down_m,yaw_deg,pitch_deg,roll_deg\n0,0,0,-45,30,0\n");
  EXPECT_THAT(h.Error(), HasSubstr(nav + ":2:15: 6 fields, but the header (line 1) names 7"));
  h.nav(
      "time_s,north_m,east_m,down_m,yaw_deg,pitch_deg,roll_deg,gimbal_tilt_deg\n"
      "0,0,0,-45,30,0,0,45\n");
  EXPECT_THAT(h.Error(), HasSubstr(nav + ":1:57: column 'gimbal_tilt_deg': per-record gimbal "
                                         "angles are not supported"));
}

TEST(Dataset, FrameWithNoNavigationRecordNearItsTime) {
  const HandMadeDataset h("no_nav");
  const std::string frames = h.path("frames.csv");
  h.frames("file,time_s\nf0.png,0.5\nf1.png,1.0\nf2.png,2.5\n");
  EXPECT_THAT(h.Error(), HasSubstr(frames +
                                   ":4:1: frame f2.png at time_s 2.5 has no navigation "
                                   "record near it: " +
                                   h.path("navigation.csv") + " spans time_s 0 to 2"));
  // --time-offset moves the frame within the log.
  DatasetReadOptions shifted;
  shifted.time_offset_s = -0.5;
  EXPECT_EQ(h.Error(shifted), "");
  // A gap wider than navigation.max_gap_s.
  h.frames("file,time_s\nf0.png,0.5\nf1.png,1.5\n");
  h.nav(
      "time_s,north_m,east_m,down_m,yaw_deg,pitch_deg,roll_deg\n"
      "0,0,0,-45,30,0,0\n"
      "1,3.5,0,-45,30,0,0\n"
      "2.8,7,0,-45,30,0,0\n");
  EXPECT_THAT(h.Error(), HasSubstr("are 1.8 s apart, over navigation.max_gap_s 1 s"));
}

TEST(Dataset, FrameTimeRunningBackwards) {
  const HandMadeDataset h("frames_backwards");
  h.frames("file,time_s\nf0.png,0.5\nf1.png,1.5\nf2.png,1.0\n");
  EXPECT_THAT(h.Error(), HasSubstr(h.path("frames.csv") + ":4:8: time_s 1 is before the previous "
                                                          "frame's 1.5"));
}

TEST(Dataset, CalibrationOfAnotherImageSize) {
  const HandMadeDataset h("size");
  Write(h.dir / "camera_info.yaml",
        scenes::FormatRosCameraInfo(scenes::CameraIntrinsics::FromFieldOfView(640, 480, 30, true),
                                    "test"));
  EXPECT_THAT(h.Error(), HasSubstr(h.path("frames.csv") +
                                   ":2:1: frame f0.png is 64 x 48 pixels, but the "
                                   "calibration " +
                                   h.path("camera_info.yaml") + ":1:1 is for 640 x 480"));
}

TEST(Dataset, ImageThatIsNotAnImage) {
  const HandMadeDataset h("not_image");
  Write(h.dir / "f1.png", "this is text, not a PNG");
  EXPECT_THAT(h.Error(),
              HasSubstr(h.path("frames.csv") + ":3:1: frame f1.png: " + h.path("f1.png") +
                        ": the image file is not a PNG or JPEG file"));
}

TEST(Dataset, LocalLogNeedsAnOrigin) {
  const HandMadeDataset h("origin");
  std::string manifest = kManifest;
  manifest.erase(manifest.find("geodetic_origin"),
                 manifest.find("camera:") - manifest.find("geodetic_origin"));
  Write(h.dir / "dataset.yaml", manifest);
  EXPECT_THAT(h.Error(),
              HasSubstr("gives north/east metres, and the manifest has no geodetic_origin"));
}

TEST(Dataset, ManeuverFromTheTrack) {
  std::vector<estimator::NavMeasurement> line, arc;
  for (int i = 0; i < 100; ++i) {
    estimator::NavMeasurement m;
    m.time_s = i;
    m.p_in_nav = {3.44 * i, 0.3 * std::sin(i), -45};  // GPS-like wobble about a line
    line.push_back(m);
    const double a = i * 0.0471;  // 3.44 m/s on R = 73 m: 270 deg
    m.p_in_nav = {73 * std::cos(a), 73 * std::sin(a), -45};
    arc.push_back(m);
  }
  std::string why;
  EXPECT_EQ(ManeuverFromTrack(line, &why), scenes::Maneuver::kOverflight);
  EXPECT_EQ(ManeuverFromTrack(arc, &why), scenes::Maneuver::kLoiter);
  EXPECT_THAT(why, HasSubstr("a turn"));
}

// ---- a simulated flight written and read back -----------------------------------

// Writes the flight `s` (64 x 48 flat frames, the log `nav`) as a dataset
// into a fresh temporary directory `name`.
fs::path WriteFlight(const scenes::Scenario& s, const NavTimeline& nav, const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  renderer::ImageU8 image;
  image.width = 64;
  image.height = 48;
  image.pixels.assign(64 * 48, 7);
  DatasetWriter w(dir.string());
  for (int k = 0; k < scenes::FrameCount(s); ++k) w.AddFrame(k, scenes::FrameTime(s, k), image);
  w.Finish(s, nav, "written by dataset_test");
  return dir;
}

TEST(Dataset, WrittenFlightReadsBackTheSame) {
  scenes::Scenario s =
      scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/overflight_tags.yaml",
                           {"camera.width_px=64", "camera.height_px=48", "estimator.l1=7"});
  const NavTimeline nav = SimulateNavigation(scenes::Trajectory(s.flight), s.sensors, 3, 0);
  const fs::path dir = WriteFlight(s, nav, "geoloc_dataset_test_written");
  const Dataset d = ReadDataset(dir.string());
  ASSERT_EQ(static_cast<int>(d.frames.size()), scenes::FrameCount(s));
  for (size_t k = 0; k < d.frames.size(); ++k) {
    EXPECT_EQ(d.frames[k].time_s, scenes::FrameTime(s, static_cast<int>(k)));
  }
  ASSERT_EQ(d.navigation.records.size(), nav.samples().size());
  for (size_t i = 0; i < nav.samples().size(); ++i) {
    const estimator::NavMeasurement& a = nav.samples()[i];
    const estimator::NavMeasurement& b = d.navigation.records[i];
    EXPECT_EQ(a.time_s, b.time_s);
    EXPECT_EQ(a.p_in_nav, b.p_in_nav);
    EXPECT_EQ(a.attitude.yaw_rad, b.attitude.yaw_rad);
    EXPECT_EQ(a.attitude.pitch_rad, b.attitude.pitch_rad);
    EXPECT_EQ(a.attitude.roll_rad, b.attitude.roll_rad);
  }
  const scenes::Scenario v = ScenarioView(d);
  EXPECT_EQ(v.name, s.name);
  EXPECT_EQ(v.maneuver, s.maneuver);
  EXPECT_EQ(d.maneuver_source, "manifest");
  EXPECT_EQ(v.camera.mount, s.camera.mount);
  EXPECT_EQ(v.camera.depression_deg, s.camera.depression_deg);
  EXPECT_EQ(v.camera.intrinsics.fx_px, s.camera.intrinsics.fx_px);
  EXPECT_EQ(v.camera.intrinsics.distortion.k2, s.camera.intrinsics.distortion.k2);
  EXPECT_EQ(v.sensors.gps_rate_hz, s.sensors.gps_rate_hz);
  EXPECT_EQ(v.sensors.sigma_yaw_deg, s.sensors.sigma_yaw_deg);
  EXPECT_EQ(v.sensors.sigma_px, s.sensors.sigma_px);
  EXPECT_EQ(v.sensors.yaw_bias_deg, s.sensors.yaw_bias_deg);
  EXPECT_EQ(v.flight.speed_mps, s.flight.speed_mps);
  EXPECT_EQ(v.flight.altitude_m, s.flight.altitude_m);
  EXPECT_EQ(v.goi.p_in_nav, s.goi.p_in_nav);
  EXPECT_EQ(v.target.p_in_nav, s.target.p_in_nav);
  EXPECT_EQ(v.estimator.l1, 7);
  EXPECT_EQ(v.estimator.methods, s.estimator.methods);
  EXPECT_EQ(v.detector.quad_decimate, s.detector.quad_decimate);
  // The scenario's shot frame: the one nearest shot_time_s at its frame rate.
  EXPECT_EQ(d.shot_frame, std::lround(s.target.shot_time_s * s.camera.frame_rate_hz));
  ASSERT_EQ(d.manifest.tags.size(), s.world.tags.size());
  for (size_t i = 0; i < s.world.tags.size(); ++i) {
    EXPECT_EQ(d.manifest.tags[i].family, s.world.tags[i].family);
    EXPECT_EQ(d.manifest.tags[i].id, s.world.tags[i].id);
    EXPECT_EQ(d.manifest.tags[i].size_m, s.world.tags[i].size_m);
    EXPECT_EQ(d.manifest.tags[i].role, s.world.tags[i].role);
  }
  const TruthKnown known = TruthKnownOf(d);
  EXPECT_FALSE(known.camera_pose);
  EXPECT_TRUE(known.points && known.yaw_bias && known.h);
  fs::remove_all(dir);
}

// The truth h of a written flight is the flown one: a waypoint flight sets
// its altitude by its points, not flight.altitude_m, and a climbing flight
// has none (evaluation.h, LevelFlightTrueRelativeAltitudeM).
TEST(Dataset, WrittenTruthHeightIsTheFlownOneAndNoneForAClimb) {
  const std::string path = std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/waypoints_tags.yaml";
  auto written_truth = [&path](const std::vector<std::string>& sets) {
    std::vector<std::string> all = {"camera.width_px=64", "camera.height_px=48",
                                    "camera.frame_rate_hz=0.5"};
    all.insert(all.end(), sets.begin(), sets.end());
    const scenes::Scenario s = scenes::LoadScenario(path, all);
    const NavTimeline nav = SimulateNavigation(scenes::Trajectory(s.flight), s.sensors, 3, 0);
    const fs::path dir = WriteFlight(s, nav, "geoloc_dataset_test_truth_h");
    const scenes::DatasetTruth truth = ReadDataset(dir.string()).manifest.truth;
    fs::remove_all(dir);
    return truth;
  };
  // As bundled: 5 m up along the north side.
  EXPECT_FALSE(written_truth({}).has_h);
  // Every point at 50 m, flight.altitude_m still 45: level at 50 m.
  const scenes::DatasetTruth level = written_truth(
      {"flight.waypoints.points[0].altitude_m=50", "flight.waypoints.points[1].altitude_m=50"});
  ASSERT_TRUE(level.has_h);
  EXPECT_DOUBLE_EQ(level.h_m, -50.0);  // the GOI at down 0, 50 m below
}

}  // namespace
}  // namespace geoloc::harness

namespace geoloc::harness {
namespace {

// A gimbal's dataset: the manifest says camera.mount: gimbal, the log
// carries gimbal_pan_deg and gimbal_tilt_deg, and each frame's reported
// angles are the log's, interpolated to the frame's time like the attitude.
TEST(Dataset, GimbalLogGivesEachFramesReportedAngles) {
  const HandMadeDataset h("gimbal");
  Write(h.dir / "dataset.yaml",
        EditedManifest("  mount: forward\n  depression_deg: 45\n", "  mount: gimbal\n"));
  h.nav(
      "time_s,north_m,east_m,down_m,yaw_deg,pitch_deg,roll_deg,gimbal_pan_deg,gimbal_tilt_deg\n"
      "0,0,0,-45,30,0,0,170,40\n"
      "1,3.5,0,-45,30,0,0,-170,50\n"
      "2,7,0,-45,30,0,0,-160,60\n");
  const Dataset d = ReadDataset(h.dir.string());
  ASSERT_EQ(d.navigation.gimbal.size(), 3u);
  EXPECT_EQ(ScenarioView(d).camera.mount, scenes::CameraMountKind::kGimbal);
  // Frame 0 at 0.5 s: halfway from 170 to -170 deg the shorter way (180 deg),
  // tilt 45; at a record's own time, the record's angles.
  const scenes::GimbalAngles a = GimbalAt(d.navigation, 0.5);
  EXPECT_NEAR(geometry::WrapAngle(a.pan_rad - M_PI), 0.0, 1e-12);
  EXPECT_NEAR(a.tilt_rad, geometry::DegToRad(45.0), 1e-12);
  const scenes::GimbalAngles b = GimbalAt(d.navigation, 1.0);
  EXPECT_EQ(b.pan_rad, geometry::DegToRad(-170.0));
  EXPECT_EQ(b.tilt_rad, geometry::DegToRad(50.0));
  EXPECT_EQ(GimbalAt(d.navigation, 9.0).tilt_rad, geometry::DegToRad(60.0));  // held
}

TEST(Dataset, GimbalColumnsAndMountMustAgree) {
  const HandMadeDataset h("gimbal_errors");
  const std::string nav = h.path("navigation.csv");
  Write(h.dir / "dataset.yaml",
        EditedManifest("  mount: forward\n  depression_deg: 45\n", "  mount: gimbal\n"));
  // A gimbal's log without its angles.
  EXPECT_THAT(h.Error(), HasSubstr(nav + ":1:1: missing column 'gimbal_pan_deg'"));
  h.nav(
      "time_s,north_m,east_m,down_m,yaw_deg,pitch_deg,roll_deg,gimbal_pan_deg,gimbal_roll_deg\n"
      "0,0,0,-45,30,0,0,10,0\n");
  EXPECT_THAT(h.Error(), HasSubstr(nav + ":1:1: missing column 'gimbal_tilt_deg'"));
  h.nav(
      "time_s,north_m,east_m,down_m,yaw_deg,pitch_deg,roll_deg,gimbal_pan_deg,gimbal_tilt_deg,"
      "gimbal_roll_deg\n0,0,0,-45,30,0,0,10,40,0\n");
  EXPECT_THAT(h.Error(), HasSubstr("column 'gimbal_roll_deg': unknown gimbal column"));
  h.nav(
      "time_s,north_m,east_m,down_m,yaw_deg,pitch_deg,roll_deg,gimbal_pan_deg,gimbal_tilt_deg\n"
      "0,0,0,-45,30,0,0,10,400\n");
  EXPECT_THAT(h.Error(), HasSubstr("gimbal_tilt_deg 400 is outside [-90, 180]"));
  // A fixed mount's azimuth and roll go with mount: fixed only.
  EXPECT_THAT(
      ManifestError(EditedManifest("  mount: forward\n", "  mount: forward\n  azimuth_deg: 5\n")),
      HasSubstr("camera.azimuth_deg is only used with mount: fixed"));
  EXPECT_THAT(
      ManifestError(EditedManifest("  mount: forward\n", "  mount: fixed\n  roll_deg: 200\n")),
      HasSubstr("camera.roll_deg must be in [-180, 180] degrees (got 200)"));
  // A fixed mount's depression has no place beside a gimbal.
  EXPECT_THAT(ManifestError(EditedManifest("  mount: forward\n", "  mount: gimbal\n")),
              HasSubstr("camera.depression_deg is for a fixed mount; a gimbal's angles are the "
                        "navigation log's gimbal_pan_deg and gimbal_tilt_deg columns"));
}

// The noise of a gimbal's logged angles the estimators weight with
// (sensors.sigma_pan_deg, sigma_tilt_deg): the scenario's report sigmas
// in the dataset's scenario; refused with a fixed mount, whose log has no
// angles.
TEST(Dataset, GimbalSigmasAreTheScenariosReportNoise) {
  const std::string gimbal =
      EditedManifest("  mount: forward\n  depression_deg: 45\n", "  mount: gimbal\n") +
      "sensors: {sigma_pan_deg: 0.3, sigma_tilt_deg: 0.2}\n";
  const scenes::DatasetManifest m = scenes::LoadDatasetManifestFromString(gimbal, "d.yaml", "/x");
  EXPECT_EQ(m.gimbal_report.sigma_pan_deg, 0.3);
  EXPECT_EQ(m.gimbal_report.sigma_tilt_deg, 0.2);
  EXPECT_EQ(m.sensors.sigma_yaw_deg, scenes::SensorSpec{}.sigma_yaw_deg);  // the others' defaults
  EXPECT_THAT(ManifestError(std::string(kManifest) + "sensors: {sigma_pan_deg: 0.3}\n"),
              HasSubstr("sensors.sigma_pan_deg is the noise of a gimbal's reported angle, but "
                        "camera.mount is not gimbal"));
  EXPECT_THAT(ManifestError(
                  EditedManifest("  mount: forward\n  depression_deg: 45\n", "  mount: gimbal\n") +
                  "sensors: {sigma_tilt_deg: -1}\n"),
              HasSubstr("sensors.sigma_tilt_deg must be in [0, 30] deg (got -1)"));
}

}  // namespace
}  // namespace geoloc::harness
