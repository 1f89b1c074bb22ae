// hexplorer::gait: the gait builder's option names (compiled part).
#include <cstdio>

#include "hexplorer/gait/gait_builder.hpp"

int main() {
  hexplorer::gait::MarginMethod m{};
  if (!hexplorer::gait::parse_margin_method(hexplorer::gait::margin_method_name(m), m)) return 1;
  std::printf("gait ok: margin method %s\n", hexplorer::gait::margin_method_name(m));
  return 0;
}
