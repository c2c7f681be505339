#pragma once
// A studio over a fresh workspace holding guides/strokes.png, where the studio's API tests start,
// and a POST of a JSON body to it.
#include <filesystem>
#include <memory>
#include <string>

#include "app/studio/studio.h"
#include "tests/support/test_support.h"

namespace lp::test {

struct StudioWorkspace {
  TempDir dir;
  std::filesystem::path ws = dir / "ws";
  std::unique_ptr<studio::Studio> studio;

  // `options`' workspace is set to `ws`.
  explicit StudioWorkspace(studio::StudioOptions options = {}) {
    std::filesystem::create_directories(ws / "guides");
    std::filesystem::copy_file(source_dir() / "experiments/assets/strokes.png", ws / "guides/strokes.png");
    options.workspace = ws;
    studio = std::make_unique<studio::Studio>(options);
  }
  studio::ApiResponse post(const std::string& path, const Json& body) const {
    return studio->handle(studio::ApiRequest{"POST", path, {}, body.dump()});
  }
};

}  // namespace lp::test
