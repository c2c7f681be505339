// Every input a fuzz target found (docs/fuzzing.md), replayed through the same loading code in
// the normal test binary, plus the committed seed corpora: each must load or be refused with an
// lp::InputError, never crash, leak or throw anything else. Findings live in
// tests/data/fuzz/<target>/, seeds in fuzz/corpus/<target>/; a new finding is a new file there
// (and, where the fix promises more than "no crash", a test of its own below).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>

#include "app/jobs/optimize_job.h"
#include "app/studio/raw_request.h"
#include "app/studio/studio.h"
#include "framework/animate/animation_options.h"
#include "framework/animate/frame_options.h"
#include "framework/core/error.h"
#include "framework/core/scene_layers.h"
#include "framework/optimize/config.h"
#include "framework/post/blur.h"
#include "framework/core/json_reader.h"
#include "framework/image/guide.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/pattern/pattern_io.h"
#include "framework/render/frame_renderer.h"
#include "framework/render/raster.h"
#include "framework/render/shape_loader.h"
#include "framework/shape/assimp_loader.h"
#include "fuzz/json_walk.h"
#include "framework/shape/gltf_loader.h"
#include "fuzz/assimp_input.h"
#include "framework/shape/shape.h"
#include "tests/support/incremental_program.h"
#include "tests/support/studio_wire.h"
#include "tests/support/image_fixtures.h"
#include "tests/support/job_sinks.h"
#include "strategies/registry.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// What each fuzz target does with its bytes, without the fuzzer's speed caps where they do not
// matter (fuzz/<target>_fuzzer.cpp has the full story). Throws what the project code throws.
void replay_guide(const std::string& bytes, const std::string& ext) {
  GuideOptions options;
  options.max_side = 1024;
  for (const GuideChannel c : {GuideChannel::Luminance, GuideChannel::Alpha}) {
    options.channel = c;
    try {
      const Image g = decode_guide(bytes, "regression" + ext, options);
      ASSERT_EQ(g.data.size(), g.pixel_count());
      for (float v : g.data) ASSERT_TRUE(v >= 0.0f && v <= 1.0f);
    } catch (const InputError&) {
    }
  }
}

void replay_gltf(const std::string& bytes, const std::string& name) {
  test::TempDir dir;
  GltfLimits limits;
  limits.max_file_bytes = 1 << 20;
  limits.max_triangles = 100'000;
  GltfMesh g = load_gltf_bytes(bytes, name, dir.path(), limits);
  (void)make_shape(name, std::move(g.mesh));
}

// fuzz/assimp_fuzzer.cpp: the first byte picks the format; the folder holds the target's a.mtl.
void replay_assimp(const std::string& input) {
  test::TempDir dir;
  test::write_text(dir / "a.mtl", "newmtl m\nKd 1 1 1\nmap_Kd leaf.png\n");
  const auto [name, bytes] = fuzz::assimp_input(input);
  AssimpLimits limits;
  limits.max_file_bytes = 1 << 20;
  limits.max_triangles = 100'000;
  limits.max_nodes = 10'000;
  limits.max_seconds = 5;  // a mutated PLY looped for good inside assimp
  AssimpMesh a = load_assimp_bytes(bytes, name, dir.path(), limits);
  (void)make_shape(name, std::move(a.mesh));
}

void replay_pattern(const std::string& bytes) {
  test::TempDir dir;
  Pattern p = pattern_from_json(parse_json_text(bytes, "regression.json"), "regression.json", dir.path());
  p.width = std::min(p.width, 64);
  p.height = std::min(p.height, 64);
  if (p.instances.size() > 64) p.instances.resize(64);
  ShapeSet shapes;
  // Non-builtin specs would name files that do not exist; the fuzz target turns their names into
  // meshes, which the regression inputs that need it do the same way.
  for (const auto& spec : p.shapes)
    shapes.push_back(spec.rfind("builtin:", 0) == 0 ? load_shape(spec) : load_shape("builtin:triangle"));
  RasterScratch rs;
  for (const auto& inst : p.instances)
    rasterize_instance(*shapes.at(inst.shape), inst, p.width, p.height, rs, [&](int y, int x0, int x1) {
      ASSERT_TRUE(y >= 0 && y < p.height && x0 >= 0 && x1 <= p.width && x0 < x1);
    });
  const MeanAbsDifference objective(Image(p.width, p.height, 1, 0.5f), shapes);
  const double z = objective.evaluate(p);
  EXPECT_TRUE(z >= 0.0 && z <= 1.0);
  FrameRenderer renderer;
  Image frame;
  renderer.render(p, shapes, FrameStyle{}, frame);
}

void replay_json(const std::string& bytes) { fuzz::walk_json(parse_json_text(bytes, "regression.json")); }

