#include "geoloc/harness/outputs/geo_exports.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>
#include <vector>

#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/scenes/geodetic.h"
#include "geoloc/util/text.h"

namespace geoloc::harness {

using scenes::Wgs84;
using util::XmlEscape;
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kZ90OneSided = 1.6448536269514722;  // Phi^-1(0.95): |x| <= z with p = 0.9
constexpr double kCotStaleS = 3600.0;                // a fix stays current for an hour
constexpr const char* kHeightNote =
    "Heights are WGS84 ellipsoidal heights in metres (not above the geoid, as KML nominally "
    "expects: add the geoid undulation N to compare with MSL).";

// Ordered so that a reader sees "type" first; the bytes depend only on the
// insertion order, which is fixed.
using Json = nlohmann::ordered_json;

// The eigenvalues (major, minor) of the north/east block, clamped at 0
// against round-off on a nearly singular covariance.
std::pair<double, double> HorizontalVariances(const Eigen::Matrix3d& c) {
  const double mean = 0.5 * (c(0, 0) + c(1, 1));
  const double half_diff = 0.5 * (c(0, 0) - c(1, 1));
  const double cross = 0.5 * (c(0, 1) + c(1, 0));
  const double radius = std::hypot(half_diff, cross);
  return {std::max(0.0, mean + radius), std::max(0.0, mean - radius)};
}

// P(|e| <= r) for e ~ N(0, diag(a2, b2)). In polar coordinates of the
// standardised variables the radial integral is closed form, leaving
//   1 - (2 / pi) int_0^{pi/2} exp(-r^2 / (2 (a2 cos^2 t + b2 sin^2 t))) dt,
// a smooth integrand (periodic and even about 0 and pi/2) on which the
// midpoint rule converges geometrically.
double RadialCdf(double r, double a2, double b2) {
  constexpr int kSteps = 4096;
  double sum = 0.0;
  for (int i = 0; i < kSteps; ++i) {
    const double t = (i + 0.5) * (0.5 * kPi / kSteps);
    const double q = a2 * std::cos(t) * std::cos(t) + b2 * std::sin(t) * std::sin(t);
    if (q > 0.0) sum += std::exp(-r * r / (2.0 * q));
  }
  return 1.0 - sum / kSteps;
}

bool UsableCovariance(const MethodResult& m) {
  return m.has_covariance && m.target_covariance_ned_m2.allFinite();
}

Json Position(const Wgs84& w) { return Json::array({w.longitude_deg, w.latitude_deg, w.height_m}); }

Json Feature(Json geometry, Json properties) {
  Json f;
  f["type"] = "Feature";
  f["geometry"] = std::move(geometry);
  f["properties"] = std::move(properties);
  return f;
}

Json PointGeometry(const Wgs84& w) { return {{"type", "Point"}, {"coordinates", Position(w)}}; }

Json Matrix(const Eigen::Matrix3d& c) {
  Json rows = Json::array();
  for (int i = 0; i < 3; ++i) rows.push_back(Json::array({c(i, 0), c(i, 1), c(i, 2)}));
  return rows;
}

std::vector<Wgs84> Track(const scenes::Scenario& s, const Observations& obs) {
  std::vector<Wgs84> track;
  track.reserve(obs.frames.size());
  for (const FrameObservation& f : obs.frames) {
    track.push_back(Wgs84FromNed(s.geodetic_origin, f.nav.p_in_nav));
  }
  return track;
}

Json TrackFeature(const scenes::Scenario& s, const Observations& obs, const RunProvenance& p) {
  Json line = Json::array();
  for (const Wgs84& w : Track(s, obs)) line.push_back(Position(w));
  Json props;
  props["role"] = "flight_track";
  props["truth"] = false;
  props["source"] = "measured navigation (GPS, baro) at each camera frame";
  props["frames"] = obs.frames.size();
  props["scenario"] = s.name;
  props["seed"] = p.seed;
  props["version"] = p.version;
  props["source_revision"] = p.source_revision;
  props["height_datum"] = "WGS84 ellipsoid";
  return Feature({{"type", "LineString"}, {"coordinates", line}}, props);
}

// `scored`: the target's truth is known (else no error is written).
Json EstimateProperties(const MethodResult& m, bool scored) {
  Json props;
  props["role"] = "target_estimate";
  props["truth"] = false;
  props["method"] = m.name;
  const Eigen::Vector3d& e = m.target_error_ned_m;
  if (scored) {
    props["error_ned_m"] = Json::array({e.x(), e.y(), e.z()});
    props["horizontal_error_m"] = std::hypot(e.x(), e.y());
  }
  if (UsableCovariance(m)) {
    const HorizontalEllipse el = EllipseFromCovariance(m.target_covariance_ned_m2);
    props["error_ellipse"] = {{"sigma", 1},
                              {"semi_major_m", el.semi_major_m},
                              {"semi_minor_m", el.semi_minor_m},
                              {"orientation_deg", el.orientation_deg}};
    props["covariance_ned_m2"] = Matrix(m.target_covariance_ned_m2);
    props["ce90_m"] = Ce90FromCovariance(m.target_covariance_ned_m2);
    props["le90_m"] = Le90FromCovariance(m.target_covariance_ned_m2);
  }
  return props;
}

std::string GeoJson(const scenes::Scenario& s, const Observations& obs, const RunResult& result,
                    const RunProvenance& p) {
  Json features = Json::array();
  // A LineString needs two positions (RFC 7946 3.1.4); a one-frame flight has no track.
  if (obs.frames.size() >= 2) features.push_back(TrackFeature(s, obs, p));
  // A moving target's truth at the shot frame, as the estimates are scored.
  const Eigen::Vector3d target_truth = s.target.PositionAt(obs.target_shot_time_s);
  const std::pair<const char*, const Eigen::Vector3d*> truths[] = {{"goi", &s.goi.p_in_nav},
                                                                   {"target", &target_truth}};
  for (const auto& [role, p_in_nav] : truths) {
    if (!obs.truth_known.points) break;  // a dataset without truth
    features.push_back(Feature(PointGeometry(Wgs84FromNed(s.geodetic_origin, *p_in_nav)),
                               {{"role", role}, {"truth", true}}));
  }
  for (const MethodResult& m : result.methods) {
    if (!m.ok) continue;
    features.push_back(Feature(PointGeometry(Wgs84FromNed(s.geodetic_origin, m.target_in_nav)),
                               EstimateProperties(m, obs.truth_known.points)));
  }
  Json fc;
  fc["type"] = "FeatureCollection";
  fc["features"] = features;
  return fc.dump(1, ' ', false, Json::error_handler_t::replace) + "\n";
}

// printf-style fixed notation; the C locale is never changed, so the
// decimal separator is always '.'.
std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string KmlCoordinates(const Wgs84& w) {
  return Fixed(w.longitude_deg, 10) + "," + Fixed(w.latitude_deg, 10) + "," + Fixed(w.height_m, 4);
}

using KmlData = std::vector<std::pair<std::string, std::string>>;

void KmlPlacemark(std::ostream& os, const std::string& id, const std::string& name,
                  const KmlData& data, const std::string& geometry) {
  os << "    <Placemark id=\"" << XmlEscape(id) << "\">\n"
     << "      <name>" << XmlEscape(name) << "</name>\n"
     << "      <ExtendedData>\n";
  for (const auto& [key, value] : data) {
    os << "        <Data name=\"" << XmlEscape(key) << "\"><value>" << XmlEscape(value)
       << "</value></Data>\n";
  }
  os << "      </ExtendedData>\n" << geometry << "    </Placemark>\n";
}

std::string KmlPoint(const Wgs84& w) {
  return "      <Point>\n        <altitudeMode>absolute</altitudeMode>\n        <coordinates>" +
         KmlCoordinates(w) + "</coordinates>\n      </Point>\n";
}

KmlData KmlEstimateData(const MethodResult& m, bool scored) {
  const Eigen::Vector3d& e = m.target_error_ned_m;
  KmlData d = {{"role", "target_estimate"}, {"truth", "false"}, {"method", m.name}};
  if (scored) {
    d.emplace_back("error_north_m", Fixed(e.x(), 4));
    d.emplace_back("error_east_m", Fixed(e.y(), 4));
    d.emplace_back("error_down_m", Fixed(e.z(), 4));
    d.emplace_back("horizontal_error_m", Fixed(std::hypot(e.x(), e.y()), 4));
  }
  if (UsableCovariance(m)) {
    const HorizontalEllipse el = EllipseFromCovariance(m.target_covariance_ned_m2);
    d.emplace_back("ellipse_semi_major_m", Fixed(el.semi_major_m, 4));
    d.emplace_back("ellipse_semi_minor_m", Fixed(el.semi_minor_m, 4));
    d.emplace_back("ellipse_orientation_deg", Fixed(el.orientation_deg, 4));
    d.emplace_back("ce90_m", Fixed(Ce90FromCovariance(m.target_covariance_ned_m2), 4));
    d.emplace_back("le90_m", Fixed(Le90FromCovariance(m.target_covariance_ned_m2), 4));
    std::string cov;
    for (int i = 0; i < 9; ++i) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%s%.9g", i ? " " : "",
                    m.target_covariance_ned_m2(i / 3, i % 3));
      cov += buf;
    }
    d.emplace_back("covariance_ned_m2", cov);
  }
  return d;
}

