#include "corridor/report/figures.h"

#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "support/scenarios.h"

namespace corridor {
namespace {

// ---------------------------------------------------------------------------------------------
// Reading the PNG back, independently of the writer's drawing code.

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint32_t> argb;

  Rgb at(int x, int y) const {
    const std::uint32_t p = argb[std::size_t(y) * std::size_t(width) + std::size_t(x)];
    return {std::uint8_t((p >> 16) & 0xFF), std::uint8_t((p >> 8) & 0xFF), std::uint8_t(p & 0xFF)};
  }
  Rgb at(const Vec2& pixel) const {
    return at(int(std::floor(pixel.x())), int(std::floor(pixel.y())));
  }
};

Image read_png(const std::string& path) {
  Image image;
  cairo_surface_t* surface = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(surface) == CAIRO_STATUS_SUCCESS) {
    image.width = cairo_image_surface_get_width(surface);
    image.height = cairo_image_surface_get_height(surface);
    const int stride = cairo_image_surface_get_stride(surface);
    const unsigned char* data = cairo_image_surface_get_data(surface);
    image.argb.resize(std::size_t(image.width) * std::size_t(image.height));
    for (int y = 0; y < image.height; ++y) {
      const auto* row = reinterpret_cast<const std::uint32_t*>(data + std::ptrdiff_t(y) * stride);
      for (int x = 0; x < image.width; ++x) {
        image.argb[std::size_t(y) * std::size_t(image.width) + std::size_t(x)] = row[x];
      }
    }
  }
  cairo_surface_destroy(surface);
  return image;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// ctest runs each test in its own process, several at once: a folder per process keeps one
// test from reading a file another is writing.
std::string output_path(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(CORRIDOR_BINARY_DIR) / "report_test_out" / std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

int channel_distance(const Rgb& a, const Rgb& b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

// Source-over of `c` at `alpha` on white, as any compositor computes it.
Rgb over_white(const Rgb& c, double alpha) {
  const auto ch = [alpha](int v) {
    return std::uint8_t(std::lround(255.0 * (1 - alpha) + v * alpha));
  };
  return {ch(c.r), ch(c.g), ch(c.b)};
}

::testing::AssertionResult colour_is(const Rgb& actual, const Rgb& expected, int tolerance = 0) {
  if (channel_distance(actual, expected) <= tolerance) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "pixel (" << int(actual.r) << ", " << int(actual.g) << ", " << int(actual.b)
         << ") is not (" << int(expected.r) << ", " << int(expected.g) << ", " << int(expected.b)
         << ") within " << tolerance;
}

// ---------------------------------------------------------------------------------------------
// A small world with answers known by construction.
//
// Lattice 41 x 61 x 8 at (2, 2, 3) m from (-40, -20, 0): x in [-40, 40], y in [-20, 100],
// z in [0, 21]. Building A (tall, top node z = 18, k = 6) west of the route, building B (low, top
// z = 6, k = 2) east of it, building C (top z = 12, k = 4) straddling the plane x = 0 beyond the
// goal. Start (0, 0, 9) and goal (0, 80, 9): the side view is the plane x = 0, abscissa y.

constexpr double kSigma = 2.0;  // m, position standard deviation of the synthetic plans

Scenario small_world() {
  Scenario s = testing::empty_scenario({41, 61, 8}, Vec3(2, 2, 3));
  s.name = "small-world";
  s.lattice.origin = Vec3(-40, -20, 0);
  s.boxes.push_back({Vec3(-36, 30, 0), Vec3(-24, 50, 18), Label::kBuilding});  // A
  s.boxes.push_back({Vec3(24, 60, 0), Vec3(36, 80, 6), Label::kBuilding});     // B
  s.boxes.push_back({Vec3(-4, 88, 0), Vec3(4, 96, 12), Label::kBuilding});     // C
  s.landmarks.push_back(Vec3(0, 40, 0));
  s.start = Vec3(0, 0, 9);
  s.goal = Vec3(0, 80, 9);
  return s;
}

const PlanningSession& small_session() {
  static const PlanningSession session(small_world());
  return session;
}

const PlanningSession& canyon_session() {
  static const PlanningSession session(testing::canyon_scenario());
  return session;
}

PlanNode node_at(const Vec3& p, std::optional<NavigationMode> nav, std::optional<GuidanceMode> guid,
                 double t_s) {
  PlanNode n;
  n.position = p;
  n.t_s = t_s;
  n.navigation = nav;
  n.guidance = guid;
  n.E.topLeftCorner<3, 3>() = kSigma * kSigma * Mat3::Identity();
  n.P = n.E;
  return n;
}

// Smoothed: start -> (0, 40) on GPS with waypoint tracking -> goal on optical flow with wall
// following. Raw: a zigzag west of the smoothed path (x = -4 at y = 20 and 60) with the same
// modes, so that it never covers the pixels the tests look at east of x = 0.
Plan synthetic_plan() {
  Plan plan;
  plan.scenario = "small-world";
  plan.modes = "TEST4";
  plan.execution_model = ExecutionModelKind::kJoint;
  plan.status = PlanStatus::kFound;
  const auto gps = NavigationMode::kGps;
  const auto of = NavigationMode::kOpticalFlow;
  const auto wp = GuidanceMode::kWaypoint;
  const auto wf = GuidanceMode::kWallFollowing;
  plan.smoothed.nodes = {node_at({0, 0, 9}, std::nullopt, std::nullopt, 0),
                         node_at({0, 40, 9}, gps, wp, 11.4), node_at({0, 80, 9}, of, wf, 22.9)};
  plan.smoothed.cost_m3 = 123456.0;
  plan.smoothed.length_m = 80.0;
  plan.raw.nodes = {node_at({0, 0, 9}, std::nullopt, std::nullopt, 0),
                    node_at({-4, 20, 9}, gps, wp, 5.8), node_at({0, 40, 9}, gps, wp, 11.6),
                    node_at({-4, 60, 9}, of, wf, 17.4), node_at({0, 80, 9}, of, wf, 23.2)};
  plan.raw.cost_m3 = 130000.0;
  plan.raw.length_m = 81.6;
  return plan;
}

// The augmented shape by docs/model.md section 6, written out for E_X = sigma^2 I and S = diag(s^2).
double augmented_semi_axis(double sigma, const Vec3& s, int axis) {
  const double trace_4e = 3.0 * 4.0 * sigma * sigma;
  const double trace_s = s.squaredNorm();
  const double p = std::sqrt(trace_4e / trace_s);
  return std::sqrt((1.0 + 1.0 / p) * 4.0 * sigma * sigma + (1.0 + p) * s[axis] * s[axis]);
}

// Top node index k of the non-ground obstacles of column (i, j), -1 if none; by brute force.
int column_top(const OccupancyMap& map, int i, int j) {
  int top = -1;
  for (int k = 0; k < map.geometry().size.k; ++k) {
    const Label l = map.label(NodeIndex{i, j, k});
    if (l == Label::kBuilding || l == Label::kOther) top = k;
  }
  return top;
}

// ---------------------------------------------------------------------------------------------

TEST(PlanFigure, LayoutCoversTheLatticeCellsWithEqualScalesInTheTopView) {
  const PlanFigureLayout layout = plan_figure_layout(small_session(), 3);
  EXPECT_EQ(layout.width_px, 3 * 700);
  ASSERT_EQ(layout.panels.size(), 3u);
  const ViewBox& top = layout.panels[1].top;
  EXPECT_DOUBLE_EQ(top.h_min_m, -41.0);
  EXPECT_DOUBLE_EQ(top.h_max_m, 41.0);
  EXPECT_DOUBLE_EQ(top.v_min_m, -21.0);
  EXPECT_DOUBLE_EQ(top.v_max_m, 101.0);
  EXPECT_NEAR(top.h_scale(), top.v_scale(), 1e-9);
  EXPECT_GE(top.left_px, 700.0);
  EXPECT_LE(top.left_px + top.width_px, 1400.0);
  // Side view: the plane x = 0 seen from -x, abscissa y, z from the lattice's cells.
  EXPECT_EQ(layout.side_axis.label, "y (m)");
  EXPECT_DOUBLE_EQ(layout.side_axis.abscissa(Vec3(7, 33, 2)), 33.0);
  const ViewBox& side = layout.panels[1].side;
  EXPECT_DOUBLE_EQ(side.h_min_m, -21.0);
  EXPECT_DOUBLE_EQ(side.h_max_m, 101.0);
  EXPECT_DOUBLE_EQ(side.v_min_m, -1.5);
  EXPECT_DOUBLE_EQ(side.v_max_m, 22.5);
  EXPECT_NEAR(side.v_scale(), layout.vertical_exaggeration * side.h_scale(), 1e-9);
  EXPECT_GT(side.top_px, top.top_px + top.height_px);
  EXPECT_LE(side.top_px + side.height_px, layout.height_px);
  EXPECT_EQ(layout.flight_layer, 3);  // z = 9
}

TEST(PlanFigure, SideAxisFollowsAnObliqueStartGoalDirection) {
  Scenario s = testing::empty_scenario({20, 20, 4}, Vec3(2, 2, 3));
  s.start = Vec3(2, 2, 3);
  s.goal = Vec3(26, 34, 3);  // direction (0.6, 0.8)
  const PlanningSession session(std::move(s));
  const PlanFigureLayout layout = plan_figure_layout(session, 1);
  EXPECT_NEAR(layout.side_axis.direction.x(), 0.6, 1e-12);
  EXPECT_NEAR(layout.side_axis.direction.y(), 0.8, 1e-12);
  EXPECT_NEAR(layout.side_axis.abscissa(Vec3(26, 34, 0)), 40.0, 1e-12);  // |goal - start|
  EXPECT_NEAR(layout.side_axis.abscissa(Vec3(2, 2, 9)), 0.0, 1e-12);
}

class RenderedPlanFigure : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    plan_ = new Plan(synthetic_plan());
    const PlanPanel panels[] = {{"TEST4: all modes", plan_}};
    path_ = new std::string(output_path("synthetic_plan.png"));
    const auto t0 = std::chrono::steady_clock::now();
    const Status status = render_plan_figure(small_session(), panels, *path_);
    render_ms_ =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ok_ = status.ok();
    if (!ok_) message_ = new std::string(status.error().message);
    image_ = new Image(read_png(*path_));
    layout_ = new PlanFigureLayout(plan_figure_layout(small_session(), 1));
  }
  static void TearDownTestSuite() {
    delete plan_;
    delete path_;
    delete image_;
    delete layout_;
    delete message_;
  }
  void SetUp() override {
    ASSERT_TRUE(ok_) << (message_ ? *message_ : "");
    ASSERT_EQ(image_->width, layout_->width_px);
  }
  static Rgb top_pixel(double x, double y) {
    return image_->at(layout_->panels[0].top.to_pixel(x, y));
  }
  static Rgb side_pixel(double s, double z) {
    return image_->at(layout_->panels[0].side.to_pixel(s, z));
  }

  static inline Plan* plan_ = nullptr;
  static inline std::string* path_ = nullptr;
  static inline std::string* message_ = nullptr;
  static inline Image* image_ = nullptr;
  static inline PlanFigureLayout* layout_ = nullptr;
  static inline bool ok_ = false;
  static inline double render_ms_ = 0.0;
};

TEST_F(RenderedPlanFigure, HasTheLayoutSizeAndRendersQuickly) {
  EXPECT_EQ(image_->width, 700);
  EXPECT_EQ(image_->height, layout_->height_px);
  EXPECT_LT(render_ms_, 5000.0);
  std::printf("[ timing ] synthetic plan figure rendered in %.1f ms\n", render_ms_);
}

TEST_F(RenderedPlanFigure, ObstaclesAreGreyAndDarkerForTallerBuildings) {
  const Rgb a = top_pixel(-30, 40);  // A, top k = 6 of 0..7
  const Rgb b = top_pixel(30, 70);   // B, top k = 2
  EXPECT_TRUE(colour_is(a, obstacle_top_colour(6.0 / 7.0)));
  EXPECT_TRUE(colour_is(b, obstacle_top_colour(2.0 / 7.0)));
  EXPECT_EQ(a.r, a.g);
  EXPECT_EQ(a.g, a.b);
  EXPECT_LT(int(a.r) + 40, int(b.r));  // visibly darker
}

TEST_F(RenderedPlanFigure, PathSegmentsHaveTheirNavigationColourAndGuidanceStyle) {
  const Rgb gps = navigation_colour(NavigationMode::kGps);
  const Rgb of = navigation_colour(NavigationMode::kOpticalFlow);
  EXPECT_TRUE(colour_is(top_pixel(0, 20), gps));
  EXPECT_TRUE(colour_is(side_pixel(20, 9), gps));
  // Solid: every sample along the middle of the waypoint edge; dashed: some samples fall in gaps.
  int solid_hits = 0;
  int dashed_hits = 0;
  int dashed_gaps = 0;
  constexpr int kSamples = 60;
  for (int n = 0; n < kSamples; ++n) {
    const double t = 0.2 + 0.6 * n / (kSamples - 1);
    solid_hits += colour_is(top_pixel(0, 40 * t), gps) ? 1 : 0;
    const Rgb dashed = top_pixel(0, 40 + 40 * t);
    if (colour_is(dashed, of)) {
      ++dashed_hits;
    } else if (channel_distance(dashed, of) > 60) {
      ++dashed_gaps;
    }
  }
  EXPECT_EQ(solid_hits, kSamples);
  EXPECT_GT(dashed_hits, kSamples / 4);
  EXPECT_GT(dashed_gaps, kSamples / 8);
}

TEST_F(RenderedPlanFigure, CorridorsHaveTheWidthsOfTheTwoSigmaAndAugmentedEllipses) {
  const ViewBox& top = layout_->panels[0].top;
  const double px = 1.0 / top.h_scale();  // one pixel in metres
  const double two_sigma = 2.0 * kSigma;  // 4 m
  const double augmented =
      augmented_semi_axis(kSigma, small_session().scenario().vehicle.safety_distance, 0);
  ASSERT_GT(augmented, two_sigma + 6.0);
  const Rgb tinted = over_white(palette::kCorridorFill, palette::kCorridorAlpha);
  // Inside the 2-sigma band: tinted; between the bands: background; just outside the augmented
  // band: background again; the outline lies at the augmented semi-axis.
  EXPECT_TRUE(colour_is(top_pixel(two_sigma - 3 * px, 20), tinted, 3));
  EXPECT_TRUE(colour_is(top_pixel(two_sigma + 3 * px, 20), palette::kBackground));
  EXPECT_TRUE(colour_is(top_pixel(0.5 * (two_sigma + augmented), 20), palette::kBackground));
  EXPECT_TRUE(colour_is(top_pixel(augmented + 4 * px, 20), palette::kBackground));
  double outline_x = -1.0;
  for (double x = two_sigma + 3 * px; x < augmented + 4 * px; x += 0.25 * px) {
    if (channel_distance(top_pixel(x, 20), palette::kAugmentedOutline) < 60) {
      outline_x = x;
      break;
    }
  }
  EXPECT_NEAR(outline_x, augmented, 2.0 * px);
  // The side view's outline, vertically: the z semi-axis above the path.
  const ViewBox& side = layout_->panels[0].side;
  const double augmented_z =
      augmented_semi_axis(kSigma, small_session().scenario().vehicle.safety_distance, 2);
  const double vpx = 1.0 / side.v_scale();
  double outline_z = -1.0;
  for (double z = 9 + two_sigma + 3 * vpx; z < 9 + augmented_z + 4 * vpx; z += 0.25 * vpx) {
    if (channel_distance(side_pixel(20, z), palette::kAugmentedOutline) < 60) {
      outline_z = z - 9;
      break;
    }
  }
  EXPECT_NEAR(outline_z, augmented_z, 2.0 * vpx);
}

TEST_F(RenderedPlanFigure, SideViewShowsSilhouetteInPlaneObstaclesAndGround) {
  EXPECT_TRUE(colour_is(side_pixel(45, 15), palette::kSideSilhouette));  // A, behind the plane
  EXPECT_TRUE(colour_is(side_pixel(94, 6), palette::kSideInPlane));      // C, cut by x = 0
  EXPECT_TRUE(colour_is(side_pixel(-10, 0), palette::kGround));
  EXPECT_TRUE(colour_is(side_pixel(10, 20), palette::kBackground));
}

// Away from the path, its corridors and the markers, every column shows exactly what the map
// holds: its top-height shade, the GPS-denied tint at the flight level, or the background.
TEST_F(RenderedPlanFigure, TopViewCellsMatchTheMapAwayFromThePath) {
  const PlanningSession& session = small_session();
  const OccupancyMap& map = session.map();
  const LatticeGeometry& g = map.geometry();
  int checked = 0;
  for (int j = 1; j + 1 < g.size.j; ++j) {
    for (int i = 1; i + 1 < g.size.i; ++i) {
      const Vec3 p = g.position(NodeIndex{i, j, 0});
      if (std::abs(p.x()) < 20.0 && p.y() > -20.0 && p.y() < 100.0) continue;  // path, markers
      const int top = column_top(map, i, j);
      Rgb expected = palette::kBackground;
      if (top >= 0) {
        expected = obstacle_top_colour(top / 7.0);
      } else if (!session.availability().available(g.id(NodeIndex{i, j, 3}),
                                                   NavigationMode::kGps)) {
        expected = palette::kGpsDenied;
      }
      ASSERT_TRUE(colour_is(top_pixel(p.x(), p.y()), expected)) << "column " << i << ", " << j;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST_F(RenderedPlanFigure, IsByteForByteReproducible) {
  const Plan plan = synthetic_plan();
  const PlanPanel panels[] = {{"TEST4: all modes", &plan}};
  const std::string again = output_path("synthetic_plan_again.png");
  ASSERT_TRUE(render_plan_figure(small_session(), panels, again).ok());
  const std::string first = read_bytes(*path_);
  EXPECT_FALSE(first.empty());
  EXPECT_EQ(first, read_bytes(again));
}

TEST(PlanFigure, GpsDeniedCanyonIsShadedAndAFailedPlanShowsItsStatus) {
  const PlanningSession& session = canyon_session();
  Plan found;  // nothing to draw but a found status: no note
  found.status = PlanStatus::kFound;
  Plan failed;
  failed.status = PlanStatus::kNoPath;
  failed.message = "the start is not posable: the obstacle at node (44, 35, 4) is 1.5 m too close";
  const PlanPanel panels[] = {{"TEST1", &found}, {"TEST2", &failed}};
  const std::string path = output_path("canyon_panels.png");
  const Status status = render_plan_figure(session, panels, path);
  ASSERT_TRUE(status.ok()) << status.error().message;
  const Image image = read_png(path);
  const PlanFigureLayout layout = plan_figure_layout(session, 2);
  ASSERT_EQ(image.width, 1400);
  ASSERT_EQ(image.height, layout.height_px);
  // In the canyon at the flight level z = 12 the sky view is 48 deg < 90: GPS denied. South of it,
  // in the open, GPS is available.
  for (const auto& panel : layout.panels) {
    EXPECT_TRUE(colour_is(image.at(panel.top.to_pixel(-4, 24)), palette::kGpsDenied));
    EXPECT_TRUE(colour_is(image.at(panel.top.to_pixel(-40, -20)), palette::kBackground));
  }
  // The failed panel carries a red-framed note in its top view, the found one none.
  const auto alert_pixels = [&](const ViewBox& box) {
    int count = 0;
    for (int y = int(box.top_px); y < int(box.top_px + box.height_px); ++y) {
      for (int x = int(box.left_px); x < int(box.left_px + box.width_px); ++x) {
        count += colour_is(image.at(x, y), Rgb{190, 20, 20}) ? 1 : 0;
      }
    }
    return count;
  };
  EXPECT_EQ(alert_pixels(layout.panels[0].top), 0);
  EXPECT_GT(alert_pixels(layout.panels[1].top), 400);
}

TEST(PlanFigure, RefusesBadPanelsAndUnwritablePaths) {
  const Plan plan = synthetic_plan();
  const PlanPanel good[] = {{"", &plan}};
  const Status unwritable =
      render_plan_figure(small_session(), good, "/nonexistent-directory/figure.png");
  ASSERT_FALSE(unwritable.ok());
  EXPECT_EQ(unwritable.error().code, ErrorCode::kIo);
  EXPECT_NE(unwritable.error().message.find("/nonexistent-directory/figure.png"),
            std::string::npos);

  const Status empty = render_plan_figure(small_session(), {}, output_path("empty.png"));
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().code, ErrorCode::kInvalidInput);

  const PlanPanel null_plan[] = {{"x", nullptr}};
  EXPECT_FALSE(render_plan_figure(small_session(), null_plan, output_path("null.png")).ok());

  Plan other = plan;
  other.scenario = "another-scenario";
  const PlanPanel mismatch[] = {{"x", &other}};
  const Status wrong = render_plan_figure(small_session(), mismatch, output_path("wrong.png"));
  ASSERT_FALSE(wrong.ok());
  EXPECT_EQ(wrong.error().code, ErrorCode::kInvalidInput);
}

// End to end: the pipeline's plans of the canyon, one panel per mode set.
TEST(PlanFigure, RendersPlannedCanyonPaths) {
  const PlanningSession& session = canyon_session();
  std::vector<Plan> plans;
  for (const char* modes : {"TEST1", "TEST3", "TEST4"}) {
    PlannerOptions options;
    options.modes = *parse_mode_set(modes);
    plans.push_back(session.plan(options));
  }
  std::vector<PlanPanel> panels;
  for (const Plan& plan : plans) panels.push_back({plan.modes, &plan});
  const std::string path = output_path("canyon_plans.png");
  const auto t0 = std::chrono::steady_clock::now();
  const Status status = render_plan_figure(session, panels, path);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(status.ok()) << status.error().message;
  std::printf("[ timing ] canyon figure (3 panels) rendered in %.1f ms\n", ms);
  const Image image = read_png(path);
  const PlanFigureLayout layout = plan_figure_layout(session, panels.size());
  ASSERT_EQ(image.width, layout.width_px);
  // Every long smoothed edge, in both views, carries its navigation colour: all along its middle
  // under waypoint tracking, in dashes under wall following.
  int edges_checked = 0;
  for (std::size_t n = 0; n < plans.size(); ++n) {
    if (plans[n].status != PlanStatus::kFound) continue;
    const std::vector<PlanNode>& nodes = plans[n].smoothed.nodes;
    for (std::size_t e = 1; e < nodes.size(); ++e) {
      ASSERT_TRUE(nodes[e].navigation.has_value() && nodes[e].guidance.has_value());
      const Rgb colour = navigation_colour(*nodes[e].navigation);
      const bool dashed = *nodes[e].guidance == GuidanceMode::kWallFollowing;
      const Vec3& a = nodes[e - 1].position;
      const Vec3& b = nodes[e].position;
      const auto top = [&](const Vec3& p) { return layout.panels[n].top.to_pixel(p.x(), p.y()); };
      const auto side = [&](const Vec3& p) {
        return layout.panels[n].side.to_pixel(layout.side_axis.abscissa(p), p.z());
      };
      for (const auto& project :
           {std::function<Vec2(const Vec3&)>(top), std::function<Vec2(const Vec3&)>(side)}) {
        if ((project(b) - project(a)).norm() < 80.0) continue;
        int hits = 0;
        constexpr int kSamples = 40;
        for (int s = 0; s < kSamples; ++s) {
          const double t = 0.3 + 0.4 * s / (kSamples - 1);
          hits += colour_is(image.at(project((1 - t) * a + t * b)), colour) ? 1 : 0;
        }
        if (dashed) {
          EXPECT_GT(hits, kSamples / 4) << plans[n].modes << " edge " << e;
          EXPECT_LT(hits, kSamples) << plans[n].modes << " edge " << e;
        } else {
          EXPECT_EQ(hits, kSamples) << plans[n].modes << " edge " << e;
        }
        ++edges_checked;
      }
    }
  }
  EXPECT_GT(edges_checked, 0);
}

// ---------------------------------------------------------------------------------------------

TEST(AvailabilityFigure, EveryNodeOfTheLayerHasTheColourOfItsAvailability) {
  const PlanningSession& session = small_session();
  const std::string path = output_path("synthetic_availability.png");
  constexpr int kLayer = 3;
  const Status status = render_availability_figure(session, kLayer, path);
  ASSERT_TRUE(status.ok()) << status.error().message;
  const Image image = read_png(path);
  const AvailabilityFigureLayout layout = availability_figure_layout(session);
  ASSERT_EQ(image.width, layout.width_px);
  ASSERT_EQ(image.height, layout.height_px);
  EXPECT_EQ(image.width, 1400);

  const OccupancyMap& map = session.map();
  const AvailabilityMaps& maps = session.availability();
  const LatticeGeometry& g = map.geometry();
  const Scenario& s = session.scenario();
  std::array<int, 4> available_count{};
  std::array<int, 4> unavailable_count{};
  int occupied_count = 0;
  for (int j = 1; j + 1 < g.size.j; ++j) {
    for (int i = 1; i + 1 < g.size.i; ++i) {
      const NodeIndex n{i, j, kLayer};
      const Vec3 p = g.position(n);
      // Skip the cells under a marker or the label to its right.
      const auto near = [&](const Vec3& q) {
        const Vec2 d =
            layout.panels[0].to_pixel(p.x(), p.y()) - layout.panels[0].to_pixel(q.x(), q.y());
        return d.x() > -12.0 && d.x() < 52.0 && std::abs(d.y()) < 14.0;
      };
      if (near(s.start) || near(s.goal) || near(s.landmarks[0])) continue;
      const NodeId id = g.id(n);
      const bool flags[4] = {maps.available(id, NavigationMode::kGps),
                             maps.available(id, NavigationMode::kOpticalFlow),
                             maps.available(id, NavigationMode::kLandmark), maps.wall_in_range(id)};
      for (int panel = 0; panel < 4; ++panel) {
        Rgb expected = palette::kUnavailable;
        if (map.occupied(id)) {
          expected = palette::kOccupied;
          occupied_count += panel == 0 ? 1 : 0;
        } else if (flags[panel]) {
          expected = availability_colour(layout.kinds[std::size_t(panel)]);
          ++available_count[std::size_t(panel)];
        } else {
          ++unavailable_count[std::size_t(panel)];
        }
        const Rgb actual = image.at(layout.panels[std::size_t(panel)].to_pixel(p.x(), p.y()));
        ASSERT_TRUE(colour_is(actual, expected)) << "panel " << panel << " node " << i << ", " << j;
      }
    }
  }
  // The world makes every case occur: buildings, walls near them and not far away, GPS in the
  // open, a landmark seen from above it only.
  EXPECT_GT(occupied_count, 50);
  for (int panel = 0; panel < 4; ++panel) {
    EXPECT_GT(available_count[std::size_t(panel)], 10) << panel;
    if (panel != 0) {
      EXPECT_GT(unavailable_count[std::size_t(panel)], 10) << panel;
    }
  }
  // The paper's four panels, in mode order and wall following last.
  ASSERT_EQ(layout.kinds.size(), 4u);
  EXPECT_EQ(layout.kinds[0].navigation, NavigationMode::kGps);
  EXPECT_EQ(layout.kinds[2].navigation, NavigationMode::kLandmark);
  EXPECT_FALSE(layout.kinds[3].navigation.has_value());
  // The available colours of every registered mode's panel and wall following are distinct
  // from each other and from the other two classes.
  std::vector<AvailabilityPanel> every{{std::nullopt}};
  for (int m = 0; m < kNavigationModeCount; ++m) {
    if (!descriptor(NavigationMode(m)).availability_title.empty())
      every.push_back({NavigationMode(m)});
  }
  for (std::size_t a = 0; a < every.size(); ++a) {
    EXPECT_GT(channel_distance(availability_colour(every[a]), palette::kUnavailable), 30);
    EXPECT_GT(channel_distance(availability_colour(every[a]), palette::kOccupied), 30);
    for (std::size_t b = a + 1; b < every.size(); ++b) {
      EXPECT_GT(channel_distance(availability_colour(every[a]), availability_colour(every[b])), 30);
    }
  }
}

// The canyon by construction: at z = 12 between faces 24 m apart rising 27 m above the node the
// sky view is at most 2 atan(12 / 27) = 48 deg < 90 (GPS denied), a face is within 15 m
// everywhere in the passage (wall following), and out in the open GPS is available.
TEST(AvailabilityFigure, CanyonPanelsShowTheDeniedPassageAndItsWalls) {
  const PlanningSession& session = canyon_session();
  const std::string path = output_path("canyon_availability.png");
  ASSERT_TRUE(render_availability_figure(session, 4, path).ok());
  const Image image = read_png(path);
  const AvailabilityFigureLayout layout = availability_figure_layout(session);
  ASSERT_EQ(image.height, layout.height_px);
  const auto pixel = [&](int panel, double x, double y) {
    return image.at(layout.panels[std::size_t(panel)].to_pixel(x, y));
  };
  for (const double y : {30.0, 50.0, 70.0}) {
    EXPECT_TRUE(colour_is(pixel(0, -4, y), palette::kUnavailable)) << y;
    EXPECT_TRUE(colour_is(pixel(3, -4, y), availability_colour(layout.kinds[3]))) << y;
    EXPECT_TRUE(colour_is(pixel(0, -40, y), palette::kOccupied)) << y;
  }
  EXPECT_TRUE(colour_is(pixel(0, -60, -30), availability_colour(layout.kinds[0])));
  EXPECT_TRUE(colour_is(pixel(3, -60, -30), palette::kUnavailable));
}

TEST(AvailabilityFigure, RefusesLayersOutsideTheMapAndUnwritablePaths) {
  const Status below = render_availability_figure(small_session(), -1, output_path("a.png"));
  ASSERT_FALSE(below.ok());
  EXPECT_EQ(below.error().code, ErrorCode::kInvalidInput);
  EXPECT_FALSE(render_availability_figure(small_session(), 8, output_path("a.png")).ok());
  const Status io = render_availability_figure(small_session(), 3, "/nonexistent-directory/a.png");
  ASSERT_FALSE(io.ok());
  EXPECT_EQ(io.error().code, ErrorCode::kIo);
}

}  // namespace
}  // namespace corridor
