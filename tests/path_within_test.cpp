// framework/core/path_within.h: element by element, not a string prefix.
#include <gtest/gtest.h>

#include "framework/core/path_within.h"

namespace lp {
namespace {

TEST(PathWithin, ComparesWholeElements) {
  EXPECT_TRUE(path_within("/w/runs", "/w/runs"));
  EXPECT_TRUE(path_within("/w/runs", "/w/runs/a/b.h5"));
  EXPECT_FALSE(path_within("/w/runs", "/w/runsx/b.h5"));  // a string prefix, not a folder
  EXPECT_FALSE(path_within("/w/runs", "/w"));
  EXPECT_FALSE(path_within("/w/runs", "/v/runs/b.h5"));
}

}  // namespace
}  // namespace lp
