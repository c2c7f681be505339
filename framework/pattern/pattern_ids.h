#pragma once
// The identity fields of a pattern file (version 2, docs/pattern-format.md): each instance's
// "id" and the stored motion "groups". Shared by the pattern file and the run file's readers so
// both check them alike and name the field that is wrong.
#include <cstddef>
#include <string>
#include <vector>

#include "framework/core/json_reader.h"
#include "framework/pattern/pattern.h"

namespace lp {

// As many centres as animation.groups allows.
inline constexpr std::size_t kMaxMotionGroups = 10000;

// One id: a JSON integer in [0, kMaxInstanceId] (a float, even 3.0, is refused: ids are counted,
// not measured). Fails naming `pointer`.
std::uint64_t read_instance_id(const Json& v, const std::string& source, const std::string& pointer);

// Every instance has an id or none does, and no two are equal: one line naming the first
// offender ("/instances/4/id = 7: duplicate of /instances/1/id"). `given[i]` says whether
// instance i had one. Sets has_ids when they all did.
void check_instance_ids(Pattern& p, const std::vector<char>& given, const std::string& source);

// {"fuzzifier": m, "centres": [[x, y], ...]} at `pointer`; fails on anything else.
MotionGroups read_motion_groups(const Json& v, const std::string& source, const std::string& pointer);
Json motion_groups_to_json(const MotionGroups& g);

}  // namespace lp