// fuzz/config_fuzzer.cpp: every reader a config's layers go through.
void replay_config(const std::string& bytes) {
  const Json doc = parse_json_text(bytes, "regression.json");
  if (!doc.is_object()) return;
  const fs::path base = "/nonexistent-lightplan-regression";
  for (const LayerConfig& layer : expand_layers(doc, "regression.json")) {
    const RunConfig cfg = read_run_config(layer.doc, layer.source, base);
    (void)make_pipeline(cfg.strategy, layer.source, "/strategy");
    ObjectReader root(layer.doc, layer.source, "");
    (void)parse_animation_options(root.find("animation"), layer.source, cfg.seed);
    (void)parse_frame_options(root.find("frames"), layer.source);
    if (const Json* b = root.find("blur"); b && !b->is_null())
      (void)parse_blur_options(*b, layer.source, "/blur", base);
  }
}

// fuzz/studio_fuzzer.cpp: the studio's router and API over a workspace with a guide and a run
// file, starting no jobs; any answer but a 2xx or a 4xx with a JSON error is a failure.
void replay_studio(const std::string& bytes) {
  static test::TempDir dir;
  static studio::Studio* s = [] {
    fs::create_directories(dir / "guides");
    fs::copy_file(test::source_dir() / "experiments/assets/strokes.png", dir / "guides/strokes.png");
    const Json config = {{"guide", "guides/strokes.png"},
                         {"size", {32, 24}},
                         {"threads", 1},
                         {"stop", {{"max_seconds", 0}, {"max_iterations", 3}}},
                         {"track", {{"preview", false}}}};
    jobs::PreparedOptimize job =
        jobs::prepare_optimize({config, dir / "config", dir / "run.h5", test::ignore_warnings, true});
    jobs::OptimizeHooks quiet;
    quiet.quiet = true;
    jobs::run_optimize(job, quiet);
    studio::StudioOptions o;
    o.workspace = dir.path();
    o.max_running = 0;
    return new studio::Studio(o);
  }();
  if (bytes.rfind(test::kWirePrefix, 0) == 0) {
    EXPECT_EQ(test::check_studio_wire(*s, bytes.substr(sizeof test::kWirePrefix - 1)), "");
    return;
  }
  const studio::ApiResponse out = s->handle(studio::parse_raw_request(bytes));
  EXPECT_GE(out.status, 200);
  EXPECT_LT(out.status, 500) << out.body;
  if (out.status >= 400) {
    EXPECT_TRUE(Json::parse(out.body).contains("error")) << out.body;
  }
}

const std::map<std::string, std::function<void(const std::string&)>>& replayers() {
  static const std::map<std::string, std::function<void(const std::string&)>> m = {
      {"guide_png", [](const std::string& b) { replay_guide(b, ".png"); }},
      {"guide_jpeg", [](const std::string& b) { replay_guide(b, ".jpg"); }},
      {"guide_tiff", [](const std::string& b) { replay_guide(b, ".tif"); }},
      {"guide_exr", [](const std::string& b) { replay_guide(b, ".exr"); }},
      {"gltf", [](const std::string& b) { replay_gltf(b, "regression.gltf"); }},
      {"glb", [](const std::string& b) { replay_gltf(b, "regression.glb"); }},
      {"assimp", replay_assimp},
      {"pattern", replay_pattern},
      {"json", replay_json},
      {"config", replay_config},
      {"studio", replay_studio},
      {"incremental",
       [](const std::string& b) {
         EXPECT_EQ(test::run_incremental_program(reinterpret_cast<const std::uint8_t*>(b.data()), b.size()), "");
       }},
  };
  return m;
}

// Replays every file under <root>/<target>/ for every known target; returns how many ran.
int replay_folder(const fs::path& root) {
  int n = 0;
  if (!fs::is_directory(root)) return 0;
  for (const auto& target : fs::directory_iterator(root)) {
    if (!target.is_directory()) continue;
    const std::string name = target.path().filename().string();
    const auto it = replayers().find(name);
    EXPECT_NE(it, replayers().end()) << root << ": no replayer for the folder '" << name << "'";
    if (it == replayers().end()) continue;
    for (const auto& f : fs::directory_iterator(target.path())) {
      SCOPED_TRACE(f.path().string());
      try {
        it->second(test::read_bytes(f.path()));
      } catch (const InputError&) {
        // refused as promised
      } catch (const std::exception& e) {
        ADD_FAILURE() << "exception other than InputError: " << e.what();
      }
      ++n;
    }
  }
  return n;
}

TEST(FuzzRegressions, EveryFindingLoadsOrIsRefusedWithAnInputError) {
  EXPECT_GT(replay_folder(test::source_dir() / "tests" / "data" / "fuzz"), 0);
}

