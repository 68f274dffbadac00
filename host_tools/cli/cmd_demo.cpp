// `pavise demo`: the README's main job. For now: landing predictions for throws drawn from the paper's §IV
// distribution, side by side with the point the sampler aimed at (an independent check of the prediction).
#include <pavise/landing.hpp>
#include <pavise/status.hpp>

#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "commands.hpp"
#include "throws.hpp"

namespace {

struct DemoOptions {
  std::size_t throws = 20;
  std::uint64_t seed = 1;
};

int run_demo(const DemoOptions& o) {
  pavise_host::ThrowSampler sampler(o.seed);
  std::printf("pavise demo (%s): landing predictions for %zu throws of the paper's §IV protocol (seed %llu)\n",
              "landing", o.throws, static_cast<unsigned long long>(o.seed));
  std::printf("surface: sphere centre (-0.7, 0, 0.9) m, radius 1.56 m, cap half-angle 0.4 rad about +x\n\n");
  std::printf("%4s  %-22s %-22s %-13s %7s  %-22s %9s\n", "#", "start p [m]", "start v [m/s]", "status", "t [s]",
              "landing point [m]", "|aim| [m]");
  std::map<std::string, std::size_t> counts;
  double worst_aim = 0.0;
  for (std::size_t i = 0; i < o.throws; ++i) {
    const pavise_host::Throw t = sampler.next();
    const pavise::LandingPrediction l = pavise::predict_landing(t.start);
    counts[pavise::status_name(l.status)]++;
    char p[64], v[64], lp[64] = "-", ts[16] = "-", aim[16] = "-";
    std::snprintf(p, sizeof p, "(%5.2f,%5.2f,%6.2f)", t.start.position.x(), t.start.position.y(), t.start.position.z());
    std::snprintf(v, sizeof v, "(%5.2f,%5.2f,%6.2f)", t.start.velocity.x(), t.start.velocity.y(), t.start.velocity.z());
    if (l.has_landing) {
      std::snprintf(lp, sizeof lp, "(%5.3f,%6.3f,%5.3f)", l.point.x(), l.point.y(), l.point.z());
      std::snprintf(ts, sizeof ts, "%7.4f", l.time);
      const double d = (l.point - t.aimed_point).norm();
      if (d > worst_aim) worst_aim = d;
      std::snprintf(aim, sizeof aim, "%9.1e", d);
    }
    std::printf("%4zu  %-22s %-22s %-13s %7s  %-22s %9s\n", i, p, v, pavise::status_name(l.status), ts, lp, aim);
  }
  std::printf("\nsummary:");
  for (const auto& [name, n] : counts) std::printf("  %s %zu", name.c_str(), n);
  std::printf("\nlargest distance between predicted landing and the sampler's aimed point: %.3g m\n", worst_aim);
  std::printf("(throws aimed above z = 1.51 m reach the sphere outside the cap: docs/protocol.md)\n");
  return 0;
}

const bool registered = pavise_cli::add([](CLI::App& app) {
  auto opts = std::make_shared<DemoOptions>();
  CLI::App* c = app.add_subcommand("demo", "Landing predictions for throws of the paper's §IV protocol");
  c->add_option("--throws", opts->throws, "number of throws")->check(CLI::Range(1, 100000));
  c->add_option("--seed", opts->seed, "seed of the throw sequence");
  c->callback([opts]() { pavise_cli::exit_code_ref() = run_demo(*opts); });
});

}  // namespace
