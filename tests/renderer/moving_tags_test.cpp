// Moving tags (a moving target's tag rides its track; docs/renderer.md,
// "Moving tags"): the shared placement (SceneMesh::TagsAt) against the
// target's own track; both backends draw the tag where it is at the
// frame's time, detected within 0.3 px of the analytic projection of the
// moved tag and many pixels from where it started, and within the
// two-backend bounds of each other; the sidecar and the tag windows follow
// it; a moving tag out of view changes no byte of a static world's image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "geoloc/harness/imaging/apriltag_detector.h"
#include "geoloc/harness/imaging/frame_pipeline.h"
#include "geoloc/renderer/embree_frame_renderer.h"
#include "geoloc/renderer/osmesa_frame_renderer.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/scenario_loader.h"
#include "renderer_test_support.h"

namespace geoloc::renderer {
namespace {

using test::Source;

// The bundled scenario of moving targets, noise-free (the backends are
// compared on noise-free images, as `geoloc check --backends` does).
scenes::Scenario TargetsTags(std::vector<std::string> extra = {}) {
  std::vector<std::string> sets = {"render.noise.electrons_at_white=0",
                                   "render.noise.read_noise_e=0"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return scenes::LoadScenario(Source("scenes/tags/targets_tags.yaml"), sets);
}

int TagWithId(const SceneMesh& mesh, int id) {
  for (const TagInstance& t : mesh.tags) {
    if (t.spec.family == "tag36h11" && t.spec.id == id) return t.index;
  }
  return -1;
}

TEST(MovingTags, PlacementIsTheTargetsTrack) {
  const scenes::Scenario s = TargetsTags();
  const SceneMesh mesh = BuildSceneMesh(s);
  const int truck = TagWithId(mesh, 1), shed = TagWithId(mesh, 2), van = TagWithId(mesh, 4);
  ASSERT_GE(truck, 0);
  ASSERT_GE(shed, 0);
  ASSERT_GE(van, 0);
  EXPECT_TRUE(mesh.tags[truck].moves());
  EXPECT_FALSE(mesh.tags[shed].moves());
  EXPECT_TRUE(mesh.tags[van].moves());
  EXPECT_EQ(mesh.moving_surfaces.size(), 2u);
  for (const double t : {0.0, 4.0, 12.5, 26.0, 33.0}) {
    const std::vector<TagInstance> at = mesh.TagsAt(t);
    // Each moving tag sits where its target is then, lifted as every tag is.
    for (const auto& [k, target] :
         {std::pair{truck, &s.target}, std::pair{van, &s.other_targets[1]}}) {
      const Eigen::Vector3d expected = target->PositionAt(t) - Eigen::Vector3d(0, 0, kTagLiftM);
      EXPECT_LT((at[k].centre_in_nav - expected).norm(), 1e-12) << "t " << t;
      for (int c = 0; c < 4; ++c) {
        const Eigen::Vector3d d = mesh.tags[k].corners_in_nav[c] - mesh.tags[k].centre_in_nav;
        EXPECT_LT((at[k].corners_in_nav[c] - at[k].centre_in_nav - d).norm(), 1e-12);
      }
      // The drawn quad moves with it.
      const std::vector<float> p =
          mesh.SurfacePositionsAt(mesh.moving_surfaces[k == truck ? 0 : 1], t);
      const Surface& surface = mesh.surfaces[mesh.moving_surfaces[k == truck ? 0 : 1]];
      ASSERT_EQ(surface.tag_index, k);
      const Eigen::Vector3d offset = target->PositionAt(t) - target->p_in_nav;
      for (size_t i = 0; i < p.size(); ++i) {
        EXPECT_NEAR(p[i], surface.positions[i] + offset[static_cast<int>(i % 3)], 1e-5);
      }
    }
    EXPECT_EQ(at[shed].centre_in_nav, mesh.tags[shed].centre_in_nav);
  }
  // The van waits at its first point until start_time_s (5 s).
  EXPECT_EQ(mesh.TagsAt(4.0)[van].centre_in_nav, mesh.tags[van].centre_in_nav);
}

TEST(MovingTags, AMovingTagOffTheGroundIsRefused) {
  const scenes::Scenario s =
      TargetsTags({"world.ground.down_m=0.5"});  // the ground 0.5 m below the tags and tracks
  const std::string m = test::WorldErrorOf(s);
  EXPECT_NE(m.find("world.tags[1].down_m"), std::string::npos) << m;
  EXPECT_NE(m.find("\"truck\""), std::string::npos) << m;
  EXPECT_NE(m.find("casts no shadow"), std::string::npos) << m;
}

// A window around the tag's print where it is at the frame's time (both
// backends can render part of the image), 24 px beyond its corners.
PixelWindow WindowAround(const scenes::CameraModel& model, const TagProjection& p) {
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
  for (const ProjectedPoint& c : p.corners) {
    u0 = std::min(u0, c.px.x());
    u1 = std::max(u1, c.px.x());
    v0 = std::min(v0, c.px.y());
    v1 = std::max(v1, c.px.y());
  }
  const int w = model.intrinsics().width_px, h = model.intrinsics().height_px;
  PixelWindow win;
  win.x0 = std::max(0, static_cast<int>(std::floor(u0)) - 24);
  win.y0 = std::max(0, static_cast<int>(std::floor(v0)) - 24);
  win.width = std::min(w, static_cast<int>(std::ceil(u1)) + 24) - win.x0;
  win.height = std::min(h, static_cast<int>(std::ceil(v1)) + 24) - win.y0;
  return win;
}

struct Found {
  bool ok = false;
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  // full-image pixels
};

Found Detect(harness::AprilTagDetector& detector, const RenderedFrame& frame, int id) {
  Found f;
  for (const harness::AprilTagDetection& d : harness::DetectInFrame(detector, frame)) {
    if (d.family != "tag36h11" || d.id != id) continue;
    f.ok = true;
    f.centre_px = d.centre_px + Eigen::Vector2d(frame.area.x0, frame.area.y0);
  }
  return f;
}

// The truck at three frames and the van at one, each while it moves and in
// full view, each rendered in a window around the tag, at 1280 x 960 (the
// tags 50-56 px across, as in the 44 px views `geoloc check --backends`
// holds the backends on; at 640 x 480 the two differ by up to 0.12 px on
// these 25 px tags, as they do on a static tag there). Each backend's
// detection is within 0.3 px of the analytic projection of the moved tag
// (renderer.md, "Image trust": 0.3 px max against the truth) and many
// pixels from the projection of the tag where it started; the two backends
// are within 0.15 px of each other at every view and 0.05 px rms.
TEST(MovingTags, BothBackendsDrawTheTagWhereItIsAtTheFramesTime) {
  const scenes::Scenario s = TargetsTags({"camera.width_px=1280", "camera.height_px=960"});
  const FrameSetup setup(s);
  const SceneMesh& mesh = setup.mesh();
  harness::AprilTagDetector detector;
  struct View {
    int frame, id;
  };
  // The frames that see the whole tag while it moves, more than 5 m from
  // its start: the truck's first, middle and last, and the van's middle.
  std::vector<View> views;
  for (const auto& [id, target] : {std::pair{1, &s.target}, std::pair{4, &s.other_targets[1]}}) {
    const int k = TagWithId(mesh, id);
    std::vector<int> moving;
    for (int f = 0; f < scenes::FrameCount(s); ++f) {
      const double t = scenes::FrameTime(s, f);
      if (target->VelocityAt(t).norm() == 0.0 || mesh.tags[k].OffsetAt(t).norm() < 5.0) continue;
      if (ProjectTag(setup.camera_model(), setup.FramePose(f), mesh.tags[k].At(t)).in_view) {
        moving.push_back(f);
      }
    }
    ASSERT_GE(moving.size(), 3u) << "tag " << id;
    if (id == 1) {
      views.push_back({moving.front(), id});
      views.push_back({moving.back(), id});
    }
    views.push_back({moving[moving.size() / 2], id});
  }
  double between2 = 0.0;
  int compared = 0;
  for (const View& v : views) {
    const int k = TagWithId(mesh, v.id);
    const double t = scenes::FrameTime(s, v.frame);
    const geometry::Rigid3d pose = setup.FramePose(v.frame);
    const TagInstance moved = mesh.tags[k].At(t);
    ASSERT_GT(moved.OffsetAt(t).norm(), 5.0) << "frame " << v.frame;
    const TagProjection truth = ProjectTag(setup.camera_model(), pose, moved);
    ASSERT_TRUE(truth.in_view) << "frame " << v.frame;
    const TagProjection start = ProjectTag(setup.camera_model(), pose, mesh.tags[k]);
    const PixelWindow window = WindowAround(setup.camera_model(), truth);
    const EmbreeFrameRenderer embree(s, 2, window);
    const OsmesaFrameRenderer osmesa(s, 2, window);
    const Found a = Detect(detector, embree.Render(v.frame), v.id);
    const Found b = Detect(detector, osmesa.Render(v.frame), v.id);
    ASSERT_TRUE(a.ok && b.ok) << "frame " << v.frame << " id " << v.id;
    const double ea = (a.centre_px - truth.centre.px).norm();
    const double eb = (b.centre_px - truth.centre.px).norm();
    const double apart = (a.centre_px - b.centre_px).norm();
    const double from_start = (a.centre_px - start.centre.px).norm();
    std::printf(
        "frame %d tag %d (moved %.2f m): embree %.4f px, osmesa %.4f px from the truth, %.4f "
        "px apart; %.1f px from the start's projection\n",
        v.frame, v.id, moved.OffsetAt(t).norm(), ea, eb, apart, from_start);
    EXPECT_LT(ea, 0.3) << "frame " << v.frame;
    EXPECT_LT(eb, 0.3) << "frame " << v.frame;
    EXPECT_LT(apart, 0.15) << "frame " << v.frame;
    EXPECT_GT(from_start, 50.0) << "frame " << v.frame;
    between2 += apart * apart;
    ++compared;
  }
  EXPECT_LT(std::sqrt(between2 / compared), 0.05);
}

// The sidecar, the tag windows (render.region: tags) and the id mask
// follow the moving tag: the sidecar's centre is the moved tag's
// projection, the windows and the mask hold it and not the start.
TEST(MovingTags, SidecarAndTagWindowsFollowTheTag) {
  const scenes::Scenario s = TargetsTags({"render.region=tags"});
  const EmbreeFrameRenderer r(s, 2);
  const int truck = TagWithId(r.mesh(), 1);
  const int frame = 116;
  const RenderedFrame f = r.Render(frame);
  const TagInstance moved = r.mesh().tags[truck].At(f.time_s);
  const TagProjection p = ProjectTag(r.camera_model(), f.nav_from_camera, moved);
  ASSERT_TRUE(p.in_view);
  const nlohmann::json j = r.Sidecar(f, {});
  const nlohmann::json& tag = j["tags"][truck];
  EXPECT_EQ(tag["rides"], "truck");
  EXPECT_EQ(tag["centre_px"][0].get<double>(), p.centre.px.x());
  EXPECT_EQ(tag["centre_px"][1].get<double>(), p.centre.px.y());
  EXPECT_EQ(tag["centre_in_nav_m"][0].get<double>(), moved.centre_in_nav.x());
  EXPECT_TRUE(tag["in_view"].get<bool>());
  EXPECT_FALSE(j["tags"][2].contains("rides"));  // the shed stays put
  const auto inside = [&](const Eigen::Vector2d& px) {
    for (const PixelWindow& w : f.windows) {
      if (px.x() >= w.x0 && px.x() < w.x0 + w.width && px.y() >= w.y0 && px.y() < w.y0 + w.height)
        return true;
    }
    return false;
  };
  EXPECT_TRUE(inside(p.centre.px));
  const TagProjection start = ProjectTag(r.camera_model(), f.nav_from_camera, r.mesh().tags[truck]);
  EXPECT_FALSE(start.centre.in_image && inside(start.centre.px));
  // The id mask (the film's tag per pixel, what render.id_mask writes)
  // marks the truck where it is, not where it started.
  const Film whole = WholeFilm(f);
  EXPECT_EQ(whole.Tag(static_cast<int>(std::lround(p.centre.px.x())),
                      static_cast<int>(std::lround(p.centre.px.y()))),
            truck);
  if (start.centre.in_image) {
    EXPECT_NE(whole.Tag(static_cast<int>(std::lround(start.centre.px.x())),
                        static_cast<int>(std::lround(start.centre.px.y()))),
              truck);
  }
  // The windows' frame finds the truck where it is.
  harness::AprilTagDetector detector;
  const Found found = Detect(detector, f, 1);
  ASSERT_TRUE(found.ok);
  EXPECT_LT((found.centre_px - p.centre.px).norm(), 0.3);
}

// (c) A moving tag that stays out of view changes no byte of the image or
// the id mask: the static scene is the same BVH (the moving tags are not in
// it) and the moving tags' scene is met by no ray. The frames show the
// GOI's and the target's tags and the crate's shadow.
TEST(MovingTags, AMovingTagOutOfViewChangesNoByteOfAStaticWorld) {
  const scenes::Scenario plain = test::Bundled({"render.spp=4"});
  // The same world with a fifth tag, last (the others keep their indices),
  // marking a decoy that moves far out of view.
  std::string text = test::Slurp(Source("scenes/tags/overflight_tags.yaml"));
  const auto replace = [&](const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("target: {north_m: 58,", "target: {tag_id: 1, north_m: 58,");
  replace("  models:\n",
          "    - {family: tag36h11, id: 7, size_m: 1.5, north_m: 900, east_m: 900, role: target}\n"
          "  models:\n");
  text +=
      "targets:\n"
      "  - name: far\n"
      "    role: decoy\n"
      "    tag_id: 7\n"
      "    track: {speed_mps: 5, points: [{north_m: 900, east_m: 900}, {north_m: 900, east_m: "
      "700}]}\n";
  scenes::Scenario more = scenes::LoadScenarioFromString(
      text, Source("scenes/tags/overflight_tags.yaml"),
      {"camera.width_px=160", "camera.height_px=120", "render.spp=4"});
  more.source_path = plain.source_path;  // its texture's path is relative to the file
  const EmbreeFrameRenderer a(plain, 2), b(more, 2);
  ASSERT_FALSE(a.mesh().any_moving_tag());
  ASSERT_TRUE(b.mesh().any_moving_tag());
  for (const int frame : {40, 70, 110}) {
    const RenderedFrame fa = a.Render(frame), fb = b.Render(frame);
    EXPECT_EQ(fa.image.pixels, fb.image.pixels) << "frame " << frame;
    const Film wa = WholeFilm(fa), wb = WholeFilm(fb);
    for (int y = 0; y < wa.height(); ++y) {
      for (int x = 0; x < wa.width(); ++x) {
        ASSERT_EQ(wa.Tag(x, y), wb.Tag(x, y)) << frame << " " << x << " " << y;
        ASSERT_EQ(wa.Depth(x, y), wb.Depth(x, y)) << frame << " " << x << " " << y;
      }
    }
  }
}

// Frames render concurrently (the harness's prefetch and frame pipeline):
// a moving-tag frame rendered on several threads at once gives the bytes it
// gives alone.
TEST(MovingTags, ConcurrentFramesGiveTheSameBytes) {
  const scenes::Scenario s = TargetsTags({"camera.width_px=320", "camera.height_px=240"});
  const EmbreeFrameRenderer r(s, 1);
  const std::vector<int> frames = {100, 104, 108, 112};
  std::vector<std::vector<std::uint8_t>> alone;
  for (const int k : frames) alone.push_back(r.Render(k).image.pixels);
  std::vector<std::vector<std::uint8_t>> together(frames.size());
  std::vector<std::thread> threads;
  for (size_t i = 0; i < frames.size(); ++i) {
    threads.emplace_back([&, i] { together[i] = r.Render(frames[i]).image.pixels; });
  }
  for (std::thread& t : threads) t.join();
  for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(alone[i], together[i]) << frames[i];
  // And the truck moved between them: the images differ.
  EXPECT_NE(alone[0], alone[3]);
}

// A moving tag is drawn as a static tag at the same place would be: at a
// frame of the truck's track, the bundled scenario's detections of the
// truck's tag agree, in each backend, with those of the same world whose
// truck is static where the moving one is then (its tag put there in
// world.tags), to 1e-3 px. The static path is the one `geoloc check` holds
// to the analytic truth; the float vertices differ only in rounding.
TEST(MovingTags, AMovingTagIsDrawnAsAStaticTagAtTheSamePlace) {
  const scenes::Scenario moving = TargetsTags();
  const int frame = 118;  // t = 29.5 s, 11.8 m along the track
  const double t = scenes::FrameTime(moving, frame);
  const Eigen::Vector3d p = moving.target.PositionAt(t);
  std::string text = test::Slurp(Source("scenes/tags/targets_tags.yaml"));
  const auto replace = [&](const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  char north[64], east[64];
  std::snprintf(north, sizeof north, "%.17g", p.x());
  std::snprintf(east, sizeof east, "%.17g", p.y());
  replace(
      "  track: {speed_mps: 0.4, points: [{north_m: 52, east_m: 6}, {north_m: 60, east_m: -4}]}\n",
      std::string("  north_m: ") + north + "\n  east_m: " + east + "\n");
  replace("id: 1, size_m: 1.5, north_m: 52, east_m: 6",
          std::string("id: 1, size_m: 1.5, north_m: ") + north + ", east_m: " + east);
  scenes::Scenario still = scenes::LoadScenarioFromString(
      text, "still.yaml", {"render.noise.electrons_at_white=0", "render.noise.read_noise_e=0"});
  still.source_path = moving.source_path;  // its texture's path is relative to the file
  const FrameSetup setup(moving);
  const int truck = TagWithId(setup.mesh(), 1);
  ASSERT_TRUE(setup.mesh().tags[truck].moves());
  const TagProjection truth =
      ProjectTag(setup.camera_model(), setup.FramePose(frame), setup.mesh().tags[truck].At(t));
  ASSERT_TRUE(truth.in_view);
  const PixelWindow window = WindowAround(setup.camera_model(), truth);
  harness::AprilTagDetector detector;
  const EmbreeFrameRenderer embree_moving(moving, 2, window), embree_still(still, 2, window);
  const OsmesaFrameRenderer osmesa_moving(moving, 2, window), osmesa_still(still, 2, window);
  ASSERT_FALSE(embree_still.mesh().tags[truck].moves());
  for (const auto& [name, a, b] :
       {std::tuple<const char*, const FrameRenderer*, const FrameRenderer*>{
            "embree", &embree_moving, &embree_still},
        {"osmesa", &osmesa_moving, &osmesa_still}}) {
    const Found fa = Detect(detector, a->Render(frame), 1);
    const Found fb = Detect(detector, b->Render(frame), 1);
    ASSERT_TRUE(fa.ok && fb.ok) << name;
    std::printf("%s: moving tag (%.4f, %.4f) px, static tag there (%.4f, %.4f) px\n", name,
                fa.centre_px.x(), fa.centre_px.y(), fb.centre_px.x(), fb.centre_px.y());
    EXPECT_LT((fa.centre_px - fb.centre_px).norm(), 1e-3) << name;
  }
}

}  // namespace
}  // namespace geoloc::renderer
