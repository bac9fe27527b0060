#include "geoloc/renderer/apriltag_family.h"

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagCircle49h12.h>
#include <apriltag/tagCustom48h12.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>

#include <stdexcept>

namespace geoloc::renderer {
namespace {

struct FamilyEntry {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

const FamilyEntry kFamilies[] = {
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag36h10", tag36h10_create, tag36h10_destroy},
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy},
    {"tagCircle49h12", tagCircle49h12_create, tagCircle49h12_destroy},
    {"tagCustom48h12", tagCustom48h12_create, tagCustom48h12_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
    {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy},
};

}  // namespace

const std::vector<std::string>& AprilTagFamily::KnownNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const FamilyEntry& e : kFamilies) n.emplace_back(e.name);
    return n;
  }();
  return names;
}

AprilTagFamily::AprilTagFamily(const std::string& name) : name_(name) {
  for (const FamilyEntry& e : kFamilies) {
    if (name == e.name) {
      family_ = e.create();
      destroy_ = e.destroy;
    }
  }
  if (!family_) {
    std::string known;
    for (const std::string& n : KnownNames()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown AprilTag family '" + name + "' (known: " + known + ")");
  }
}

AprilTagFamily::~AprilTagFamily() {
  if (family_) destroy_(family_);
}

int AprilTagFamily::code_count() const { return static_cast<int>(family_->ncodes); }
int AprilTagFamily::width_at_border() const { return family_->width_at_border; }
int AprilTagFamily::total_width() const { return family_->total_width; }

std::vector<std::uint8_t> AprilTagFamily::Render(int id, int cells_px) const {
  if (id < 0 || id >= code_count()) {
    throw std::out_of_range("id " + std::to_string(id) + " is outside " + name_ + " (0.." +
                            std::to_string(code_count() - 1) + ")");
  }
  image_u8_t* cells = apriltag_to_image(family_, id);
  if (!cells) throw std::runtime_error("apriltag_to_image failed for " + name_);
  const int n = cells->width;
  const int side = n * cells_px;
  std::vector<std::uint8_t> out(static_cast<size_t>(side) * side);
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      out[static_cast<size_t>(y) * side + x] =
          cells->buf[(y / cells_px) * cells->stride + x / cells_px] ? 255 : 0;
    }
  }
  image_u8_destroy(cells);
  return out;
}

}  // namespace geoloc::renderer
