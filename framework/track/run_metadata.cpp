#include "framework/track/run_metadata.h"

#include <hdf5.h>
#include <unistd.h>

#include <OpenImageIO/hash.h>
#include <OpenImageIO/oiioversion.h>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <oneapi/tbb/version.h>
#include <vector>

namespace lp {

namespace {
std::string utc_format(const char* format) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, format, &tm);
  return buf;
}
}  // namespace

std::string utc_now_iso8601() { return utc_format("%Y-%m-%dT%H:%M:%SZ"); }

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string make_run_id() {
  return utc_format("%Y%m%dT%H%M%SZ") + "-" + host_name() + "-" + std::to_string(::getpid());
}

std::string file_sha1(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  OIIO::SHA1 sha;
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    if (in.gcount() > 0) sha.append(buf.data(), static_cast<std::size_t>(in.gcount()));
  }
  return sha.digest();
}

std::string library_versions() {
  unsigned maj = 0, min = 0, rel = 0;
  H5get_libversion(&maj, &min, &rel);
  std::string s = "hdf5 " + std::to_string(maj) + "." + std::to_string(min) + "." + std::to_string(rel);
  s += "; tbb " TBB_VERSION_STRING;
  s += "; openimageio " OIIO_VERSION_STRING;
  s += "; nlohmann_json " + std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
       std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." + std::to_string(NLOHMANN_JSON_VERSION_PATCH);
  s += "; compiler " __VERSION__;
  return s;
}

}  // namespace lp
