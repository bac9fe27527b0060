#pragma once
// One Embree device per process use, set up as Embree's minimal tutorial
// does: rtcNewDevice, an error callback that reports Embree's errors, and release in the destructor
// (RAII).
#include <memory>
#include <string>

struct RTCDeviceTy;

namespace geoloc::renderer {

class EmbreeDevice {
 public:
  // `config` is Embree's device configuration string ("" for defaults).
  // Throws std::runtime_error naming the Embree error when creation fails.
  explicit EmbreeDevice(const std::string& config = "");
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  RTCDeviceTy* get() const { return device_; }
  // Embree's version as "major.minor.patch".
  static std::string Version();

 private:
  RTCDeviceTy* device_ = nullptr;
};

}  // namespace geoloc::renderer
