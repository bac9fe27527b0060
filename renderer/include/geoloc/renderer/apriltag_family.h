#pragma once
// RAII ownership of one AprilTag family of the AprilTag library (its own
// codes and bit layout), by name. The renderer draws tag textures from it;
// the harness's detector decodes with it.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

struct apriltag_family;

namespace geoloc::renderer {

class AprilTagFamily {
 public:
  // Throws std::invalid_argument listing the known names for an unknown one.
  explicit AprilTagFamily(const std::string& name);
  ~AprilTagFamily();
  AprilTagFamily(const AprilTagFamily&) = delete;
  AprilTagFamily& operator=(const AprilTagFamily&) = delete;

  // Every family the AprilTag library ships.
  static const std::vector<std::string>& KnownNames();

  const std::string& name() const { return name_; }
  int code_count() const;       // ids are [0, code_count())
  int width_at_border() const;  // cells across the detected quad (black border square)
  int total_width() const;      // cells across the whole printed tag
  apriltag_family* get() const { return family_; }

  // The printed tag `id` as rows of `cells_px` x `cells_px` blocks per cell:
  // 0 = black, 255 = white, total_width() * cells_px square, row 0 at the
  // printed top. Drawn by the AprilTag library's apriltag_to_image.
  std::vector<std::uint8_t> Render(int id, int cells_px) const;

 private:
  std::string name_;
  apriltag_family* family_ = nullptr;
  void (*destroy_)(apriltag_family*) = nullptr;
};

}  // namespace geoloc::renderer
