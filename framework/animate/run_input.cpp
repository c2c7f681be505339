#include "framework/animate/run_input.h"

#include <fstream>

namespace lp {

bool is_hdf5_file(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  return f.gcount() == 8 && std::string(sig, 8) == "\x89HDF\r\n\x1a\n";
}

}  // namespace lp
