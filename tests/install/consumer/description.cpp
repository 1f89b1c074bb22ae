// hexplorer::description: loads the installed robot description.
#include <cstdio>

#include "hexplorer/description/robot_description.hpp"

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const auto loaded = hexplorer::description::load_robot_model(argv[1]);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", loaded.error.message().c_str());
    return 1;
  }
  std::printf("description ok: %s, rho %.3f m, R1 %.3f m\n", loaded.model->name.c_str(), loaded.model->rho,
              loaded.model->legs[0].geometry.R1);
  return 0;
}
