// Loads the installed robot model through the installed tactex::hal.
#include <cstdio>

#include "tactex/hal/hand_description.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  auto hand = tactex::hal::HandDescription::FromUrdfFile(argv[1]);
  std::printf("%s: %d dofs\n", hand->name().c_str(), hand->num_dofs());
  return hand->num_dofs() == 15 ? 0 : 1;
}
