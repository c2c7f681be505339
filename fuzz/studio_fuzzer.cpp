// The studio's request router and JSON API (app/studio/studio.h) as the server hands them a
// request: the input is "METHOD TARGET\nBODY" (app/studio/raw_request.h: TARGET decoded and its
// query split by cpp-httplib's own functions, as its server does). Every answer must be a 4xx or a 2xx with a
// JSON error line for the 4xx; a 5xx is a finding. The workspace is a scratch folder with a
// guide, a config and a finished run file; the studio starts no jobs (max_running 0), so the
// fuzzer reaches every check before a start without spawning optimizer threads. An input that
// starts "WIRE\n" goes instead over a socket to a real server over the same studio
// (tests/support/studio_wire.h): trickled, pipelined, NUL bytes anywhere.
#include <cstdlib>
#include <filesystem>

#include "app/jobs/optimize_job.h"
#include "app/studio/raw_request.h"
#include "app/studio/studio.h"
#include "fuzz/fuzz_common.h"
#include "tests/support/studio_wire.h"

namespace {

namespace fs = std::filesystem;

lp::studio::Studio& studio() {
  static lp::studio::Studio* s = [] {
    const fs::path ws = fs::temp_directory_path() / ("lightplan-fuzz-studio-" + std::to_string(::getpid()));
    fs::create_directories(ws / "guides");
    fs::copy_file(fs::path(LIGHTPLAN_SOURCE_DIR) / "experiments/assets/strokes.png", ws / "guides/strokes.png",
                  fs::copy_options::overwrite_existing);
    const lp::Json config = {{"guide", "guides/strokes.png"},
                             {"size", {32, 24}},
                             {"threads", 1},
                             {"stop", {{"max_seconds", 0}, {"max_iterations", 3}}},
                             {"track", {{"preview", false}}}};
    lp::jobs::PreparedOptimize job =
        lp::jobs::prepare_optimize({config, ws / "config", ws / "run.h5", [](const std::string&) {}, true});
    lp::jobs::OptimizeHooks quiet;
    quiet.quiet = true;
    lp::jobs::run_optimize(job, quiet);
    lp::studio::StudioOptions o;
    o.workspace = ws;
    o.max_running = 0;
    o.max_body = 1 << 16;
    o.max_upload = 1 << 16;
    return new lp::studio::Studio(o);
  }();
  return *s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input = lp::fuzz::bytes(data, size);
  if (input.rfind(lp::test::kWirePrefix, 0) == 0) {
    const std::string problem = lp::test::check_studio_wire(studio(), input.substr(sizeof lp::test::kWirePrefix - 1));
    if (!problem.empty()) {
      std::fprintf(stderr, "studio over the wire: %s\n", problem.c_str());
      std::abort();
    }
    return 0;
  }
  const lp::studio::ApiResponse out = studio().handle(lp::studio::parse_raw_request(input));
  if (out.status >= 500 || out.status < 200) {
    std::fprintf(stderr, "studio answered %d: %s\n", out.status, out.body.c_str());
    std::abort();
  }
  if (out.status >= 400 && !lp::Json::parse(out.body).contains("error")) std::abort();
  return 0;
}
