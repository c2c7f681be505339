// Differential: incremental scoring against full evaluation (framework/objective/objective.h).
// The input is a program (tests/support/incremental_program.cpp): the image size and guide, a
// starting pattern, then change sets, each scored from its instances and by a full evaluation of
// the changed pattern; any difference is a finding, as is a moved state that differs from one
// built from scratch. Instances come from the bytes as they are (any centre, scale, rotation,
// shape of every fill path: convex loops, outlines with holes, self-overlapping flat meshes, a
// 3D mesh), so overlaps, instances leaving the frame and removing the last instance are all
// reachable. Both incremental objectives: the guide's bytes pick mean_abs or density and its sigma.
#include "fuzz/fuzz_common.h"
#include "tests/support/incremental_program.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return lp::fuzz::run([&] {
    const std::string differs = lp::test::run_incremental_program(data, size);
    if (!differs.empty()) lp::fuzz::unexpected_exception("incremental != full", differs.c_str());
  });
}
