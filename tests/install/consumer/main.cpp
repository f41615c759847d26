// A downstream program built against the installed package.
#include <romrl.hpp>

#include <cstdio>

int main() {
  std::printf("romrl %s\n", romrl::kVersionString);
  return romrl::kVersionMajor == ROMRL_VERSION_MAJOR ? 0 : 1;
}
