// Writes workload W1 (benchmarks/workloads.h) for benchmarks/bench_python.py, so the Python
// module is timed on the very data the C++ benchmarks use:
//   lightplan_w1_export DIR   ->  DIR/w1.pattern.json, DIR/w1.guide.npy (float32, exact),
//                                 DIR/w1.guide.exr (for runs, which read guides from files)
#include <cstdio>
#include <fstream>
#include <string>

#include "benchmarks/workloads.h"
#include "framework/image/image_io.h"
#include "framework/pattern/pattern_io.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: lightplan_w1_export DIR\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  const lp::bench::Workload w = lp::bench::w1();
  lp::save_pattern(dir / "w1.pattern.json", w.pattern);
  lp::write_image(dir / "w1.guide.exr", w.guide, lp::ColourSpace::Linear);
  // NumPy's .npy format, version 1.0: magic, header length, a padded dict, then the raw values.
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(w.guide.height) + ", " +
                       std::to_string(w.guide.width) + "), }";
  header.append(64 - (10 + header.size() + 1) % 64, ' ');
  header += '\n';
  std::ofstream out(dir / "w1.guide.npy", std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  const unsigned short len = static_cast<unsigned short>(header.size());
  out.put(static_cast<char>(len & 0xff)).put(static_cast<char>(len >> 8));
  out << header;
  out.write(reinterpret_cast<const char*>(w.guide.data.data()),
            static_cast<std::streamsize>(w.guide.data.size() * sizeof(float)));
  return out ? 0 : 1;
}
