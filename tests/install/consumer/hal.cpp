// hexplorer::hal (header-only): the HAL clock's units.
#include <chrono>
#include <cstdio>

#include "hexplorer/hal/clock.hpp"

int main() {
  const double s = hexplorer::hal::to_seconds(hexplorer::hal::Duration(std::chrono::milliseconds(10)));
  if (s != 0.01) return 1;
  std::printf("hal ok: a 10 ms period is %.3f s\n", s);
  return 0;
}