// The measured track as a LineString (which needs two positions).
void KmlTrack(std::ostream& os, const scenes::Scenario& s, const Observations& obs) {
  std::string line;
  for (const Wgs84& w : Track(s, obs)) line += (line.empty() ? "" : " ") + KmlCoordinates(w);
  KmlPlacemark(os, "flight_track", "flight track (measured navigation)",
               {{"role", "flight_track"}, {"truth", "false"}},
               "      <LineString>\n        <altitudeMode>absolute</altitudeMode>\n"
               "        <coordinates>" +
                   line + "</coordinates>\n      </LineString>\n");
}

std::string Kml(const scenes::Scenario& s, const Observations& obs, const RunResult& result,
                const RunProvenance& p) {
  std::ostringstream os;
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
     << "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n"
     << "  <Document>\n"
     << "    <name>" << XmlEscape("geoloc run: " + s.name) << "</name>\n"
     << "    <description>"
     << XmlEscape(std::string(kHeightNote) + " geoloc " + p.version + " (" + p.source_revision +
                  "), seed " + std::to_string(p.seed) + ".")
     << "</description>\n";
  if (obs.frames.size() >= 2) KmlTrack(os, s, obs);
  if (obs.truth_known.points) {  // a dataset may have no truth
    KmlPlacemark(os, "truth_goi", "GOI (truth)", {{"role", "goi"}, {"truth", "true"}},
                 KmlPoint(Wgs84FromNed(s.geodetic_origin, s.goi.p_in_nav)));
    KmlPlacemark(
        os, "truth_target", "target (truth)", {{"role", "target"}, {"truth", "true"}},
        KmlPoint(Wgs84FromNed(s.geodetic_origin, s.target.PositionAt(obs.target_shot_time_s))));
  }
  for (const MethodResult& m : result.methods) {
    if (!m.ok) continue;
    KmlPlacemark(os, "estimate_" + m.name, m.name + " estimate",
                 KmlEstimateData(m, obs.truth_known.points),
                 KmlPoint(Wgs84FromNed(s.geodetic_origin, m.target_in_nav)));
  }
  os << "  </Document>\n</kml>\n";
  return os.str();
}

