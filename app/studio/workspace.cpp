#include "app/studio/workspace.h"

#include "app/studio/api_error.h"
#include "framework/core/error.h"
#include "framework/core/path_within.h"

namespace lp::studio {

namespace fs = std::filesystem;

Workspace::Workspace(const fs::path& root) {
  std::error_code ec;
  root_ = fs::canonical(root, ec);
  if (ec || !fs::is_directory(root_)) fail_input(root.string(), "the workspace must be an existing folder");
}

fs::path Workspace::checked(const std::string& relative) const {
  if (relative.empty()) refuse(400, "empty path");
  if (relative.size() > 1024) refuse(400, "path longer than 1024 characters");
  if (relative.find('\0') != std::string::npos) refuse(400, "path with a NUL character");
  if (relative.front() == '/' || relative.front() == '\\') refuse(403, relative + ": absolute paths are refused");
  const fs::path p(relative);
  for (const auto& part : p)
    if (part == "..") refuse(403, relative + ": '..' is refused (paths stay in the workspace)");
  return root_ / p.lexically_normal();
}

fs::path Workspace::existing(const std::string& relative, bool folder) const {
  const fs::path p = checked(relative);
  std::error_code ec;
  const fs::path real = fs::canonical(p, ec);
  if (ec) refuse(404, relative + ": no such file in the workspace");
  if (!path_within(root_, real)) refuse(403, relative + ": leads out of the workspace");
  if (folder ? !fs::is_directory(real, ec) : !fs::is_regular_file(real, ec))
    refuse(400, relative + (folder ? ": not a folder" : ": not a file"));
  return real;
}

MadeFolders::~MadeFolders() {
  if (folders_.empty()) return;
  const std::lock_guard<std::mutex> lock(use_->mutex);
  std::error_code ec;
  for (auto it = folders_.rbegin(); it != folders_.rend(); ++it)
    if (!use_->used.count(*it) && fs::is_empty(*it, ec) && !ec) fs::remove(*it, ec);
}

bool MadeFolders::made(const fs::path& folder) const {
  for (const fs::path& f : folders_)
    if (f == folder) return true;
  return false;
}

fs::path Workspace::output(const std::string& relative, bool make_folders, MadeFolders* made) const {
  return placed(relative, make_folders, relative, made);
}

fs::path Workspace::output_folder(const std::string& relative, MadeFolders* made) const {
  // The checks of a file inside it, which make and check every level of the folder; messages
  // name the folder as given, not the placeholder file.
  return placed(relative + "/.folder", true, relative, made).parent_path();
}

fs::path Workspace::placed(const std::string& relative, bool make_folders, const std::string& shown,
                           MadeFolders* made) const {
  fs::path p = checked(relative);
  if (p.filename().empty() || p == root_) refuse(400, shown + ": expected a file name");
  std::error_code ec;
  fs::path parent = p.parent_path();
  // Made and marked used under one lock, so a refused request's clean-up sees every use before
  // it removes a folder, or removes it before the walk (which then makes it again).
  const std::lock_guard<std::mutex> lock(use_->mutex);
  fs::path at = root_;
  for (const auto& part : parent.lexically_relative(root_)) {
    if (part == ".") continue;
    at /= part;
    // Folders are made one at a time, each checked, so a symlinked folder cannot lead the rest out.
    if (make_folders) {
      if (!fs::exists(fs::symlink_status(at, ec)) && fs::create_directory(at, ec)) {
        use_->used.erase(at);  // new: no other request has it
        if (made) made->folders_.push_back(at), made->use_ = use_;
      }
      const fs::path real = fs::canonical(at, ec);
      if (ec || !path_within(root_, real)) refuse(403, shown + ": leads out of the workspace");
      if (!fs::is_directory(real)) refuse(400, shown + ": " + this->relative(at) + " is a file, not a folder");
    }
    if (!made || !made->made(at)) use_->used.insert(at);
  }
  const fs::path real_parent = fs::canonical(parent, ec);
  if (ec) refuse(404, shown + ": its folder does not exist in the workspace");
  if (!path_within(root_, real_parent)) refuse(403, shown + ": leads out of the workspace");
  const fs::path out = real_parent / p.filename();
  if (fs::is_symlink(fs::symlink_status(out, ec))) refuse(403, shown + ": is a symlink (refused as an output)");
  if (fs::is_directory(out, ec)) refuse(400, shown + ": is a folder, expected a file name");
  return out;
}

bool Workspace::contains(const fs::path& absolute) const {
  std::error_code ec;
  const fs::path real = fs::weakly_canonical(absolute, ec);
  return !ec && path_within(root_, real);
}

std::string Workspace::relative(const fs::path& absolute) const {
  return absolute.lexically_relative(root_).generic_string();
}

std::string Workspace::strip(const std::string& message) const {
  std::string s = message;
  const std::string prefix = root_.string() + "/";
  for (std::size_t at; (at = s.find(prefix)) != std::string::npos;) s.erase(at, prefix.size());
  return s;
}

}  // namespace lp::studio
