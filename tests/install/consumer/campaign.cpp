// hexplorer::campaign: reads a manifest line and makes the hexplorer-sim command line of it.
#include <cstdio>
#include <string>

#include "hexplorer/campaign/command_line.hpp"
#include "hexplorer/campaign/manifest.hpp"

int main(int argc, char** argv) {
  if (argc < 3) return 2;
  const std::string line =
      R"({"id":"r1","backend":"kinematic","duration":2,"start":"bring-up","commands":{"vx":0.01,"vz":0,"wy":0,"heave":0},"world":{},"faults":[],"seed":1})";
  hexplorer::campaign::Run run;
  std::string why;
  if (!hexplorer::campaign::parse_run(line, run, &why)) {
    std::fprintf(stderr, "%s\n", why.c_str());
    return 1;
  }
  const std::string cmd = hexplorer::campaign::shell_line("hexplorer-sim", hexplorer::campaign::sim_arguments(run, false));
  std::printf("campaign ok: %s\n", cmd.c_str());
  return 0;
}