// A CoT uid from free text: letters, digits, '.', '_' and '-' kept, the rest '_'.
std::string UidPart(const std::string& text) {
  std::string out = text;
  for (char& c : out) {
    const bool keep =
        std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
    if (!keep) c = '_';
  }
  return out;
}

std::string CursorOnTarget(const scenes::Scenario& s, const Observations& obs,
                           const RunResult& result, const RunProvenance& p) {
  const MethodResult* best = BestTargetEstimate(result);
  if (!best) return "";
  const Wgs84 w = Wgs84FromNed(s.geodetic_origin, best->target_in_nav);
  const bool cov = UsableCovariance(*best);
  const std::string unknown = Fixed(kCotUnknownError, 1);  // "9999999.0", as CoT writes it
  const std::string ce =
      cov ? Fixed(Ce90FromCovariance(best->target_covariance_ned_m2), 3) : unknown;
  const std::string le =
      cov ? Fixed(Le90FromCovariance(best->target_covariance_ned_m2), 3) : unknown;
  // The estimate exists once the flight's last frame is in: every method is
  // a batch over the flight's bearings.
  const double t = obs.frames.empty() ? 0.0 : obs.frames.back().time_s;
  const std::string time = SimulatedTimeIso8601(t);
  std::ostringstream os;
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"yes\"?>\n"
     << "<event version=\"2.0\" uid=\""
     << XmlEscape("geoloc." + UidPart(s.name) + ".seed" + std::to_string(p.seed) + ".target")
     << "\" type=\"a-u-G\" time=\"" << time << "\" start=\"" << time << "\" stale=\""
     << SimulatedTimeIso8601(t + kCotStaleS) << "\" how=\"m-g\">\n"
     << "  <point lat=\"" << Fixed(w.latitude_deg, 9) << "\" lon=\"" << Fixed(w.longitude_deg, 9)
     << "\" hae=\"" << Fixed(w.height_m, 3) << "\" ce=\"" << ce << "\" le=\"" << le << "\"/>\n"
     << "  <detail>\n"
     << "    <remarks>"
     << XmlEscape("geoloc " + p.version + " (" + p.source_revision + "): " + best->name +
                  " target estimate, scenario " + s.name + ", seed " + std::to_string(p.seed) +
                  "; simulated time from " + kSimulatedEpoch + "; ce/le: CE90/LE90 (m) from the " +
                  "method's covariance" + (cov ? "" : ", which it does not report (unknown)"))
     << "</remarks>\n"
     << "  </detail>\n"
     << "</event>\n";
  return os.str();
}

