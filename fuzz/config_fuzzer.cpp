// A whole config as `optimize`, `animate` and `export` read it: strict JSON, the layers'
// expansion (merge patches, seeds, names, scene-wide keys), then for every layer the optimizer's
// root reader, the strategy registry (every strategy's options and validate()), and the
// "animation", "frames" and "blur" readers. Files the config names are never opened here:
// paths resolve against a folder that does not exist, and filter images are read only when a
// blur is built for a frame size.
#include "framework/animate/animation_options.h"
#include "framework/animate/frame_options.h"
#include "framework/core/json_reader.h"
#include "framework/core/scene_layers.h"
#include "framework/optimize/config.h"
#include "framework/post/blur.h"
#include "fuzz/fuzz_common.h"
#include "strategies/registry.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return lp::fuzz::run([&] {
    const lp::Json doc = lp::parse_json_text(lp::fuzz::bytes(data, size), "fuzz.json");
    if (!doc.is_object()) return;
    const std::filesystem::path base = "/nonexistent-lightplan-fuzz";
    for (const lp::LayerConfig& layer : lp::expand_layers(doc, "fuzz.json")) {
      const lp::RunConfig cfg = lp::read_run_config(layer.doc, layer.source, base);
      (void)lp::make_pipeline(cfg.strategy, layer.source, "/strategy");
      lp::ObjectReader root(layer.doc, layer.source, "");
      const lp::Json* animation = root.find("animation");
      (void)lp::parse_animation_options(animation, layer.source, cfg.seed);
      (void)lp::parse_frame_options(root.find("frames"), layer.source);
      if (const lp::Json* b = root.find("blur"); b && !b->is_null())
        (void)lp::parse_blur_options(*b, layer.source, "/blur", base);
    }
  });
}
