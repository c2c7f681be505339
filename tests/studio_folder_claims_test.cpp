// Folders a studio request made for its outputs are taken back when the request is refused
// (MadeFolders), but never from under another request that placed an output in them meanwhile:
// its job writes there later, after the refused one's clean-up. Driven through the workspace
// directly, in the order two concurrent requests can interleave.
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>

#include "app/studio/workspace.h"
#include "support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using studio::MadeFolders;
using studio::Workspace;

struct ClaimsWorkspace {
  test::TempDir dir;
  fs::path root = dir / "ws";
  std::optional<Workspace> ws;
  ClaimsWorkspace() {
    fs::create_directories(root);
    ws.emplace(root);
  }
};

TEST(StudioFolderClaims, ARefusedRequestLeavesAFolderAnotherRequestPlacedItsOutputIn) {
  ClaimsWorkspace w;
  std::optional<MadeFolders> refused(std::in_place), taken(std::in_place);
  w.ws->output("new/deep/a.h5", true, &*refused);  // makes new and new/deep
  w.ws->output("new/deep/b.h5", true, &*taken);    // finds them made
  taken->keep();                                   // its job starts, and writes later
  refused.reset();                                 // the first request is refused
  EXPECT_TRUE(fs::is_directory(w.root / "new/deep"));
}

TEST(StudioFolderClaims, AnOutputPlacedWithoutMakingFoldersClaimsThemToo) {
  ClaimsWorkspace w;
  std::optional<MadeFolders> refused(std::in_place);
  w.ws->output("new/a.h5", true, &*refused);
  w.ws->output("new/b.png");  // a render into the folder that now exists
  refused.reset();
  EXPECT_TRUE(fs::is_directory(w.root / "new"));
}

TEST(StudioFolderClaims, ARefusedRequestTakesBackWhatOnlyItUsed) {
  ClaimsWorkspace w;
  {
    MadeFolders refused;
    w.ws->output("new/deep/a.h5", true, &refused);
    w.ws->output("new/deep/b.mp4", true, &refused);  // its own second output, in its own folders
    w.ws->output_folder("new/frames", &refused);
  }
  EXPECT_FALSE(fs::exists(w.root / "new"));
  // A folder another request uses keeps only that folder and its parents.
  std::optional<MadeFolders> refused(std::in_place);
  w.ws->output("a/b/x.h5", true, &*refused);
  w.ws->output_folder("a/c", &*refused);
  w.ws->output("a/b/y.h5");
  refused.reset();
  EXPECT_TRUE(fs::is_directory(w.root / "a/b"));
  EXPECT_FALSE(fs::exists(w.root / "a/c"));
}

}  // namespace
}  // namespace lp
