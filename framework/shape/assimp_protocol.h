#pragma once
// What the program and its importer process (lightplan-import: app/import_main.cpp,
// framework/shape/assimp_helper.cpp) say to each other. Both go through memory files (memfd):
// the request, written by the program before the helper starts, holds the limits, the names and
// the shape file's bytes, and the helper maps it (no copy); the answer, which the helper writes
// and the program reads once the helper has exited, holds the mesh, the message of an error, or
// nothing if the helper died. Binary, native byte order: both ends are built from one tree.
// The answer is untrusted: the helper ran assimp on a hostile file, so read_answer checks it as
// it would a file (sizes against the limits and the memory budget, finite positions, indices).
#include <cstdint>
#include <string>
#include <string_view>

#include "framework/shape/assimp_loader.h"

namespace lp::assimp_detail {

inline constexpr std::uint64_t kImportMagic = 0x74726f706d69706cull;  // "lpimport"
// Bumped whenever either layout changes: an installed helper from another build is refused.
inline constexpr std::uint32_t kImportVersion = 1;
// The helper's descriptors for the request and the answer, and the one argument it accepts
// (so that someone running it by hand is told what it is).
inline constexpr int kRequestFd = 3;
inline constexpr int kAnswerFd = 4;
inline constexpr const char* kHelperArgument = "--lightplan-import-request-on-fd-3";

struct ImportRequest {
  std::string name;      // the shape as the user named it, for messages
  std::string base_dir;  // the folder the files it names are read from
  AssimpLimits limits;
  std::uint64_t memory_budget = 0;  // the helper's data limit is its own size plus this
  std::int64_t parent = 0;          // the program's pid: the helper ends if its parent is gone
};

// Answer kinds, the byte after the magic and version.
enum : char {
  kAnswerMesh = 'M',
  kAnswerInputError = 'E',  // the message is the whole InputError line
  kAnswerOutOfMemory = 'O',
  kAnswerFailure = 'F',     // another exception: its what()
  kAnswerBadRequest = 'V',  // a request of another version, or malformed
};

// Writes the request to `fd` (a fresh memfd): header, then `bytes`, the shape file.
void write_request(int fd, const ImportRequest& r, std::string_view bytes);
// Parses a request mapped at `buf`; false if it is malformed or of another version. `bytes`
// points into `buf`.
bool parse_request(std::string_view buf, ImportRequest& r, std::string_view& bytes);

void write_mesh_answer(int fd, const AssimpMesh& a);
void write_message_answer(int fd, char kind, std::string_view message);

// The most bytes a mesh answer within `limits` can hold (the helper's file-size limit).
std::uint64_t max_answer_bytes(const AssimpLimits& limits);

// The helper's answer in `fd`, checked: the mesh, or the error it reports, thrown as an
// InputError naming the file (running out of memory too: the file is capped so that reading it
// fits the budget). Anything malformed is an InputError "<name>: the importer's process sent ...";
// an answer of another version a std::runtime_error (an installation from two builds).
AssimpMesh read_answer(int fd, const std::string& name, const AssimpLimits& limits);

}  // namespace lp::assimp_detail
