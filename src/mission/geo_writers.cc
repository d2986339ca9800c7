// GeoJSON (RFC 7946), KML (OGC KML 2.2) and CSV: the files a person or a GIS reads.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "corridor/core/mode_descriptor.h"
#include "corridor/core/text.h"
#include "corridor/mission/exports.h"

namespace corridor::mission {
namespace {

using Json = nlohmann::ordered_json;

constexpr double kPi = 3.14159265358979323846;
// Vertices of a footprint ellipse; 24 keep the polygon within 0.9 % of the ellipse.
constexpr int kEllipseVertices = 24;

// 1e-7 degrees is 1.1 cm on the ground; heights to the centimetre.
double round_degrees(double v) { return std::round(v * 1e7) / 1e7; }
double round_metres(double v) { return std::round(v * 100.0) / 100.0; }

// A stretch: the edges first_edge..last_edge (edge i ends at node i) of one mode pair.
struct Stretch {
  std::size_t first_node = 0;  // the node the stretch starts from
  std::size_t last_node = 0;
  NavigationMode navigation = NavigationMode::kIns;
  GuidanceMode guidance = GuidanceMode::kWaypoint;
};

std::vector<Stretch> stretches(const PlanPath& path) {
  std::vector<Stretch> out;
  for (std::size_t i = 1; i < path.nodes.size(); ++i) {
    const PlanNode& n = path.nodes[i];
    const NavigationMode nav = n.navigation.value_or(NavigationMode::kIns);
    const GuidanceMode guid = n.guidance.value_or(GuidanceMode::kWaypoint);
    if (out.empty() || out.back().navigation != nav || out.back().guidance != guid) {
      out.push_back({i - 1, i, nav, guid});
    } else {
      out.back().last_node = i;
    }
  }
  return out;
}

Vec3 position_semi_axes(const PlanNode& node) {
  return two_sigma_semi_axes(node.E.topLeftCorner<3, 3>());
}

std::string style_id(NavigationMode nav, GuidanceMode guid) {
  return std::string(to_string(nav)) + "_" + std::string(to_string(guid));
}

// The 2-sigma horizontal ellipse of E around a node, in the local frame.
std::vector<Vec2> footprint_ellipse(const PlanNode& node) {
  const Mat2 E_xy = node.E.topLeftCorner<2, 2>();
  const Eigen::SelfAdjointEigenSolver<Mat2> solver(E_xy);
  const Mat2 axes =
      solver.eigenvectors() * Vec2(2.0 * std::sqrt(std::max(solver.eigenvalues()[0], 0.0)),
                                   2.0 * std::sqrt(std::max(solver.eigenvalues()[1], 0.0)))
                                  .asDiagonal();
  std::vector<Vec2> points;
  for (int k = 0; k < kEllipseVertices; ++k) {
    const double a = 2.0 * kPi * k / kEllipseVertices;
    points.push_back(node.position.head<2>() + axes * Vec2(std::cos(a), std::sin(a)));
  }
  return points;
}

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Convex hull (Andrew's monotone chain), counter-clockwise, without repeating the first point.
std::vector<Vec2> convex_hull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Vec2> hull(2 * p.size());
  std::size_t k = 0;
  for (const Vec2& q : p) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], q) <= 0) --k;
    hull[k++] = q;
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  return hull;
}

Json datum_properties(const GeoFrame& frame, Json properties) {
  properties["height_reference"] = "WGS84 ellipsoid";
  properties["plan_height_datum"] = frame.height_datum_name();
  if (frame.height_datum() == HeightDatum::kNap) {
    properties["ellipsoidal_height_from"] =
        "NAP + EGM96 geoid height (NAP taken as EGM96 mean sea level; they differ by decimetres)";
  }
  return properties;
}

// KML colours are aabbggrr: one per navigation mode, from its descriptor.
std::string_view kml_colour(NavigationMode mode) { return descriptor(mode).kml_colour; }

}  // namespace

