// Consumer of an installed pavise: links pavise::runtime and pavise::tables, checks the default table's integrity,
// sets a Planner up on it and plans the README's tutorial throw, and checks that the headers and the library agree on
// the version. Exit status 0 only if everything matches.
#include <pavise/pavise.hpp>
#include <pavise/tables.hpp>

#include <cstdio>
#include <cstring>

int main() {
  int failures = 0;
  if (std::strcmp(pavise::kVersion, PAVISE_FOUND_VERSION) != 0) {
    std::printf("version mismatch: headers %s, package %s\n", pavise::kVersion, PAVISE_FOUND_VERSION);
    ++failures;
  }
  if (std::strcmp(pavise::status_name(pavise::Status::kMissesSphere), "misses_sphere") != 0) {
    std::printf("status table: unexpected name %s\n", pavise::status_name(pavise::Status::kMissesSphere));
    ++failures;
  }
  const pavise::Status integrity = pavise::check_table_integrity(pavise::default_table());
  if (integrity != pavise::Status::kOk) {
    std::printf("table integrity: %s\n", pavise::status_name(integrity));
    ++failures;
  }
  static pavise::Planner planner;
  const pavise::Status setup = planner.setup(pavise::default_table());
  if (setup != pavise::Status::kOk) {
    std::printf("planner setup: %s\n", pavise::status_name(setup));
    ++failures;
  }
  pavise::ObjectState object;
  object.position = pavise::Vec3(7.8, -1.6, 0.4);  // [m] the README's tutorial throw
  object.velocity = pavise::Vec3(-5.6, 1.1, 6.6);  // [m/s]
  static pavise::Plan plan;
  const pavise::Status planned = planner.plan(object, &plan);
  if (planned != pavise::Status::kOk || !plan.has_plan || !(plan.margin > 0.0)) {
    std::printf("plan: %s (margin %g s)\n", pavise::status_name(planned), plan.margin);
    ++failures;
  }
  std::printf("pavise %s consumer: planned on %s, shield in place %.3f s before the object; status ok = \"%s\"%s\n",
              pavise::kVersion, pavise::default_table().name, plan.margin, pavise::to_string(pavise::Status::kOk),
              failures == 0 ? "" : " (FAILED)");
  return failures == 0 ? 0 : 1;
}
