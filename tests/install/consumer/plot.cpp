// hexplorer::plot: writes a small PNG figure.
#include <cstdio>
#include <string>

#include "hexplorer/plot/plot.hpp"

int main(int argc, char** argv) {
  if (argc < 3) return 2;
  hexplorer::plot::Figure fig(64, 64);
  fig.axes().line({0.0, 1.0, 2.0}, {0.0, 1.0, 4.0});
  const std::string path = std::string(argv[2]) + "/plot.png";
  std::string why;
  if (!fig.save_png(path, &why)) {
    std::fprintf(stderr, "%s\n", why.c_str());
    return 1;
  }
  std::printf("plot ok: %s\n", path.c_str());
  return 0;
}
