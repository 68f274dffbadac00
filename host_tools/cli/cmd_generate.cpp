// `pavise generate --config FILE --out DIR`: one table, its report and its coverage map.
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "emit_constants.hpp"
#include "generator.hpp"
#include "table_file.hpp"

namespace {

struct GenerateOptions {
  std::string config;
  std::string out = "gen";
  int threads = 0;
  bool quiet = false;
};

int run_generate(const GenerateOptions& o) {
  try {
    pavise_host::GeneratorConfig cfg =
        pavise_host::GeneratorConfig::from_json(nlohmann::json::parse(pavise_host::read_file_text(o.config)));
    if (o.threads > 0) cfg.threads = o.threads;
    pavise_cli::require_directory(o.out, "--out");  // before minutes of generation, not after
    const pavise_host::GeneratedTable t = pavise_host::generate_table(cfg, !o.quiet);
    const std::string stem = o.out + "/table_" + cfg.name;
    if (cfg.output == "table_file") {
      // A host-side table (table_file.hpp): nothing compiled, host tools load it with --table-file.
      const std::vector<std::uint8_t> bytes = pavise_host::table_file_bytes(t.view(), cfg.name);
      pavise_host::write_if_changed(stem + ".pvtable", std::string(bytes.begin(), bytes.end()));
    } else {
      pavise_host::write_if_changed(stem + ".cpp", pavise_host::emit_table_source(t, o.config));
      if (cfg.direct_free_min >= 0) {
        pavise_host::write_if_changed(o.out + "/direct_" + cfg.name + ".cpp",
                                      pavise_host::emit_direct_source(t, o.config));
      }
    }
    pavise_host::write_if_changed(stem + ".report.md", pavise_host::emit_report(t, o.config));
    if (!t.coverage.empty()) pavise_host::write_if_changed(stem + ".coverage.svg", pavise_host::emit_coverage_svg(t));
    std::printf("%s\n", nlohmann::json{{"table", cfg.name}, {"seconds", t.seconds}, {"stats", t.stats}}.dump().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pavise generate: %s\n", e.what());
    return 2;
  }
}

const bool registered = pavise_cli::add([](CLI::App& app) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* c = app.add_subcommand("generate", "Generate a constant table (subregions + home paths) into gen/");
  c->add_option("--config", o->config, "generator config JSON (host_tools/tables/*.json)")->required();
  c->add_option("--out", o->out, "output directory");
  c->add_option("--threads", o->threads, "worker threads (output is identical for any count)");
  c->add_flag("--quiet", o->quiet, "no progress bars");
  c->callback([o]() { pavise_cli::exit_code_ref() = run_generate(*o); });
});

}  // namespace
