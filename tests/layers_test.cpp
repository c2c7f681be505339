// Layered scenes (issue #6): how a layer's config is made from the root, how later layers are
// composited, and that a layered animation is what compositing its layers by hand gives.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include "framework/animate/animator.h"
#include "framework/core/error.h"
#include "framework/core/scene_layers.h"
#include "framework/post/composite.h"
#include "framework/render/frame_renderer.h"
#include "framework/render/linear_light.h"
#include "tests/support/random_pattern.h"

namespace lp {
namespace {

using ::testing::HasSubstr;

std::string input_error(const Json& doc) {
  try {
    expand_layers(doc, "c.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LayerConfig, APlainConfigIsOneLayerUnchanged) {
  const Json doc = Json::parse(R"({"seed": 4, "blur": {"distance_px": 100}})");
  const auto layers = expand_layers(doc, "c.json");
  ASSERT_EQ(layers.size(), 1u);
  EXPECT_EQ(layers[0].doc, doc);
  EXPECT_EQ(layers[0].name, "");
  EXPECT_EQ(layers[0].source, "c.json");
}

TEST(LayerConfig, ALayerIsAMergePatchOntoTheRoot) {
  const Json doc = Json::parse(R"({
    "seed": 4, "shapes": ["builtin:leaf"], "stop": {"max_seconds": 5, "max_iterations": 9},
    "blur": {"distance_px": 100, "theta_deg": 0.5},
    "frames": {"palette": ["#ff0000"], "opacity": 0.5, "format": "exr"},
    "layers": [
      {"name": "far", "blur": {"distance_px": 900}, "stop": {"max_seconds": 2}},
      {"blur": null, "shapes": ["builtin:circle"], "frames": {"foreground": "#00ff00"}, "seed": 11}
    ]})");
  const auto layers = expand_layers(doc, "c.json");
  ASSERT_EQ(layers.size(), 2u);
  const Json& far = layers[0].doc;
  EXPECT_EQ(layers[0].name, "far");
  EXPECT_EQ(layers[0].source, "c.json /layers/0");
  EXPECT_FALSE(far.contains("layers"));
  EXPECT_EQ(far["blur"], Json::parse(R"({"distance_px": 900, "theta_deg": 0.5})"));
  EXPECT_EQ(far["stop"], Json::parse(R"({"max_seconds": 2, "max_iterations": 9})"));
  EXPECT_EQ(far["seed"], 4);  // layer 0 keeps the root's seed
  const Json& second = layers[1].doc;
  EXPECT_EQ(layers[1].name, "layer1");
  EXPECT_FALSE(second.contains("blur"));  // null removes
  EXPECT_EQ(second["shapes"], Json::parse(R"(["builtin:circle"])"));
  EXPECT_EQ(second["seed"], 11);
  // A layer's colouring replaces the root's; the rest of the root's frames stays.
  EXPECT_EQ(second["frames"], Json::parse(R"({"foreground": "#00ff00", "opacity": 0.5, "format": "exr"})"));
}

TEST(LayerConfig, ABlurOfTheOtherKindReplacesTheRoots) {
  const Json doc = Json::parse(R"({"blur": {"distance_px": 100, "theta_deg": 0.3, "border": "constant"},
    "layers": [{"blur": {"filter_image": "sun.png"}}, {"blur": {"distance_px": 50}}]})");
  const auto layers = expand_layers(doc, "c.json");
  EXPECT_EQ(layers[0].doc["blur"], Json::parse(R"({"filter_image": "sun.png"})"));
  EXPECT_EQ(layers[1].doc["blur"], Json::parse(R"({"distance_px": 50, "theta_deg": 0.3, "border": "constant"})"));
}

TEST(LayerConfig, LaterLayersGetTheirOwnSeeds) {
  const Json doc =
      Json::parse(R"({"seed": 4, "animation": {"seed": 8}, "layers": [{}, {}, {"animation": {"seed": 3}}]})");
  const auto layers = expand_layers(doc, "c.json");
  EXPECT_EQ(layers[0].doc["seed"], 4);
  EXPECT_EQ(layers[0].doc["animation"]["seed"], 8);
  EXPECT_EQ(layers[1].doc["seed"].get<std::uint64_t>(), derived_layer_seed(4, 1));
  EXPECT_EQ(layers[1].doc["animation"]["seed"].get<std::uint64_t>(), derived_layer_seed(8, 1));
  EXPECT_EQ(layers[2].doc["animation"]["seed"], 3);
  EXPECT_NE(derived_layer_seed(4, 1), derived_layer_seed(4, 2));
  EXPECT_NE(derived_layer_seed(4, 1), 4u);
  EXPECT_LT(derived_layer_seed(~0ULL, 1), 1ULL << 63);  // readers take seeds as signed 64-bit
}

TEST(LayerConfig, BadLayersNameTheField) {
  EXPECT_THAT(input_error(Json::parse(R"({"layers": {}})")),
              HasSubstr("c.json: /layers = {}: must be a list of 1 to 16"));
  EXPECT_THAT(input_error(Json::parse(R"({"layers": []})")), HasSubstr("/layers = []: must be a list"));
  Json many = Json::parse(R"({"layers": []})");
  for (int k = 0; k < 17; ++k) many["layers"].push_back(Json::object());
  EXPECT_THAT(input_error(many), HasSubstr("must be a list of 1 to 16"));
  EXPECT_THAT(input_error(Json::parse(R"({"layers": [3]})")), HasSubstr("/layers/0 = 3: must be an object"));
  EXPECT_THAT(input_error(Json::parse(R"({"layers": [{}, {"colour": 1}]})")),
              HasSubstr("/layers/1/colour: unknown layer key (expected one of: name, guide"));
  EXPECT_THAT(input_error(Json::parse(R"({"layers": [{"size": [4, 4]}]})")),
              HasSubstr("/layers/0/size: is scene-wide; set it at the root"));
  EXPECT_THAT(input_error(Json::parse(R"({"layers": [{"layers": []}]})")),
              HasSubstr("/layers/0/layers: is scene-wide"));
  EXPECT_THAT(input_error(Json::parse(R"({"layers": [{"frames": {"background": "#ffffff"}}]})")),
              HasSubstr("/layers/0/frames/background: is scene-wide; a layer's frames may hold only palette"));
  EXPECT_THAT(input_error(Json::parse(R"({"layers": [{"name": "a b"}]})")),
              HasSubstr("/layers/0/name = \"a b\": must be 1 to 32 characters"));
  EXPECT_THAT(input_error(Json::parse(R"({"layers": [{"name": ""}]})")), HasSubstr("/layers/0/name"));
  EXPECT_THAT(input_error(Json::parse(R"({"layers": [{"name": "x"}, {"name": "x"}]})")),
              HasSubstr("/layers/1/name = \"x\": another layer has this name"));
  EXPECT_THAT(input_error(Json::parse(R"({"layers": [{}, {"name": "layer0"}]})")),
              HasSubstr("another layer has this name"));
}

TEST(Composite, AlphaOverAndPremultipliedMatchHandValues) {
  Image frame(2, 1, 3);
  frame.data = {0.2f, 0.4f, 1.0f, 1.0f, 1.0f, 1.0f};
  Image alpha(2, 1, 1);
  alpha.data = {0.5f, 1.25f};  // a blurred alpha past 1 counts as 1
  composite_alpha_over(frame, alpha, {1.0f, 0.0f, 0.0f});
  EXPECT_THAT(frame.data,
              ::testing::Pointwise(::testing::FloatEq(), std::vector<float>{0.6f, 0.2f, 0.5f, 1.0f, 0.0f, 0.0f}));

  Image f2(1, 1, 3), layer(1, 1, 4);
  f2.data = {0.5f, 0.5f, 0.5f};
  layer.data = {0.1f, 0.2f, 0.6f, 0.75f};
  Image over = f2;
  composite_premultiplied(over, layer, Blend::Over);
  EXPECT_THAT(over.data, ::testing::Pointwise(::testing::FloatEq(), std::vector<float>{0.225f, 0.325f, 0.725f}));
  composite_premultiplied(f2, layer, Blend::Add);  // linear light adds past 1: only 8/16-bit outputs clamp
  EXPECT_THAT(f2.data, ::testing::Pointwise(::testing::FloatEq(), std::vector<float>{0.6f, 0.7f, 1.1f}));
  Image wrong(1, 1, 1);
  EXPECT_THROW(composite_premultiplied(over, wrong, Blend::Over), std::invalid_argument);
}

TEST(Composite, PremultipliedRenderIsTheRenderOnBlackWithTheCoverageAsAlpha) {
  Pattern p = test::random_pattern(96, 64, 30, 5, 14, 21);
  const ShapeSet shapes = test::builtin_shapes();
  for (std::size_t i = 0; i < p.instances.size(); ++i)
    p.instances[i].color = {0.1f * (i % 10), 0.5f, 1.0f - 0.05f * (i % 7)};
  FrameStyle style;
  style.opacity = 0.7f;
  FrameRenderer r;
  Image rgb, rgba, alpha;
  r.render(p, shapes, style, rgb);
  r.render_premultiplied(p, shapes, style, rgba);
  r.coverage(p, shapes, style.subsamples, alpha, style.opacity);
  ASSERT_EQ(rgba.channels, 4);
  for (std::size_t i = 0; i < rgb.pixel_count(); ++i) {
    for (int c = 0; c < 3; ++c) ASSERT_EQ(rgba.data[4 * i + c], rgb.data[3 * i + c]) << i;
    ASSERT_EQ(rgba.data[4 * i + 3], alpha.data[i]) << i;
  }
}

// Over is associative: the second layer composited over the first is the first's instances
// followed by the second's, drawn as one pattern.
TEST(LayeredAnimation, TwoLayersOverEqualOnePatternOfBoth) {
  const ShapeSet shapes = test::builtin_shapes();
  Pattern a = test::random_pattern(96, 64, 25, 5, 14, 31), b = test::random_pattern(96, 64, 25, 5, 14, 32);
  for (auto& in : a.instances) in.color = {0.9f, 0.6f, 0.2f};
  for (std::size_t i = 0; i < b.instances.size(); ++i) b.instances[i].color = {0.1f, 0.3f + 0.02f * i, 0.8f};
  Pattern both = a;
  both.instances.insert(both.instances.end(), b.instances.begin(), b.instances.end());
  FrameStyle style;
  style.background = {0.05f, 0.1f, 0.0f};
  for (bool uniform_b : {false, true}) {
    if (uniform_b)
      for (auto& in : b.instances) in.color = {0.2f, 0.3f, 0.9f};
    both.instances.resize(a.instances.size());
    both.instances.insert(both.instances.end(), b.instances.begin(), b.instances.end());
    AnimationOptions still;  // zero magnitudes: every pose is the pattern itself
    still.group.major = still.group.minor = 0.0;
    still.instance.offset = 0.0;
    still.instance.rotation = {0.0, 0.0, 0.0};
    AnimationJob job;
    job.layers = {{&a, &shapes, still, style}, {&b, &shapes, still, style}};
    EXPECT_EQ(layer_blur_channels(job.layers[1], 1), uniform_b ? 1 : 4);
    job.frames = 1;
    Image layered;
    job.on_frame = [&](long long, const Image& im) { layered = im; };
    run_animation(job);
    FrameRenderer r;
    Image reference;
    Pattern linear = both;  // run_animation renders in linear light
    to_linear_light(linear);
    r.render(linear, shapes, to_linear_light(style), reference);
    ASSERT_EQ(layered.data.size(), reference.data.size());
    for (std::size_t i = 0; i < reference.data.size(); ++i) ASSERT_NEAR(layered.data[i], reference.data[i], 2e-6) << i;
  }
}

std::vector<float> layered_frames(int threads, const std::string& blur_kind) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const ShapeSet shapes = test::builtin_shapes();
  Pattern a = test::random_pattern(128, 80, 40, 5, 14, 41), b = test::random_pattern(128, 80, 40, 5, 14, 42);
  for (std::size_t i = 0; i < b.instances.size(); ++i) b.instances[i].color = {0.02f * i, 0.5f, 0.5f};
  AnimationOptions oa, ob;
  ob.seed = 99;
  FrameStyle mask;
  mask.background = {1.0f, 1.0f, 1.0f};
  mask.use_instance_colors = false;
  mask.foreground = {0.0f, 0.0f, 0.0f};
  FrameStyle coloured;
  SoftShadowBlur blur_a(128, 80, 3, disk_kernel(2.5)), blur_b1(128, 80, 1, disk_kernel(4.0)),
      blur_b4(128, 80, 4, disk_kernel(4.0));
  AnimationJob job;
  const bool four = blur_kind == "four";
  job.layers = {{&a, &shapes, oa, mask, nullptr, &blur_a},
                {&b, &shapes, ob, four ? coloured : mask, nullptr, four ? &blur_b4 : &blur_b1}};
  job.frames = 6;
  std::vector<float> all;
  job.on_frame = [&](long long, const Image& im) { all.insert(all.end(), im.data.begin(), im.data.end()); };
  run_animation(job);
  return all;
}

TEST(LayeredAnimation, BlurredLayersAreBitIdenticalAtOneTwoAndFourThreads) {
  for (const char* kind : {"one", "four"}) {
    const auto one = layered_frames(1, kind);
    EXPECT_EQ(one, layered_frames(2, kind)) << kind;
    EXPECT_EQ(one, layered_frames(4, kind)) << kind;
  }
}

}  // namespace
}  // namespace lp
