// Coordinate conversions against fixture values computed once with PROJ's own command-line tools
// (the commands are above each fixture), to 1 cm; the NAP/ellipsoid pitfall; CRS refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "corridor/geo/crs.h"
#include "corridor/geo/geo_frame.h"

namespace corridor::geo {
namespace {

constexpr double kMetresPerDegree = 111'320.0;  // enough to express a 1 cm tolerance in degrees

// Ground distance in metres between two (lat, lon) points a few centimetres apart.
double metres_between(const Vec2& a, const Vec2& b) {
  const double north = (a.x() - b.x()) * kMetresPerDegree;
  const double east = (a.y() - b.y()) * kMetresPerDegree * std::cos(a.x() * M_PI / 180.0);
  return std::hypot(north, east);
}

std::shared_ptr<const CrsConverter> converter(const std::string& name) {
  Result<CrsConverter> c = CrsConverter::create(name);
  EXPECT_TRUE(c) << (c ? "" : c.error().message);
  return std::make_shared<const CrsConverter>(std::move(c.value()));
}

TEST(Crs, RdNewNapToWgs84MatchesCs2cs) {
  const auto rd = converter("EPSG:7415");
  EXPECT_FALSE(rd->info().geographic);
  EXPECT_TRUE(rd->info().has_vertical);
  EXPECT_EQ(rd->info().vertical_datum, "NAP");
  // printf "90409 435440\n91454 436090\n85000 447000\n" | cs2cs -d 10 EPSG:28992 EPSG:4326
  struct Fixture {
    Vec2 xy;
    Vec2 lat_lon;
  };
  const Fixture fixtures[] = {
      {{90409, 435440}, {51.9037127366, 4.4486271296}},
      {{91454, 436090}, {51.9096747838, 4.4636901939}},
      {{85000, 447000}, {52.0069490988, 4.3676834248}},
  };
  for (const Fixture& f : fixtures) {
    const Result<Vec2> got = rd->to_lat_lon(f.xy);
    ASSERT_TRUE(got) << got.error().message;
    EXPECT_LT(metres_between(*got, f.lat_lon), 0.01) << f.xy.transpose();
  }
  // printf "51.9060 4.4550\n" | cs2cs -d 5 EPSG:4326 EPSG:28992
  const Result<Vec2> back = rd->from_lat_lon({51.9060, 4.4550});
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_NEAR(back->x(), 90850.81567, 0.01);
  EXPECT_NEAR(back->y(), 435688.81440, 0.01);
}

TEST(Crs, UtmZone32MatchesCs2cs) {
  const auto utm = converter("EPSG:32632");
  EXPECT_FALSE(utm->info().geographic);
  EXPECT_FALSE(utm->info().has_vertical);
  // printf "48.1372 11.5755\n48.1360 10.0695\n" | cs2cs -d 5 EPSG:4326 EPSG:32632
  const Result<Vec2> marienplatz = utm->from_lat_lon({48.1372, 11.5755});
  ASSERT_TRUE(marienplatz);
  EXPECT_NEAR(marienplatz->x(), 691603.77660, 0.01);
  EXPECT_NEAR(marienplatz->y(), 5334757.80364, 0.01);
  const Result<Vec2> extract = utm->from_lat_lon({48.1360, 10.0695});
  ASSERT_TRUE(extract);
  EXPECT_NEAR(extract->x(), 579569.48238, 0.01);
  EXPECT_NEAR(extract->y(), 5331969.33228, 0.01);
  // printf "691000 5334000\n" | cs2cs -d 10 EPSG:32632 EPSG:4326
  const Result<Vec2> ll = utm->to_lat_lon({691000, 5334000});
  ASSERT_TRUE(ll);
  EXPECT_LT(metres_between(*ll, {48.1305704162, 11.5670528741}), 0.01);
}

TEST(Crs, GeographicSourceIsLongitudeFirst) {
  const auto wgs84 = converter("EPSG:4326");
  EXPECT_TRUE(wgs84->info().geographic);
  // always_xy: the source side takes (lon, lat) although EPSG:4326 is officially lat first.
  const Result<Vec2> ll = wgs84->to_lat_lon({10.0695, 48.1360});
  ASSERT_TRUE(ll);
  EXPECT_NEAR(ll->x(), 48.1360, 1e-12);
  EXPECT_NEAR(ll->y(), 10.0695, 1e-12);
}

// The shared README's pitfall. PROJ 9.1 (Debian 12) lacks nl_nsgi_nlgeo2018.tif, and then
//   printf "90409 435440 10\n" | cs2cs -d 4 EPSG:7415 EPSG:4979
// prints "51.9047 4.4489 10.0000": the NAP height 10 m comes out as an ellipsoidal height of
// 10 m, about 43 m wrong. The converter must refuse instead; if the grid is ever installed, the
// answer must then really be about 43 m higher.
TEST(Crs, NapToEllipsoidalHeightIsNeverSilent) {
  const auto rd = converter("EPSG:7415");
  const Result<double> h = rd->ellipsoidal_height({90409, 435440, 10.0});
  if (h) {
    EXPECT_NEAR(*h - 10.0, 43.3, 1.5);
  } else {
    EXPECT_NE(h.error().message.find("NAP"), std::string::npos) << h.error().message;
    EXPECT_NE(h.error().message.find("heights stay in NAP"), std::string::npos);
  }
}

// EGM96 has its grid in proj-data (egm96_15.gtx), so there the conversion is real:
//   printf "51.9037 4.4486 10\n" | cs2cs -d 4 EPSG:4326+5773 EPSG:4979   ->  53.5997
TEST(Crs, Egm96ToEllipsoidalHeightUsesTheGeoidGrid) {
  const auto egm = converter("EPSG:4326+5773");
  EXPECT_EQ(egm->info().vertical_datum, "EGM96");
  const Result<double> h = egm->ellipsoidal_height({4.4486, 51.9037, 10.0});
  ASSERT_TRUE(h) << h.error().message;
  EXPECT_NEAR(*h, 53.5997, 0.01);
}

TEST(Crs, RefusesWhatIsNotAUsableMapCrs) {
  const Result<CrsConverter> unknown = CrsConverter::create("EPSG:999999");
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.error().message.find("unknown CRS 'EPSG:999999'"), std::string::npos)
      << unknown.error().message;
  EXPECT_NE(unknown.error().message.find("EPSG:7415"), std::string::npos);  // what would do
  const Result<CrsConverter> garbage = CrsConverter::create("RD New please");
  ASSERT_FALSE(garbage);
  EXPECT_NE(garbage.error().message.find("unknown CRS"), std::string::npos);
  const Result<CrsConverter> vertical = CrsConverter::create("EPSG:5709");  // NAP height only
  ASSERT_FALSE(vertical);
  EXPECT_NE(vertical.error().message.find("not a projected or geographic"), std::string::npos)
      << vertical.error().message;
  const Result<CrsConverter> feet = CrsConverter::create("EPSG:2227");  // California, US feet
  ASSERT_FALSE(feet);
  EXPECT_NE(feet.error().message.find("metre"), std::string::npos) << feet.error().message;
  ASSERT_FALSE(CrsConverter::create(""));
}

TEST(GeoFrame, ProjectedFrameIsTheCrsAxesTranslated) {
  const Vec3 origin(90409, 435440, -1.5);
  Result<GeoFrame> frame = GeoFrame::create(converter("EPSG:7415"), origin, "NAP");
  ASSERT_TRUE(frame) << frame.error().message;
  const Georeference& g = frame->georeference();
  EXPECT_EQ(g.local_frame, LocalFrame::kCrs);
  EXPECT_EQ(g.crs, "EPSG:7415");
  EXPECT_EQ(g.height_datum, "NAP");
  // printf "90409 435440 -1.5\n" | cs2cs -d 10 EPSG:7415 EPSG:4326
  EXPECT_LT(metres_between(g.origin_lat_lon_h.head<2>(), {51.9037127364, 4.4486271296}), 0.01);
  EXPECT_EQ(g.origin_lat_lon_h.z(), -1.5);  // the datum's height, not an ellipsoidal one
  const Vec3 p(91454, 436090, 20.25);
  const Result<Vec3> local = frame->crs_to_local(p);
  ASSERT_TRUE(local);
  EXPECT_EQ(*local, Vec3(1045, 650, 21.75));  // exactly: CRS = origin_crs + position
  EXPECT_EQ(frame->local_to_crs(*local).value(), p);
  const Result<Vec2> ll = frame->local_to_lat_lon(*local);
  ASSERT_TRUE(ll);
  EXPECT_LT(metres_between(*ll, {51.9096747838, 4.4636901939}), 0.01);
  const Result<Vec3> from_ll = frame->lat_lon_to_local({51.9060, 4.4550}, 3.0);
  ASSERT_TRUE(from_ll);
  EXPECT_NEAR(from_ll->x(), 90850.81567 - 90409, 0.01);
  EXPECT_NEAR(from_ll->y(), 435688.81440 - 435440, 0.01);
  EXPECT_EQ(from_ll->z(), 4.5);
}

// East-north-up checked against PROJ's own topocentric conversion, independent of GeographicLib:
//   printf "10.0700 48.1370 530\n10.0695 48.1360 519\n" | cct -d 6 +proj=pipeline
//     +step +proj=cart +ellps=WGS84 +step +proj=topocentric +ellps=WGS84
//     +lon_0=10.0680 +lat_0=48.1350 +h_0=519
TEST(GeoFrame, GeographicFrameIsEastNorthUp) {
  Result<GeoFrame> frame = GeoFrame::create(converter("EPSG:4326"), {10.0680, 48.1350, 519}, "MSL");
  ASSERT_TRUE(frame) << frame.error().message;
  EXPECT_EQ(frame->local_frame(), LocalFrame::kEnu);
  EXPECT_EQ(frame->georeference().origin_lat_lon_h, Vec3(48.1350, 10.0680, 519));
  const Result<Vec3> a = frame->crs_to_local({10.0700, 48.1370, 530});
  ASSERT_TRUE(a);
  EXPECT_LT((*a - Vec3(148.867468, 222.406370, 10.994384)).norm(), 0.01);
  const Result<Vec3> b = frame->lat_lon_to_local({48.1360, 10.0695}, 519);
  ASSERT_TRUE(b);
  EXPECT_LT((*b - Vec3(111.652577, 111.203104, -0.001946)).norm(), 0.01);
  const Result<Vec2> back = frame->local_to_lat_lon(*a);
  ASSERT_TRUE(back);
  EXPECT_LT(metres_between(*back, {48.1370, 10.0700}), 0.001);
  const Result<Vec3> crs = frame->local_to_crs(*a);
  ASSERT_TRUE(crs);
  EXPECT_NEAR(crs->z(), 530, 1e-6);
}

TEST(GeoFrame, RefusesPointsOutsideWgs84) {
  Result<GeoFrame> frame = GeoFrame::create(converter("EPSG:4326"), {10.0680, 48.1350, 0}, "MSL");
  ASSERT_TRUE(frame);
  EXPECT_FALSE(frame->lat_lon_to_local({91.0, 10.0}, 0.0));
  EXPECT_FALSE(frame->lat_lon_to_local({48.0, NAN}, 0.0));
}

}  // namespace
}  // namespace corridor::geo
