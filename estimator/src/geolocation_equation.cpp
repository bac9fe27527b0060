#include "geoloc/estimator/geolocation_equation.h"

#include <cmath>
#include <sstream>

namespace geoloc::estimator {

std::string MeasurementNoise::Check() const {
  const double s[] = {sigma_north_m, sigma_east_m,    sigma_down_m,   sigma_image_x,
                      sigma_image_y, sigma_pitch_rad, sigma_roll_rad, sigma_yaw_rad,
                      sigma_pan_rad, sigma_tilt_rad};
  const char* names[] = {"sigma_north_m", "sigma_east_m",    "sigma_down_m",   "sigma_image_x",
                         "sigma_image_y", "sigma_pitch_rad", "sigma_roll_rad", "sigma_yaw_rad",
                         "sigma_pan_rad", "sigma_tilt_rad"};
  for (int i = 0; i < 10; ++i) {
    if (!std::isfinite(s[i]) || s[i] < 0.0) {
      return std::string("MeasurementNoise.") + names[i] + " must be finite and >= 0";
    }
  }
  return "";
}

Eigen::Matrix<double, 7, 7> MeasurementNoise::Q1() const {
  Eigen::Matrix<double, 7, 1> s;
  s << sigma_north_m, sigma_east_m, sigma_down_m, sigma_image_x, sigma_image_y, sigma_pitch_rad,
      sigma_roll_rad;
  return s.cwiseProduct(s).asDiagonal();
}

Eigen::Matrix2d MeasurementNoise::QGimbal() const {
  return Eigen::Vector2d(sigma_pan_rad * sigma_pan_rad, sigma_tilt_rad * sigma_tilt_rad)
      .asDiagonal();
}

namespace {
// [v]x, the cross-product matrix: [v]x w = v x w.
Eigen::Matrix3d Cross(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}
}  // namespace

GimbalMountDerivatives GimbalMountDerivativesOf(const Eigen::Matrix3d& R) {
  // bearing.h: pan on the left about body down, tilt on the right about
  // the camera's x axis, in the sense that lowers the optical axis.
  GimbalMountDerivatives d;
  d.d_pan = Cross(Eigen::Vector3d::UnitZ()) * R;
  d.d_tilt = -R * Cross(Eigen::Vector3d::UnitX());
  return d;
}

Eigen::Matrix3d PerturbGimbalMount(const Eigen::Matrix3d& R, double d_pan_rad, double d_tilt_rad) {
  const double cp = std::cos(d_pan_rad), sp = std::sin(d_pan_rad);
  const double ct = std::cos(d_tilt_rad), st = std::sin(d_tilt_rad);
  Eigen::Matrix3d Rz, Rx_minus;
  Rz << cp, -sp, 0.0, sp, cp, 0.0, 0.0, 0.0, 1.0;
  Rx_minus << 1.0, 0.0, 0.0, 0.0, ct, st, 0.0, -st, ct;  // Rx(-d_tilt)
  return Rz * R * Rx_minus;
}

std::string GeolocationEquationOptions::Check() const {
  if (!(min_ray_depression_rad > 0.0 && min_ray_depression_rad < M_PI / 2)) {
    return "GeolocationEquationOptions.min_ray_depression_rad must be in (0, pi/2)";
  }
  return "";
}

Eigen::Vector3d RayInNav(const Bearing& bearing, const Eigen::Matrix3d& R_body_from_camera,
                         double yaw_bias_rad) {
  geometry::Attitude a = bearing.nav.attitude;
  a.yaw_rad -= yaw_bias_rad;
  const Eigen::Vector3d ray_in_camera(bearing.xy_image.x(), bearing.xy_image.y(), 1.0);
  return geometry::RotationNavFromBody(a) * (MountOf(bearing, R_body_from_camera) * ray_in_camera);
}

GeolocationLinearization LinearizeGeolocation(const Bearing& bearing,
                                              const Eigen::Matrix3d& R_fixed_body_from_camera,
                                              double goi_down_m, double yaw_bias_rad,
                                              const GeolocationEquationOptions& options) {
  GeolocationLinearization out;
  // Every eq (1) evaluation passes here (the single shot, the usual
  // approach, the WLS of eq (9)): a NaN or negative threshold would
  // otherwise reject every ray, or accept rays that never meet the ground.
  if (std::string bad = options.Check(); !bad.empty()) {
    out.status = Status::kInvalidInput;
    out.message = bad;
    return out;
  }
  const Eigen::Matrix3d& R_body_from_camera = MountOf(bearing, R_fixed_body_from_camera);
  geometry::Attitude a = bearing.nav.attitude;
  a.yaw_rad -= yaw_bias_rad;
  const geometry::RotationNavFromBodyDerivatives R =
      geometry::RotationNavFromBodyWithDerivatives(a);
  const Eigen::Vector3d c =
      R_body_from_camera * Eigen::Vector3d(bearing.xy_image.x(), bearing.xy_image.y(), 1.0);
  const Eigen::Vector3d d = R.R * c;  // ray in NED; eq (1)'s C_b^n [x_f y_f f]

  // Eq (1) needs the ray to go down towards the GOI; the paper's denominator
  // (0,0,1) C_b^n [x_f y_f f] is -d.z() in NED.
  const double depression = std::atan2(d.z(), d.head<2>().norm());
  if (!(depression >= options.min_ray_depression_rad)) {
    out.status = Status::kRayAboveHorizon;
    std::ostringstream m;
    m << "bearing at t=" << bearing.nav.time_s << " s points " << depression * 180.0 / M_PI
      << " deg below the horizon (need at least " << options.min_ray_depression_rad * 180.0 / M_PI
      << ")";
    out.message = m.str();
    return out;
  }
  // Height of the GOI below the UAV along NED down: z_p - z_v in the paper's
  // up axis is the negative of this, and the ratio in eq (1) is unchanged.
  const double dz = goi_down_m - bearing.nav.p_in_nav.z();
  const double s = dz / d.z();
  out.F = bearing.nav.p_in_nav.head<2>() + s * d.head<2>();

  // dF/dq for anything that moves the ray: dz * (d_xy' d_z - d_xy d_z') / d_z^2.
  auto through_ray = [&](const Eigen::Vector3d& dd) -> Eigen::Vector2d {
    return dz * (dd.head<2>() * d.z() - d.head<2>() * dd.z()) / (d.z() * d.z());
  };
  out.A.col(0) << 1.0, 0.0;                                     // x_v (north)
  out.A.col(1) << 0.0, 1.0;                                     // y_v (east)
  out.A.col(2) = -d.head<2>() / d.z();                          // z_v (down)
  out.A.col(3) = through_ray(R.R * R_body_from_camera.col(0));  // x_f
  out.A.col(4) = through_ray(R.R * R_body_from_camera.col(1));  // y_f
  out.A.col(5) = through_ray(R.d_pitch * c);                    // theta
  out.A.col(6) = through_ray(R.d_roll * c);                     // phi
  out.B = through_ray(R.d_yaw * c);                             // psi
  if (bearing.R_body_from_camera) {
    // A gimbal bearing's mount is built from the reported pan and tilt:
    // their noise moves the ray through dR/dpan and dR/dtilt (bearing.h).
    const GimbalMountDerivatives dm = GimbalMountDerivativesOf(R_body_from_camera);
    const Eigen::Vector3d ray_in_camera(bearing.xy_image.x(), bearing.xy_image.y(), 1.0);
    out.G.col(0) = through_ray(R.R * (dm.d_pan * ray_in_camera));   // pan
    out.G.col(1) = through_ray(R.R * (dm.d_tilt * ray_in_camera));  // tilt
  }
  return out;
}

}  // namespace geoloc::estimator
