// hexplorer::cli: writes an output file whole (temporary beside it, renamed on commit).
#include <cstdio>
#include <string>

#include "hexplorer/cli/output_file.hpp"

int main(int argc, char** argv) {
  if (argc < 3) return 2;
  hexplorer::cli::OutputFile out;
  std::string why;
  const std::string path = std::string(argv[2]) + "/cli.txt";
  if (!out.open(path, "--out", &why) || !out.write("cli\n", &why) || !out.commit(&why)) {
    std::fprintf(stderr, "%s\n", why.c_str());
    return 1;
  }
  std::printf("cli ok: %s\n", path.c_str());
  return 0;
}