TEST(FuzzRegressions, EverySeedLoadsOrIsRefusedWithAnInputError) {
  EXPECT_GT(replay_folder(test::source_dir() / "fuzz" / "corpus"), 0);
}

// Finding 1 (json, seconds into the first run): nlohmann reports a number too large for a double
// as out_of_range.406, not parse_error, so it escaped parse_json_text as an internal error
// (exit 1) instead of a clear input error (exit 2).
TEST(FuzzRegressions, NumberOverflowIsAnInputError) {
  for (const char* text : {"[1e400]", "{\"scale\": -1e99999}", "1E+309"}) {
    SCOPED_TRACE(text);
    try {
      (void)parse_json_text(text, "cfg.json");
      ADD_FAILURE() << "parsed";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("cfg.json: malformed JSON: number overflow parsing"));
      EXPECT_THAT(e.what(), HasSubstr("must fit in a double"));
    }
  }
  const std::string found = test::read_bytes(test::source_dir() / "tests/data/fuzz/json/number-overflow-1e400.json");
  EXPECT_THROW((void)parse_json_text(found, "found.json"), InputError);
}

// Finding 2 (guide_exr, seconds into the first run): a 28-byte EXR whose "capDate" attribute
// declares 0x76000013 bytes made OpenEXR 3.1 allocate ~2 GB before failing to read them (libFuzzer:
// out-of-memory). framework/image now walks EXR header attributes first and refuses any that is
// larger than the rest of the file, from memory and from files alike.
TEST(FuzzRegressions, ExrAttributeLargerThanTheFileIsRefusedBeforeOpenExrAllocates) {
  const std::string found = test::read_bytes(test::source_dir() / "tests/data/fuzz/guide_exr/attribute-size-2gb.exr");
  try {
    (void)decode_guide(found, "found.exr");
    ADD_FAILURE() << "decoded";
  } catch (const InputError& e) {
    EXPECT_THAT(
        e.what(),
        HasSubstr("found.exr: cannot read as an image: EXR header attribute \"capDate\" declares 1979711507 bytes"));
  }
  test::TempDir dir;
  test::write_bytes(dir / "found.exr", found);
  try {
    (void)load_guide_native(dir / "found.exr");
    ADD_FAILURE() << "decoded";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("EXR header attribute \"capDate\" declares 1979711507 bytes"));
  }
}

// The same walk holds the EXR dataWindow to the guide's max_side before OpenEXR sizes its chunk
// table from it; a good EXR still loads.
TEST(FuzzRegressions, ExrDataWindowIsCappedBeforeOpening) {
  test::TempDir dir;
  test::write_pixels(dir / "g.exr", 6, 4, 1, std::vector<float>(24, 0.25f), OIIO::TypeHalf);
  const std::string good = test::read_bytes(dir / "g.exr");
  EXPECT_EQ(decode_guide(good, "g.exr").width, 6);
  GuideOptions small;
  small.max_side = 5;
  try {
    (void)decode_guide(good, "g.exr", small);
    ADD_FAILURE() << "decoded";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("g.exr: is 6x4 pixels (EXR dataWindow), larger than the limit of 5 pixels per side"));
  }
  // A truncated good file: its attributes run past the end and are refused by the size check or
  // left to OpenEXR, never a crash.
  for (std::size_t n = 1; n < good.size(); n += 7)
    EXPECT_THROW((void)decode_guide(good.substr(0, n), "t.exr"), InputError) << n;
}

// Finding 3 (json, the 2026-12-24 CI run): quoting a long string value in an error cut it at a
// byte count, which split a multi-byte UTF-8 character; nlohmann refused to dump the half
// character (type_error.316) and that escaped as an internal error instead of the input error.
// An excerpt is cut at a character boundary, so what it quotes is always valid UTF-8.
TEST(FuzzRegressions, AnExcerptNeverSplitsAUtf8Character) {
  const std::string smile = "\xF0\x9F\x98\x80";
  for (std::size_t n = 0; n < 80; ++n) {
    SCOPED_TRACE(n);
    const std::string text = std::string(n, 'e') + smile + "tail";
    for (const Json& v : {Json(text), Json::array({text}), Json{{text, 1}}, Json{{"k", text}}}) {
      std::string quoted;
      ASSERT_NO_THROW(quoted = json_excerpt(v));
      EXPECT_LE(quoted.size(), 60u);
      EXPECT_NO_THROW((void)Json(quoted).dump());  // nlohmann's dump checks the UTF-8
    }
  }
  const std::string found = test::read_bytes(test::source_dir() / "tests/data/fuzz/json/excerpt-splits-an-emoji.json");
  const Json doc = parse_json_text(found, "found.json");
  EXPECT_NO_THROW((void)Json(json_excerpt(doc)).dump());
}

}  // namespace
}  // namespace lp
