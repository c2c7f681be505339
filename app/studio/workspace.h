#pragma once
// The studio's folder: every path the API takes is relative to it and must stay inside it.
// A path is refused (ApiError 400/403/404) when it is empty, absolute, has a ".." component or a
// NUL, or when its real path (symlinks resolved) leaves the workspace's real path; an output
// path's folder must exist inside the workspace and the name itself must not be a symlink.
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace lp::studio {

// The folders some request placed an output in, other than the request that made them: the
// workspace's record, shared by concurrent requests (the studio serves several at once).
struct FolderUse {
  std::mutex mutex;
  std::set<std::filesystem::path> used;
};

// The folders a request made for its outputs, removed again (deepest first, each only if still
// empty) unless kept: a request refused after its paths were placed, by the objective or the
// memory budget, leaves the workspace as it found it. Never a folder another request placed an
// output in meanwhile: that request's job writes there after this one is gone.
class MadeFolders {
 public:
  MadeFolders() = default;
  ~MadeFolders();
  MadeFolders(const MadeFolders&) = delete;
  MadeFolders& operator=(const MadeFolders&) = delete;
  void keep() { folders_.clear(); }  // the request was taken: its job writes into them

 private:
  friend class Workspace;
  bool made(const std::filesystem::path& folder) const;
  std::vector<std::filesystem::path> folders_;
  std::shared_ptr<FolderUse> use_;  // set with the first folder made
};

class Workspace {
 public:
  explicit Workspace(const std::filesystem::path& root);  // must be an existing folder

  const std::filesystem::path& root() const { return root_; }
  // An existing file (or folder, with `folder`) inside the workspace.
  std::filesystem::path existing(const std::string& relative, bool folder = false) const;
  // A file to write: its folder must exist (created if `make_folders`, each one made added to
  // `made`) inside the workspace.
  std::filesystem::path output(const std::string& relative, bool make_folders = false,
                               MadeFolders* made = nullptr) const;
  // An output folder, made (each level checked) if missing.
  std::filesystem::path output_folder(const std::string& relative, MadeFolders* made = nullptr) const;
  // Whether an absolute path (a config's resolved guide or shape) lies inside the workspace.
  bool contains(const std::filesystem::path& absolute) const;
  // `absolute` as the page names it, relative to the root.
  std::string relative(const std::filesystem::path& absolute) const;
  // The message with the root's prefix taken out of the paths it names.
  std::string strip(const std::string& message) const;

 private:
  std::filesystem::path checked(const std::string& relative) const;  // lexical checks only
  // output(), with `shown` as the name in its messages.
  std::filesystem::path placed(const std::string& relative, bool make_folders, const std::string& shown,
                               MadeFolders* made) const;
  std::filesystem::path root_;  // canonical
  std::shared_ptr<FolderUse> use_ = std::make_shared<FolderUse>();
};

}  // namespace lp::studio
