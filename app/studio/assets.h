#pragma once
// The page's files (app/studio/web/), embedded in the binary at build time by
// cmake/embed_assets.cmake, so the studio serves them offline from any folder.
#include <string_view>

namespace lp::studio {

struct Asset {
  std::string_view name;  // "index.html", "studio.js", ...
  std::string_view content_type;
  std::string_view bytes;
};

// nullptr when there is no such file.
const Asset* find_asset(std::string_view name);

}  // namespace lp::studio