Result<std::string> geojson_text(const Plan& plan, const GeoFrame& frame, const Mission& mission) {
  const auto& nodes = plan.smoothed.nodes;
  for (std::size_t i = 0; i < mission.nodes.size(); ++i) {
    if (!mission.nodes[i].ellipsoid_m) {
      return make_error(ErrorCode::kInvalidInput,
                        "geojson needs heights above the WGS84 ellipsoid: " +
                            frame.ellipsoidal_height_m(mission.nodes[i].point).error().message);
    }
  }
  const auto position = [&](std::size_t i) {
    const PlacedNode& p = mission.nodes[i];
    return Json::array({round_degrees(p.point.lon_deg), round_degrees(p.point.lat_deg),
                        round_metres(*p.ellipsoid_m)});
  };
  Json features = Json::array();
  for (const Stretch& s : stretches(plan.smoothed)) {
    Json coordinates = Json::array();
    double length = 0.0;
    Vec3 semi_axes = Vec3::Zero();
    for (std::size_t i = s.first_node; i <= s.last_node; ++i) {
      coordinates.push_back(position(i));
      if (i > s.first_node) length += (nodes[i].position - nodes[i - 1].position).norm();
      semi_axes = semi_axes.cwiseMax(position_semi_axes(nodes[i]));
    }
    Json properties;
    properties["kind"] = "stretch";
    properties["navigation"] = to_string(s.navigation);
    properties["guidance"] = to_string(s.guidance);
    properties["start_time_s"] = round_metres(nodes[s.first_node].t_s);
    properties["end_time_s"] = round_metres(nodes[s.last_node].t_s);
    properties["length_m"] = round_metres(length);
    properties["max_two_sigma_semi_axes_m"] = Json::array(
        {round_metres(semi_axes.x()), round_metres(semi_axes.y()), round_metres(semi_axes.z())});
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "LineString"}, {"coordinates", coordinates}}},
                        {"properties", datum_properties(frame, properties)}});
  }
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    std::vector<Vec2> points = footprint_ellipse(nodes[i - 1]);
    const auto more = footprint_ellipse(nodes[i]);
    points.insert(points.end(), more.begin(), more.end());
    const std::vector<Vec2> hull = convex_hull(points);
    Json ring = Json::array();
    std::vector<Vec2> lon_lat;
    for (const Vec2& q : hull) {
      const GeoPoint g = frame.to_geodetic(Vec3(q.x(), q.y(), nodes[i].position.z()));
      lon_lat.emplace_back(round_degrees(g.lon_deg), round_degrees(g.lat_deg));
    }
    // Rounding may merge neighbours; RFC 7946's right-hand rule is checked in lon/lat, where
    // the ring is read (a projected CRS keeps orientation, but the check costs nothing).
    lon_lat.erase(std::unique(lon_lat.begin(), lon_lat.end()), lon_lat.end());
    while (lon_lat.size() > 1 && lon_lat.front() == lon_lat.back()) lon_lat.pop_back();
    if (lon_lat.size() < 3) continue;  // a footprint below a centimetre
    double area = 0.0;
    for (std::size_t k = 0; k < lon_lat.size(); ++k) {
      const Vec2& a = lon_lat[k];
      const Vec2& b = lon_lat[(k + 1) % lon_lat.size()];
      area += a.x() * b.y() - b.x() * a.y();
    }
    if (area < 0) std::reverse(lon_lat.begin(), lon_lat.end());
    for (const Vec2& q : lon_lat) ring.push_back(Json::array({q.x(), q.y()}));
    ring.push_back(ring.front());
    Json properties;
    properties["kind"] = "corridor_footprint";
    properties["edge"] = i;
    properties["navigation"] = to_string(nodes[i].navigation.value_or(NavigationMode::kIns));
    properties["guidance"] = to_string(nodes[i].guidance.value_or(GuidanceMode::kWaypoint));
    properties["what"] =
        "horizontal 2-sigma ellipses of the flown-path error E at the edge's ends, and their hull";
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "Polygon"}, {"coordinates", Json::array({ring})}}},
                        {"properties", properties}});
  }
  const auto endpoint = [&](const char* kind, std::size_t i) {
    Json properties;
    properties["kind"] = kind;
    properties["t_s"] = round_metres(nodes[i].t_s);
    properties["scenario"] = plan.scenario;
    return Json{{"type", "Feature"},
                {"geometry", {{"type", "Point"}, {"coordinates", position(i)}}},
                {"properties", datum_properties(frame, properties)}};
  };
  features.push_back(endpoint("start", 0));
  features.push_back(endpoint("goal", nodes.size() - 1));
  Json j;
  j["type"] = "FeatureCollection";
  j["features"] = std::move(features);
  return j.dump(1) + "\n";
}

