// `pavise optimize-home` (host_tools/lib/home_optimizer.hpp) and the limit profiles of the host tools:
// - the mirror checks of the collision world against an independent FCL reference (the mirrored primitives rebuilt
//   from PrimitiveInfo and link poses, every pair measured, no prefilter);
// - the segment mirror check against a fine brute-force sampling;
// - the optimiser's result is the same bits for 1 and 2 threads (tiny budget), and satisfies its constraints as FCL
//   measures them; a home whose shield sits at y = 0 is refused by the mirror constraint;
// - limit-profile files: good ones parse, bad ones are refused with a message naming the problem (nothing clamped).
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <pavise/robot.hpp>
#include <pavise/tables.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <string>

#include "collision_world.hpp"
#include "home_optimizer.hpp"
#include "limit_profile.hpp"

namespace {

using pavise_host::ArmConfig;
using pavise_host::CollisionWorld;

const CollisionWorld& world() {
  static const CollisionWorld w;
  return w;
}

// The child link of each arm joint: its frame is the body frame PrimitiveInfo::offset starts from.
const char* const kBodyLink[7] = {"r_shoulder_pan_link", "r_shoulder_lift_link", "r_upper_arm_roll_link",
                                  "r_elbow_flex_link",   "r_forearm_roll_link",  "r_wrist_flex_link",
                                  "r_wrist_roll_link"};

struct Shape {
  std::shared_ptr<fcl::CollisionGeometry<double>> geom;
  Eigen::Isometry3d pose;
};

std::shared_ptr<fcl::CollisionGeometry<double>> make_shape(const pavise_host::PrimitiveInfo& p) {
  switch (p.shape) {
    case pavise_host::PrimitiveShape::kBox:
      return std::make_shared<fcl::Box<double>>(p.size.x(), p.size.y(), p.size.z());
    case pavise_host::PrimitiveShape::kCylinder:
      return std::make_shared<fcl::Cylinder<double>>(p.size.x(), p.size.z());
    case pavise_host::PrimitiveShape::kSphere:
      return std::make_shared<fcl::Sphere<double>>(p.size.x());
  }
  return nullptr;
}

// The moving primitives at q; mirrored: reflected through y = 0 with the frame rebuilt from reflected axes (x and z
// reflected, y their cross product: every shape here is symmetric in its own y, so the reflected solid is the same
// shape in that frame).
std::vector<Shape> arm_shapes(const ArmConfig& q, bool mirrored) {
  std::vector<Shape> out;
  for (const pavise_host::PrimitiveInfo& p : world().primitives()) {
    if (p.body < 0) continue;
    Shape s;
    s.geom = make_shape(p);
    s.pose = world().link_pose(q, kBodyLink[p.body]) * p.offset;
    if (mirrored) {
      const Eigen::Vector3d flip(1.0, -1.0, 1.0);
      const Eigen::Vector3d x = s.pose.linear().col(0).cwiseProduct(flip);
      const Eigen::Vector3d z = s.pose.linear().col(2).cwiseProduct(flip);
      Eigen::Matrix3d r;
      r.col(0) = x;
      r.col(1) = z.cross(x);
      r.col(2) = z;
      s.pose.linear() = r;
      s.pose.translation() = s.pose.translation().cwiseProduct(flip);
    }
    out.push_back(s);
  }
  return out;
}

// Reference: min distance over every pair (colliding pairs: -1, their depth is not needed here).
double reference_mirror_distance(const ArmConfig& q, const ArmConfig& m) {
  const std::vector<Shape> a = arm_shapes(q, false), b = arm_shapes(m, true);
  double best = 1e9;
  for (const Shape& x : a) {
    for (const Shape& y : b) {
      fcl::CollisionRequest<double> creq;
      fcl::CollisionResult<double> cres;
      fcl::collide(x.geom.get(), x.pose, y.geom.get(), y.pose, creq, cres);
      if (cres.isCollision()) return -1.0;
      fcl::DistanceRequest<double> req;
      fcl::DistanceResult<double> res;
      fcl::distance(x.geom.get(), x.pose, y.geom.get(), y.pose, req, res);
      best = std::min(best, res.min_distance);
    }
  }
  return best;
}

ArmConfig random_config(std::mt19937_64& rng) {
  ArmConfig q;
  const ArmConfig lo = world().lower_limits(), hi = world().upper_limits();
  for (int j = 0; j < 7; ++j) q(j) = std::uniform_real_distribution<double>(lo(j), hi(j))(rng);
  return q;
}

TEST(MirrorCheck, AgreesWithAnIndependentFclReference) {
  std::mt19937_64 rng(11);
  int clear = 0, close = 0, colliding = 0;
  for (int i = 0; i < 300; ++i) {
    ArmConfig q = random_config(rng);
    // Half the cases near the plane: the pan turned inward makes the two arms meet.
    if (i % 2 == 0) q(0) = std::uniform_real_distribution<double>(0.0, 0.56)(rng);
    const ArmConfig m = i % 3 == 0 ? q : random_config(rng);
    const double ref = reference_mirror_distance(q, m);
    const double d = world().mirror_distance(q, m, 0.2);
    if (ref < 0.0) {
      ++colliding;
      EXPECT_LT(d, 0.0) << i;
      EXPECT_FALSE(world().is_mirror_clear(q, m, 0.0)) << i;
    } else if (ref < 0.2) {
      ++close;
      EXPECT_NEAR(d, ref, 1e-6) << i;
      EXPECT_EQ(world().is_mirror_clear(q, m, 0.01), ref > 0.01 + 1e-9) << i << " ref " << ref;
    } else {
      ++clear;
      EXPECT_GE(d, 0.2 - 1e-12) << i;
      EXPECT_TRUE(world().is_mirror_clear(q, m, 0.01)) << i;
    }
  }
  std::printf("mirror cases: %d colliding, %d within 0.2 m, %d farther\n", colliding, close, clear);
  EXPECT_GT(colliding, 10);
  EXPECT_GT(close, 10);
  EXPECT_GT(clear, 10);
}

TEST(MirrorCheck, SegmentCheckAgreesWithFineSampling) {
  std::mt19937_64 rng(12);
  int blocked = 0, free_ = 0;
  for (int i = 0; i < 40; ++i) {
    const ArmConfig m = random_config(rng);
    const ArmConfig q0 = random_config(rng), q1 = random_config(rng);
    const bool clear = world().is_segment_mirror_clear(q0, q1, m, 0.0);
    // Reference: 4x the check's resolution; a state it calls colliding must make the check fail, and a clear check
    // bounds how deep the fine states may go (no arm point moves more than 1 cm between checked states).
    const int n = 4 * world().segment_steps(q0, q1);
    double worst = 1e9;
    for (int k = 0; k <= n; ++k) {
      const ArmConfig q = q0 + (q1 - q0) * (static_cast<double>(k) / n);
      worst = std::min(worst, reference_mirror_distance(q, m));
    }
    if (clear) {
      ++free_;
      EXPECT_GT(worst, -1.0) << i << ": a fine state collides although the segment check passed";
    } else {
      ++blocked;
    }
    if (worst > 0.0 && worst < 1e8) {
      EXPECT_TRUE(clear) << i << ": every fine state is clear";
    }
  }
  std::printf("segments: %d blocked, %d clear\n", blocked, free_);
  EXPECT_GT(blocked, 0);
  EXPECT_GT(free_, 0);
}

pavise_host::HomeOptimizerOptions tiny_options(int threads) {
  pavise_host::HomeOptimizerOptions o;
  o.fit_throws = 120;
  o.test_throws = 60;
  o.evaluations = 24;
  o.population = 6;
  o.threads = threads;
  o.time_weight = 0.01;
  o.progress = false;
  o.starts = {pavise::table_home(pavise::default_table()), pavise::table_home(*pavise::find_table("home_050"))};
  return o;
}

TEST(HomeOptimizer, SameResultForOneAndTwoThreads) {
  const pavise_host::HomeOptimizerResult a =
      pavise_host::optimize_home(pavise::default_table(), world(), tiny_options(1));
  const pavise_host::HomeOptimizerResult b =
      pavise_host::optimize_home(pavise::default_table(), world(), tiny_options(2));
  for (int j = 0; j < 7; ++j) EXPECT_EQ(a.home(j), b.home(j)) << j;  // bit for bit
  EXPECT_EQ(a.fit.score, b.fit.score);
  EXPECT_EQ(a.fit.in_time, b.fit.in_time);
  EXPECT_EQ(a.held_out.in_time, b.held_out.in_time);
  EXPECT_EQ(a.held_out.mean_execution, b.held_out.mean_execution);
  EXPECT_EQ(a.evaluations, b.evaluations);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  // The result satisfies its constraints as FCL measures them.
  ASSERT_TRUE(a.fit.feasible) << a.fit.infeasible;
  EXPECT_GE(world().check(a.home).min_distance, 0.01);
  EXPECT_GT(reference_mirror_distance(a.home, a.home), 0.02);
  std::printf("tiny search: in time %zu / %zu (fit), %zu / %zu (held out)\n", a.fit.in_time, a.fit.on_cap,
              a.held_out.in_time, a.held_out.on_cap);
}

TEST(HomeOptimizer, AHomeWithItsShieldAtTheMirrorPlaneIsRefused) {
  // The committed paper homes put the shield at y = 0: its mirror image overlaps it. (Not the default table: its
  // optimised home has the shield off the plane.)
  const pavise::Table& paper = *pavise::find_table("home_070");
  const pavise::JointVector h = pavise::table_home(paper);
  EXPECT_LT(reference_mirror_distance(h, h), 0.0);
  pavise_host::HomeOptimizerOptions o = tiny_options(1);
  const pavise_host::ThrowGoals g = pavise_host::precompute_throw_goals(paper, world(), 1, 50, 1);
  const pavise_host::HomeScore s = pavise_host::score_home(g, world(), h, o);
  EXPECT_FALSE(s.feasible);
  EXPECT_LT(s.score, -1.0);
  o.mirror = false;  // one arm: the same home is fine
  EXPECT_TRUE(pavise_host::score_home(g, world(), h, o).feasible);
  // Outside the soft limits: refused, not clamped.
  pavise::JointVector out = h;
  out(3) = 0.1;  // the elbow's soft upper limit is -0.15
  const pavise_host::HomeScore so = pavise_host::score_home(g, world(), out, o);
  EXPECT_FALSE(so.feasible);
  EXPECT_NEAR(so.violation, 0.25, 1e-12);
}

TEST(HomeOptimizer, ThrowGoalsComeFromTheGivenDistribution) {
  // `pavise simulate --landings cap` scores its ceilings on its own throws: every cap draw lands on the cap, at the
  // time the sampler aimed it (an independent reference: the sampler's backward simulation, not the landing
  // prediction the objective uses).
  pavise_host::ThrowDistribution cap;
  cap.landing = pavise_host::LandingMode::kUniformCap;
  const std::size_t n = 50;
  const pavise_host::ThrowGoals g = pavise_host::precompute_throw_goals(pavise::default_table(), world(), 3, n, 1, cap);
  pavise_host::ThrowSampler sampler(3, cap);
  const std::vector<pavise_host::Throw> draws = sampler.take(n);
  ASSERT_EQ(g.throws, n);
  ASSERT_EQ(g.items.size(), n);
  for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(g.items[i].arrival, draws[i].aimed_time, 1e-6) << i;
  // The default is the §IV draw, which reaches the sphere outside the cap now and then: another set of throws.
  const pavise_host::ThrowGoals d = pavise_host::precompute_throw_goals(pavise::default_table(), world(), 3, n, 1);
  pavise_host::ThrowSampler straight(3);
  const std::vector<pavise_host::Throw> sd = straight.take(n);
  ASSERT_FALSE(d.items.empty());
  EXPECT_NEAR(d.items[0].arrival, sd[0].aimed_time, 1e-6);  // throw 0 of seed 3 reaches the cap
  EXPECT_GT(std::fabs(d.items[0].arrival - g.items[0].arrival), 1e-3);
}

TEST(HomeOptimizer, MirroredJointsNegateTheFourRollAndPanJoints) {
  pavise::JointVector q;
  q << 0.1, 0.2, 0.3, -0.4, 0.5, -0.6, 0.7;
  const pavise::JointVector m = pavise_host::mirrored_joints(q);
  const double want[7] = {-0.1, 0.2, -0.3, -0.4, -0.5, -0.6, -0.7};
  for (int j = 0; j < 7; ++j) EXPECT_EQ(m(j), want[j]) << j;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& arg) {
  try {
    pavise_host::parse_limit_profile(arg);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(LimitProfiles, FilesParseAndBadOnesAreRefused) {
  EXPECT_EQ(pavise_host::parse_limit_profile("moveit").profile, pavise::LimitProfile::kMoveIt);
  const pavise_host::LimitSelection u = pavise_host::parse_limit_profile("urdf");
  EXPECT_EQ(u.profile, pavise::LimitProfile::kUrdf);
  EXPECT_EQ(u.limits.max_velocity(0), 2.088);
  const std::string good = write_temp("good.json",
                                      R"({"name": "slow_arm", "max_velocity": [0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5],
          "max_acceleration": [1e-3, 1, 2, 2, 5, 5, 5]})");
  const pavise_host::LimitSelection g = pavise_host::parse_limit_profile(good);
  EXPECT_EQ(g.profile, pavise::LimitProfile::kCustom);
  EXPECT_EQ(g.name, "slow_arm");
  EXPECT_EQ(g.limits.max_acceleration(0), 1e-3);  // as given: nothing raised or clamped
  pavise::PlanOptions po;
  pavise_host::apply_limit_profile(g, &po);
  EXPECT_EQ(po.limit_profile, pavise::LimitProfile::kCustom);
  EXPECT_EQ(po.limits.max_velocity(6), 0.5);

  const std::string v7 = R"("max_velocity": [1, 1, 1, 1, 1, 1, 1])";
  const std::string a7 = R"("max_acceleration": [1, 1, 1, 1, 1, 1, 1])";
  struct Bad {
    std::string text, expect;
  };
  const Bad bad[] = {
      {"{\"name\": \"x\", " + a7 + "}", "missing \"max_velocity\""},
      {R"({"name": "x", "max_velocity": [1, 1, 1, 1, 1, 1], )" + a7 + "}", "array of 7"},
      {R"({"name": "x", "max_velocity": [1, 1, 1, 0, 1, 1, 1], )" + a7 + "}", "\"max_velocity\"[3] = 0"},
      {R"({"name": "x", "max_velocity": [1, 1, 1, -2, 1, 1, 1], )" + a7 + "}", "must be finite and > 0"},
      {R"({"name": "x", "max_velocity": [1, 1, 1, "nan", 1, 1, 1], )" + a7 + "}", "[3] is not a number"},
      {R"({"name": "x", "max_velocity": [1, 1, 1, 1e999, 1, 1, 1], )" + a7 + "}", "not JSON"},
      {"{\"name\": \"x\", " + v7 + ", " + a7 + ", \"jerk\": 1}", "unknown key \"jerk\""},
      {"{" + v7 + ", " + a7 + "}", "missing \"name\""},
      {"{\"name\": \"has space\", " + v7 + ", " + a7 + "}", "[A-Za-z0-9_-]"},
      {"{\"name\": \"moveit\", " + v7 + ", " + a7 + "}", "built-in"},
      {"[1, 2]", "one JSON object"},
      {"{not json", "not JSON"},
  };
  int k = 0;
  for (const Bad& b : bad) {
    const std::string path = write_temp("bad" + std::to_string(k++) + ".json", b.text);
    const std::string e = error_of(path);
    EXPECT_NE(e.find(b.expect), std::string::npos) << b.text << " -> '" << e << "'";
  }
  EXPECT_NE(error_of("/nonexistent/limits.json").find("neither moveit, urdf nor"), std::string::npos);
  EXPECT_NE(error_of("MoveIt").find("neither"), std::string::npos);  // names are case-sensitive
}

TEST(LimitProfiles, MismatchWithTheTableIsReported) {
  const pavise::Table& t = pavise::default_table();
  EXPECT_EQ(pavise_host::limit_profile_mismatch(pavise_host::parse_limit_profile("moveit"), t), "");
  const std::string m = pavise_host::limit_profile_mismatch(pavise_host::parse_limit_profile("urdf"), t);
  EXPECT_NE(m.find("'urdf'"), std::string::npos) << m;
  EXPECT_NE(m.find("'moveit'"), std::string::npos) << m;
}

}  // namespace
