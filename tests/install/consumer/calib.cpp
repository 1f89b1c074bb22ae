// hexplorer::calib: parses a two-row open-loop joint run.
#include <cstdio>

#include "hexplorer/calib/logs.hpp"

int main() {
  const auto run = hexplorer::calib::parse_joint_run_csv("t,leg,pwm,count,joint\n0,2,0.5,0,L1\n0.01,2,0.5,37,L1\n",
                                                        "inline.csv");
  if (!run.ok()) {
    std::fprintf(stderr, "%s\n", run.error.message().c_str());
    return 1;
  }
  std::printf("calib ok: %zu samples, the last count %lld\n", run.samples->size(),
              static_cast<long long>(run.samples->back().count));
  return 0;
}
