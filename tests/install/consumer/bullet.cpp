// hexplorer::bullet: the Bullet world of the installed robot on a braked plant, 100 steps.
// (A robot model comes from the description loader: hexplorer::description is linked too.)
#include <cstdio>
#include <string>

#include "hexplorer/bullet/bullet_world.hpp"
#include "hexplorer/description/robot_description.hpp"

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const auto loaded = hexplorer::description::load_robot_model(argv[1]);
  if (!loaded.ok()) return 1;
  hexplorer::plant::PlantConfig pc;
  pc.initial_pose = hexplorer::plant::InitialPose::kMiddle;
  std::string why;
  auto plant = hexplorer::plant::Plant::create(*loaded.model, pc, &why);
  if (!plant) return 1;
  auto world = hexplorer::bullet::BulletWorld::create(*loaded.model, *plant, {}, 0.40, &why);
  if (!world) {
    std::fprintf(stderr, "%s\n", why.c_str());
    return 1;
  }
  for (int k = 0; k < 100; ++k) world->step();
  std::printf("bullet ok: %.2f kg, body at height %.3f m\n", world->total_mass(), world->body().p_WB.y());
  return 0;
}