Result<std::string> kml_text(const Plan& plan, const GeoFrame& frame, const Mission& mission) {
  for (const PlacedNode& p : mission.nodes) {
    if (!p.msl_m) {
      return make_error(ErrorCode::kInvalidInput,
                        "kml needs heights above mean sea level: " +
                            frame.mean_sea_level_height_m(p.point).error().message);
    }
  }
  const auto& nodes = plan.smoothed.nodes;
  std::string text =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n";
  text += "<name>" + xml_escape("corridor plan: " + plan.scenario + " " + plan.modes) + "</name>\n";
  text += "<description>" +
          xml_escape(std::string("Altitudes absolute: above mean sea level (") +
                     frame.mean_sea_level_datum() + "). Colour: navigation mode (ins red, gps " +
                     "green, optical_flow blue, landmark orange); wide lines: wall following.") +
          "</description>\n";
  // A style per mode pair: the paper's modes always, an extension when the plan flies it.
  const auto flown = [&](NavigationMode mode) {
    return std::any_of(nodes.begin(), nodes.end(),
                       [&](const PlanNode& n) { return n.navigation == mode; });
  };
  for (int nav = 0; nav < kNavigationModeCount; ++nav) {
    if (nav >= kPaperNavigationModeCount && !flown(NavigationMode(nav))) continue;
    for (int guid = 0; guid < kGuidanceModeCount; ++guid) {
      const bool wall = GuidanceMode(guid) == GuidanceMode::kWallFollowing;
      text += "<Style id=\"" + style_id(NavigationMode(nav), GuidanceMode(guid)) +
              "\"><LineStyle><color>" + std::string(kml_colour(NavigationMode(nav))) +
              "</color><width>" + (wall ? "7" : "3") + "</width></LineStyle></Style>\n";
    }
  }
  char buffer[96];
  const auto coordinate = [&](std::size_t i) {
    const PlacedNode& p = mission.nodes[i];
    std::snprintf(buffer, sizeof buffer, "%.7f,%.7f,%.2f", p.point.lon_deg, p.point.lat_deg,
                  *p.msl_m);
    return std::string(buffer);
  };
  for (const Stretch& s : stretches(plan.smoothed)) {
    const std::string name =
        std::string(to_string(s.navigation)) + " / " + std::string(to_string(s.guidance));
    std::snprintf(buffer, sizeof buffer, "t %.1f s to %.1f s", nodes[s.first_node].t_s,
                  nodes[s.last_node].t_s);
    text += "<Placemark><name>" + xml_escape(name) + "</name><description>" + buffer +
            "</description><styleUrl>#" + style_id(s.navigation, s.guidance) +
            "</styleUrl>\n<LineString><altitudeMode>absolute</altitudeMode><coordinates>";
    for (std::size_t i = s.first_node; i <= s.last_node; ++i) {
      text += (i > s.first_node ? " " : "") + coordinate(i);
    }
    text += "</coordinates></LineString></Placemark>\n";
  }
  const auto point = [&](const char* name, std::size_t i) {
    text += std::string("<Placemark><name>") + name +
            "</name><Point><altitudeMode>absolute</altitudeMode><coordinates>" + coordinate(i) +
            "</coordinates></Point></Placemark>\n";
  };
  point("start", 0);
  point("goal", nodes.size() - 1);
  text += "</Document>\n</kml>\n";
  return text;
}

std::string csv_text(const Plan& plan, const GeoFrame& frame, const Mission& mission) {
  std::string text =
      "node,t_s,lat_deg,lon_deg,height_wgs84_ellipsoid_m,height_msl_m,msl_datum,"
      "height_above_home_m,x_m,y_m,z_m,navigation,guidance,e_2sigma_major_m,e_2sigma_middle_m,"
      "e_2sigma_minor_m,p_2sigma_major_m\n";
  const auto& nodes = plan.smoothed.nodes;
  char buffer[512];
  const auto optional = [](const std::optional<double>& v) {
    if (!v) return std::string();
    char b[32];
    std::snprintf(b, sizeof b, "%.3f", *v);
    return std::string(b);
  };
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const PlanNode& n = nodes[i];
    const PlacedNode& p = mission.nodes[i];
    const Vec3 e = position_semi_axes(n);
    const Vec3 pp = two_sigma_semi_axes(n.P.topLeftCorner<3, 3>());
    std::snprintf(buffer, sizeof buffer,
                  "%zu,%.3f,%.9f,%.9f,%s,%s,%s,%.3f,%.3f,%.3f,%.3f,%s,%s,%.3f,%.3f,%.3f,%.3f\n", i,
                  n.t_s, p.point.lat_deg, p.point.lon_deg, optional(p.ellipsoid_m).c_str(),
                  optional(p.msl_m).c_str(), frame.mean_sea_level_datum(), p.above_home_m,
                  n.position.x(), n.position.y(), n.position.z(),
                  n.navigation ? std::string(to_string(*n.navigation)).c_str() : "",
                  n.guidance ? std::string(to_string(*n.guidance)).c_str() : "", e.x(), e.y(),
                  e.z(), pp.x());
    text += buffer;
  }
  return text;
}

}  // namespace corridor::mission
