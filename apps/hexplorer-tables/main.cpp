// hexplorer-tables: regenerates docs/results.md — the thesis's Tables 4.3–4.7 (§4.2.2–4.2.3)
// run on our robot with the thesis's inputs, five gait cycles from standing, for the
// first-order, quadratic and exact temporal margins and both foothold methods, our numbers
// beside the thesis's, plus the gait diagnostics that explain the differences.
// The runs: run_matrix.hpp; the checks against the thesis: claims.hpp; the document:
// markdown.hpp.
#include <cstdio>
#include <fstream>
#include <string>

#include <CLI/CLI.hpp>

#include "claims.hpp"
#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "markdown.hpp"
#include "run_matrix.hpp"

int main(int argc, char** argv) {
  using namespace hexplorer;
  using namespace hexplorer::tables_app;
  CLI::App app{"Regenerates docs/results.md: thesis Tables 4.3-4.7 on the Hexplorer model"};
  std::string model_path = HEXPLORER_DEFAULT_MODEL;
  std::string out_path;
  app.add_option("--model", model_path, "robot description (URDF)")->check(CLI::ExistingFile);
  app.add_option("--out", out_path, "write the Markdown here (default: stdout)");
  CLI11_PARSE(app, argc, argv);

  const description::LoadResult loaded = description::load_robot_model(model_path);
  if (!loaded) {
    std::fprintf(stderr, "hexplorer-tables: %s\n", loaded.error.message().c_str());
    return 2;
  }
  const RobotModel& robot = *loaded.model;

  RunMatrix R{};
  std::string why;
  if (!run_matrix(robot, R, &why)) {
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
  if (out_path.empty()) {
    std::fputs(md.c_str(), stdout);
  } else {
    std::ofstream f(out_path);
    if (!f || !(f << md)) {
      std::fprintf(stderr, "hexplorer-tables: cannot write %s\n", out_path.c_str());
      return 2;
    }
  }
  return 0;
}
