#pragma once
// HDF5 1.10 reads a variable-length string (every string attribute of a run file) from a "global
// heap collection" without checking it: one flipped byte in an object's size or index there and
// every reader segfaults inside H5Aread. So open_reader() checks each collection of a file first,
// as the format describes it (a "GCOL" signature, version 1, its size, then objects of a 16-byte
// header and 8-aligned data, ending in the free-space object 0), and refuses one that does not
// hold together. The "problem" is "" for a file whose collections are all whole. Not seen: a flip
// of a size's lowest byte that makes an object swallow the next ones exactly (the walk still holds
// together; the swallowed indices are then missing, which freed objects also leave).
#include <filesystem>
#include <string>
#include <string_view>

namespace lp::h5 {

// The first damaged collection of the file's bytes, as "a global heap at byte N: what"; "".
std::string global_heap_problem_in(std::string_view bytes);
// The same for a file (mapped, not copied); "" also when it cannot be mapped (HDF5 will say).
std::string global_heap_problem(const std::filesystem::path& path);

}  // namespace lp::h5
