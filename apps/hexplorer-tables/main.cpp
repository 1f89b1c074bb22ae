// hexplorer-tables: regenerates docs/results.md — the thesis's Tables 4.3–4.7 (§4.2.2–4.2.3)
// run on our robot with the thesis's inputs, five gait cycles from standing, for the
// first-order, quadratic and exact temporal margins and both foothold methods, our numbers
// beside the thesis's, plus the gait diagnostics that explain the differences.
// The runs: run_matrix.hpp; the checks against the thesis: claims.hpp; the document:
// markdown.hpp.
//
// The document is written whole or not at all (cli::OutputFile); a SIGINT or SIGTERM stops
// the runs and writes nothing (exit 130 or 143), a second one removes a file being written.
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "claims.hpp"
#include "hexplorer/cli/output_file.hpp"
#include "hexplorer/cli/stop_signals.hpp"
#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "markdown.hpp"
#include "run_matrix.hpp"

int main(int argc, char** argv) {
  using namespace hexplorer;
  using namespace hexplorer::tables_app;
  cli::StopSignals::install();
  CLI::App app{"Regenerates docs/results.md: thesis Tables 4.3-4.7 on the Hexplorer model"};
  std::string model_path = HEXPLORER_DEFAULT_MODEL;
  std::string out_path;
  app.add_option("--model", model_path, "robot description (URDF)")->check(CLI::ExistingFile);
  auto* out_opt = app.add_option("--out", out_path, "write the Markdown here (a file, a link to one, a FIFO, a "
                                                    "device, or -; default: stdout)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help
    std::fprintf(stderr, "hexplorer-tables: %s\nRun with --help for the options.\n", e.what());
    return 2;
  }
  std::string why;
  if (out_opt->count() == 0) out_path = "-";
  if (!cli::check_output_path(out_path, "--out", &why)) {
    std::fprintf(stderr, "hexplorer-tables: %s\n", why.c_str());
    return 2;
  }
  const auto interrupted = [] {
    std::fprintf(stderr, "hexplorer-tables: interrupted: nothing written\n");
    return cli::StopSignals::exit_code();
  };

  const description::LoadResult loaded = description::load_robot_model(model_path);
  if (!loaded) {
    std::fprintf(stderr, "hexplorer-tables: %s\n", loaded.error.message().c_str());
    return 2;
  }
  const RobotModel& robot = *loaded.model;

  RunMatrix R{};
  if (!run_matrix(robot, R, &why)) {
    if (cli::StopSignals::requested()) return interrupted();
    std::fprintf(stderr, "hexplorer-tables: %s\n", why.c_str());
    return 2;
  }

  // Parameters of the gait as built (one model; they do not depend on margin/foothold).
  gait::GaitConfig gc;
  gait::GaitModels gm;
  if (!gait::make_gait_models(robot, gc, gm, &why)) {
    std::fprintf(stderr, "hexplorer-tables: %s\n", why.c_str());
    return 2;
  }

  const std::string md = results_markdown(robot, gc, gm, R, check_claims(R), stroke_geometry(robot, gm, R));
  if (cli::StopSignals::requested()) return interrupted();
  cli::OutputFile out;
  if (!out.open(out_path, "--out", &why) || !out.write(md, &why) || !out.commit(&why)) {
    std::fprintf(stderr, "hexplorer-tables: %s\n", why.c_str());
    return 2;
  }
  // A signal while writing: the document is whole, and the status still says it came.
  return cli::StopSignals::exit_code();
}
