#include "framework/animate/run_input.h"

#include <H5Cpp.h>

#include <fstream>

namespace lp {

bool is_hdf5_file(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  return f.gcount() == 8 && std::string(sig, 8) == "\x89HDF\r\n\x1a\n";
}

std::string run_guide_path(const std::filesystem::path& run) {
  try {
    H5::Exception::dontPrint();
    H5::H5File file(run.string(), H5F_ACC_RDONLY);
    if (!file.attrExists("guide_path")) return "";
    H5::Attribute a = file.openAttribute("guide_path");
    std::string s;
    a.read(a.getStrType(), s);
    return s;
  } catch (const H5::Exception&) {
    return "";  // load_run_pattern has already said what is wrong with the file
  }
}

}  // namespace lp