// Days since 1970-01-01 to (year, month, day), proleptic Gregorian
// (H. Hinnant's civil_from_days).
void CivilFromDays(long long z, long long* y, unsigned* m, unsigned* d) {
  z += 719468;
  const long long era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  *d = doy - (153 * mp + 2) / 5 + 1;
  *m = mp < 10 ? mp + 3 : mp - 9;
  *y = static_cast<long long>(yoe) + era * 400 + (*m <= 2);
}

}  // namespace

HorizontalEllipse EllipseFromCovariance(const Eigen::Matrix3d& c) {
  HorizontalEllipse e;
  const auto [major, minor] = HorizontalVariances(c);
  e.semi_major_m = std::sqrt(major);
  e.semi_minor_m = std::sqrt(minor);
  // The major axis of [[nn, ne], [ne, ee]] is at 0.5 atan2(2 ne, nn - ee)
  // from north towards east (x north, y east): clockwise seen from above.
  const double deg = 0.5 * std::atan2(c(0, 1) + c(1, 0), c(0, 0) - c(1, 1)) * 180.0 / kPi;
  e.orientation_deg = deg < 0.0 ? deg + 180.0 : deg;
  if (e.orientation_deg >= 180.0) e.orientation_deg -= 180.0;
  return e;
}

double Ce90FromCovariance(const Eigen::Matrix3d& c) {
  const auto [a2, b2] = HorizontalVariances(c);
  if (a2 <= 0.0) return 0.0;
  // The 1-D and the circular quantiles of the major axis bracket the root:
  // the minor axis only adds spread, and no more than a circle of sigma_a.
  const double sa = std::sqrt(a2);
  double lo = 0.999 * kZ90OneSided * sa, hi = 1.001 * std::sqrt(2.0 * std::log(10.0)) * sa;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (RadialCdf(mid, a2, b2) < 0.9 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double Le90FromCovariance(const Eigen::Matrix3d& c) {
  return kZ90OneSided * std::sqrt(std::max(0.0, c(2, 2)));
}

const MethodResult* BestTargetEstimate(const RunResult& result) {
  for (const char* name : {"joint_fused", "joint", "paper"}) {
    if (const MethodResult* m = result.Find(name); m && m->ok) return m;
  }
  return nullptr;
}

std::string SimulatedTimeIso8601(double seconds) {
  constexpr long long kMsPerDay = 86400000;
  constexpr long long kEpochDays = 10957;  // 2000-01-01 in days since 1970-01-01
  const long long ms = std::llround(seconds * 1000.0);
  long long days = ms / kMsPerDay, rem = ms % kMsPerDay;
  if (rem < 0) {
    rem += kMsPerDay;
    --days;
  }
  long long y = 0;
  unsigned mo = 0, d = 0;
  CivilFromDays(kEpochDays + days, &y, &mo, &d);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%04lld-%02u-%02uT%02lld:%02lld:%02lld.%03lldZ", y, mo, d,
                rem / 3600000, rem / 60000 % 60, rem / 1000 % 60, rem % 1000);
  return buf;
}

GeoExports FormatGeoExports(const scenes::Scenario& scenario, const Observations& observations,
                            const RunResult& result, const RunProvenance& provenance) {
  GeoExports out;
  out.geojson = GeoJson(scenario, observations, result, provenance);
  out.kml = Kml(scenario, observations, result, provenance);
  out.cot = CursorOnTarget(scenario, observations, result, provenance);
  return out;
}

void WriteGeoExports(const std::string& dir, const GeoExports& e) {
  namespace fs = std::filesystem;
  const std::pair<const char*, const std::string*> files[] = {
      {"estimate.geojson", &e.geojson}, {"estimate.kml", &e.kml}, {"target.cot.xml", &e.cot}};
  for (const auto& [name, content] : files) {
    if (content->empty()) continue;
    StagedFile((fs::path(dir) / name).string(), "--out").Commit(*content);
  }
}

}  // namespace geoloc::harness
