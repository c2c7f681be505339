// lightplan-import: assimp in a process of its own, one shape file per process
// (framework/shape/assimp_helper.h). lightplan and the Python module start it; it is installed
// beside lightplan, where they look for it.
#include "framework/shape/assimp_helper.h"

int main(int argc, char** argv) {
  return lp::assimp_detail::assimp_helper_main(argc, argv, lp::assimp_detail::import_assimp_here);
}
