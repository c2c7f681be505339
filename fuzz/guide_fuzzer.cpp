// Guide images through OpenImageIO's in-memory reading (decode_guide: IOMemReader proxy, the
// same header caps and decoding as files), then the fit to a render size. Built once per format:
// LP_GUIDE_EXT is the extension of the name the bytes are given, which picks OIIO's reader as a
// file's extension would. One target per format keeps each corpus and its coverage focused on
// one decoder instead of spending mutations on crossing from one format to another.
//
// The options come from the input's length (not its bytes, which belong to the format): channel
// = size % 5, invert = size / 5 % 2, aspect policy = size / 10 % 3 (stretch, crop, pad).
#include <OpenImageIO/imageio.h>

#include "framework/image/guide.h"
#include "framework/image/guide_resample.h"
#include "fuzz/fuzz_common.h"

#ifndef LP_GUIDE_EXT
#error "LP_GUIDE_EXT (e.g. \".png\") must name the format"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string name = std::string("fuzz") + LP_GUIDE_EXT;
  return lp::fuzz::run([&] {
    static const lp::GuideChannel channels[] = {lp::GuideChannel::Luminance, lp::GuideChannel::Red,
                                                lp::GuideChannel::Green, lp::GuideChannel::Blue,
                                                lp::GuideChannel::Alpha};
    static const lp::AspectPolicy policies[] = {lp::AspectPolicy::Stretch, lp::AspectPolicy::Crop,
                                                lp::AspectPolicy::Pad};
    lp::GuideOptions options;
    options.channel = channels[size % 5];
    options.invert = size / 5 % 2;
    options.aspect = policies[size / 10 % 3];
    // A larger cap only makes inputs slower: a mutated header declaring 1024 x 1024 pixels costs
    // its float buffers (zeroed, and OIIO's own) before the truncated data fails; 256 keeps
    // those to 1 MiB. The cap checks themselves are covered by tests/image_test.cpp.
    options.max_side = 256;
    lp::Image guide = lp::decode_guide(lp::fuzz::bytes(data, size), name, options);
    if (guide.width < 1 || guide.height < 1 || guide.data.size() != guide.pixel_count())
      lp::fuzz::unexpected_exception("bad guide", "decode_guide returned an image of the wrong shape");
    for (float v : guide.data)
      if (!(v >= 0.0f && v <= 1.0f)) lp::fuzz::unexpected_exception("bad guide", "a guide value is outside [0, 1]");
    (void)lp::detail::fit_guide(std::move(guide), 23, 17, options.aspect, name);
  });
}
