#pragma once
// Facts about a run that go into its run file's root attributes.
#include <filesystem>
#include <string>

namespace lp {

std::string utc_now_iso8601();  // "2024-05-01T12:34:56Z"
std::string host_name();
// "<utc yyyymmddThhmmssZ>-<host>-<pid>": unique enough to tell runs apart, never used as randomness.
std::string make_run_id();
// SHA-1 of a file's bytes in hex (checkable with sha1sum); "" if it cannot be read.
std::string file_sha1(const std::filesystem::path& path);
// "hdf5 1.10.8; tbb 2021.8; openimageio 2.4.7; nlohmann_json 3.11.2; compiler ..."
std::string library_versions();

}  // namespace lp
