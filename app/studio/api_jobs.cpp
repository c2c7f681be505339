// Jobs: start an optimization or an animation (or an in-memory preview of the motion), follow
// it, pause, resume and stop it. The work runs on the job's thread in a TBB arena of the config's
// thread count; Stop sets the job's own interrupt, which the budget reads where the CLI's reads
// the Ctrl-C flag, so the run file is closed the same way ("stopped").
#include <algorithm>

#include <tbb/task_arena.h>

#include "app/jobs/animate_job.h"
#include "app/jobs/export_job.h"
#include "app/jobs/optimize_job.h"
#include "app/studio/api_error.h"
#include "app/studio/config_check.h"
#include "app/studio/live_observer.h"
#include "app/studio/studio.h"
#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/image/image_io.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/render/frame_renderer.h"
#include "framework/track/run_pattern.h"

namespace lp::studio {

namespace fs = std::filesystem;

namespace {

std::string string_field(const Json& body, const char* key, bool required = true) {
  const auto it = body.find(key);
  if (it == body.end() || it->is_null()) {
    if (required) refuse(400, std::string("/") + key + ": missing");
    return "";
  }
  if (!it->is_string()) refuse(400, std::string("/") + key + ": expected a string");
  return *it;
}

bool bool_field(const Json& body, const char* key) {
  const auto it = body.find(key);
  if (it == body.end()) return false;
  if (!it->is_boolean()) refuse(400, std::string("/") + key + ": expected true or false");
  return *it;
}

long long int_field(const Json& body, const char* key, long long fallback, long long lo, long long hi) {
  const auto it = body.find(key);
  if (it == body.end()) return fallback;
  if (!it->is_number_integer() || *it < lo || *it > hi)
    refuse(400, std::string("/") + key + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                    "]");
  return *it;
}

Json point_json(const CurvePoint& p) {
  return Json::array({p.iteration, p.evaluations, p.z_reference, p.z_min, p.z_max, p.wall_s, p.instances, p.layer});
}

// A run's layers read before anything else touches it: the shapes and guide it names must be
// in the workspace too.
void confine_run(const Workspace& ws, const fs::path& input) {
  if (input.extension() != ".h5") return;
  for (const RunLayer& l : load_run_layers(input)) {
    if (!l.guide_path.empty() && !ws.contains(l.guide_path))
      refuse(403, ws.relative(input) + ": its guide is outside the workspace");
    for (const auto& s : l.pattern.shapes)
      if (s.rfind("builtin:", 0) != 0 && !ws.contains(s))
        refuse(403, ws.relative(input) + ": a shape is outside the workspace");
  }
}

}  // namespace

Json Studio::job_state(const Job& j, std::int64_t since, std::int32_t since_layer) const {
  std::lock_guard lock(j.mutex);
  Json s = {{"id", j.id},
            {"kind", j.kind},
            {"output", j.output},
            {"state", j.state},
            {"paused", j.gate.paused()},
            {"message", j.message},
            {"warnings", j.warnings},
            {"iteration", j.last.iteration},
            {"evaluations", j.last.evaluations},
            {"evals_per_s", j.evals_per_s},
            {"instances", j.last.instances},
            {"z_reference", j.last.z_reference},
            {"z_min", j.last.z_min},
            {"z_max", j.last.z_max},
            {"layer", j.layer},
            {"layers", j.layers},
            {"z_lb", j.z_lb},
            {"z_lb_label", j.z_lb_label},
            {"reference_version", j.reference_version},
            {"frames_done", j.frames_done},
            {"frames_total", j.frames_total},
            {"fps", j.fps}};
  if (since != kNoRows) {
    // At most kMaxRowsSent rows, evenly thinned: a page that joins a long run gets its shape, not
    // megabytes (the run file has every row).
    auto after = [&](const CurvePoint& p) {
      return p.layer > since_layer || (p.layer == since_layer && p.iteration > since);
    };
    const auto first = std::find_if(j.curve.begin(), j.curve.end(), after);
    const std::size_t count = static_cast<std::size_t>(j.curve.end() - first);
    const std::size_t step = (count + kMaxRowsSent - 1) / kMaxRowsSent;
    Json points = Json::array();
    for (std::size_t i = 0; i < count; i += std::max<std::size_t>(step, 1)) points.push_back(point_json(first[i]));
    if (step > 1 && (count - 1) % step != 0) points.push_back(point_json(j.curve.back()));
    // The newest row, when thinning left it out.
    if (!j.curve.empty() && j.last.iteration != j.curve.back().iteration &&
        (j.last.layer > since_layer || (j.last.layer == since_layer && j.last.iteration > since)))
      points.push_back(point_json(j.last));
    s["points"] = std::move(points);
  }
  return s;
}

ApiResponse Studio::start_optimize(const ApiRequest& r) {
  const Json body = body_json(r);
  if (!body.contains("config")) refuse(400, "/config: missing");
  const std::string output = string_field(body, "output");
  if (fs::path(output).extension() != ".h5") refuse(400, "/output: " + output + ": a run file's name ends in .h5");
  check_run_config(body["config"], workspace_);
  check_capacity();
  MadeFolders made;
  const fs::path out = workspace_.output(output, true, &made);
  std::vector<std::string> said;  // warnings while preparing: the job's from the start
  jobs::OptimizeRequest request{body["config"], config_anchor(workspace_), out,
                                [&](const std::string& m) { said.push_back(workspace_.strip(m)); },
                                bool_field(body, "force")};
  auto prepared = std::make_shared<jobs::PreparedOptimize>(jobs::prepare_optimize(std::move(request)));
  std::vector<fs::path> files = {prepared->out, prepared->render_out, prepared->preview_out};
  for (const auto& l : prepared->layers) files.push_back(l.pattern_out);
  // Held while the job runs; a job does not wait for memory, it is refused at once.
  auto hold = std::make_shared<MemoryLedger::Hold>(
      memory_.reserve(static_cast<std::uint64_t>(prepared->width) * static_cast<std::uint64_t>(prepared->height) *
                          kOptimizeBytesPerPixel,
                      output + " (" + std::to_string(prepared->width) + "x" + std::to_string(prepared->height) + ")",
                      std::chrono::milliseconds(0)));
  auto job = add_job("optimize", output, std::move(files));
  made.keep();
  job->warnings = std::move(said);
  job->work = prepared;
  job->layers = static_cast<std::int32_t>(prepared->layers.size());
  for (const auto& l : prepared->layers) {  // the halftone search of density runs here, once
    const QualityReference ref = l.objective->quality_reference();
    job->z_lb.push_back(ref.value);
    job->z_lb_label.push_back(ref.label);
  }
  const Workspace* ws = &workspace_;
  job->thread = std::thread([job, prepared, ws, hold] {
    try {
      std::vector<std::unique_ptr<LiveObserver>> live;
      jobs::OptimizeHooks hooks;
      hooks.interrupt = &job->stop;
      hooks.clock = &job->gate.clock();  // paused time is not spent
      hooks.quiet = true;
      hooks.add_observers = [&](std::size_t k, Observers& observers) {
        live.push_back(std::make_unique<LiveObserver>(*job, static_cast<std::int32_t>(k)));
        observers.push_back(live.back().get());
      };
      hooks.on_layer_begin = [&](std::size_t k, const jobs::OptimizeLayer& l) {
        std::lock_guard lock(job->mutex);
        job->layer = static_cast<std::int32_t>(k);
        job->shapes = &l.shapes;
      };
      jobs::OptimizeResult result;
      tbb::task_arena arena(prepared->threads);
      arena.execute([&] { result = jobs::run_optimize(*prepared, hooks); });
      job->finish(result.interrupted ? "stopped" : "done", result.summaries.back().brief());
    } catch (const std::exception& e) {
      job->finish("failed", ws->strip(e.what()));
    }
  });
  return json_response(job_state(*job), 201);
}

namespace {

// Warnings said while a job runs go into its state, workspace-relative, for the page to show
// beside its message. Weak: the sink is kept by the job's own work.
WarnFn warnings_into_job_state(const std::shared_ptr<Job>& job, const Workspace* ws) {
  return [weak = std::weak_ptr<Job>(job), ws](const std::string& m) {
    if (const std::shared_ptr<Job> j = weak.lock()) {
      std::lock_guard lock(j->mutex);
      j->warnings.push_back(ws->strip(m));
    }
  };
}

// An animate or preview job's thread: renders the frames (into the job, for a preview), then the
// scene export it asked for, reading its blocks from `config_file` as the CLI's export does.
void animate_in_job(const std::shared_ptr<Job>& shared_job, const std::shared_ptr<jobs::PreparedAnimation>& prepared,
                    const Workspace* ws, std::optional<jobs::ExportRequest>& scene, const fs::path& config_file,
                    const Json& doc) {
  Job& job = *shared_job;
  jobs::AnimateHooks hooks;
  hooks.stop_requested = [&] {
    job.gate.wait();
    return job.stop.load();
  };
  hooks.progress = [&](long long done) {
    std::lock_guard lock(job.mutex);
    job.frames_done = done;
  };
  if (prepared->request.preview)
    hooks.on_frame = [&](long long, const Image& frame) {
      std::string png = encode_png(frame, ColourSpace::Linear);  // frames are rendered in linear light
      std::lock_guard lock(job.mutex);
      job.frames_png.push_back(std::move(png));
    };
  AnimationResult result;
  tbb::task_arena arena(prepared->config.threads > 0 ? prepared->config.threads : tbb::task_arena::automatic);
  arena.execute([&] { result = jobs::run_animation_job(*prepared, hooks); });
  std::string message = "animated " + std::to_string(result.frames) + " frames";
  if (scene && !result.stopped) {
    // export reads its "export" and "animation" blocks from a file, as the CLI's does
    std::error_code ec;
    fs::create_directories(config_file.parent_path(), ec);
    write_file_atomic(config_file, doc.dump());
    scene->config = config_file;
    scene->warn = warnings_into_job_state(shared_job, ws);
    const jobs::ExportResult x = jobs::run_export(*scene);
    fs::remove(config_file, ec);
    message += "; wrote " + ws->relative(scene->out) + " (" + std::to_string(x.instances) + " instances)";
  }
  job.finish(result.stopped ? "stopped" : "done", message);
}

}  // namespace

ApiResponse Studio::start_animate(const ApiRequest& r, bool preview) {
  const Json body = body_json(r);
  if (!body.contains("config")) refuse(400, "/config: missing");
  const std::string run = string_field(body, "run");
  const fs::path input = workspace_.existing(run);
  check_animate_config(body["config"], workspace_);
  confine_run(workspace_, input);
  jobs::AnimateRequest request;
  request.input = input;
  request.config = config_anchor(workspace_);
  request.config_doc = body["config"];
  request.frames = int_field(body, "frames", preview ? 60 : 150, 1, preview ? 600 : 100000);
  request.force = bool_field(body, "force");
  request.preview = preview;
  std::vector<std::string> said;
  request.warn = [&](const std::string& m) { said.push_back(workspace_.strip(m)); };
  std::string output = "preview";
  std::optional<jobs::ExportRequest> scene;
  MadeFolders made;
  if (!preview) {
    output = string_field(body, "output");
    request.sequence = !body.contains("sequence") || bool_field(body, "sequence");
    const std::string video = string_field(body, "video", false), glb = string_field(body, "export", false);
    if (!request.sequence && video.empty()) refuse(400, "/sequence: false needs /video, or nothing would be written");
    check_capacity();
    if (!video.empty()) {
      if (fs::path(video).extension() != ".mp4") refuse(400, "/video: " + video + ": a video's name ends in .mp4");
      request.video = workspace_.output(video, true, &made);
    }
    if (!glb.empty()) {
      const std::string ext = fs::path(glb).extension().string();
      if (ext != ".glb" && ext != ".gltf") refuse(400, "/export: " + glb + ": a scene's name ends in .glb or .gltf");
      scene.emplace();
      scene->input = input;
      scene->out = workspace_.output(glb, true, &made);
      scene->frames = request.frames;
      scene->force = request.force;
    }
    request.dir = workspace_.output_folder(output, &made);
  }
  check_capacity();
  std::shared_ptr<jobs::PreparedAnimation> prepared = jobs::prepare_animation(std::move(request));
  std::vector<fs::path> files, folders;
  if (!preview) {
    if (prepared->request.video) files.push_back(*prepared->request.video);
    if (scene) files.push_back(scene->out);
    folders.push_back(prepared->request.dir);
  }
  auto hold = std::make_shared<MemoryLedger::Hold>(
      memory_.reserve(static_cast<std::uint64_t>(prepared->width) * static_cast<std::uint64_t>(prepared->height) *
                          kAnimateBytesPerPixel * std::max<std::uint64_t>(1, prepared->in.layers.size()),
                      output + " (" + std::to_string(prepared->width) + "x" + std::to_string(prepared->height) + ")",
                      std::chrono::milliseconds(0)));
  auto job = add_job(preview ? "preview" : "animate", output, std::move(files), std::move(folders));
  made.keep();
  job->work = prepared;
  job->frames_total = prepared->request.frames;
  job->warnings = std::move(said);
  prepared->request.warn = warnings_into_job_state(job, &workspace_);  // `said` ends here
  job->fps = prepared->fps;
  const Workspace* ws = &workspace_;
  const fs::path config_file = workspace_.root() / ".studio" / ("animate-" + job->id + ".json");
  job->thread = std::thread([job, prepared, ws, scene, config_file, hold, doc = body["config"]]() mutable {
    try {
      animate_in_job(job, prepared, ws, scene, config_file, doc);
    } catch (const std::exception& e) {
      job->finish("failed", ws->strip(e.what()));
    }
  });
  return json_response(job_state(*job), 201);
}

ApiResponse Studio::jobs(const ApiRequest&) {
  std::vector<std::shared_ptr<Job>> all;
  {
    std::lock_guard lock(jobs_mutex_);
    all = jobs_;
  }
  Json list = Json::array();
  for (const auto& j : all) list.push_back(job_state(*j));
  return json_response({{"jobs", list}});
}

ApiResponse Studio::reference_png(Job& j) {
  std::lock_guard render(j.render_mutex);
  Pattern pattern;
  const ShapeSet* shapes = nullptr;
  {
    std::lock_guard lock(j.mutex);
    shapes = j.shapes;
    if (j.png_version != j.reference_version || j.png.empty()) pattern = j.reference;
    else shapes = nullptr;  // the cached one is current
  }
  if (shapes && pattern.width > 0) {
    FrameRenderer renderer;
    Image coverage;
    renderer.coverage(pattern, *shapes, 2, coverage);
    std::string png = encode_png(coverage);
    std::lock_guard lock(j.mutex);
    j.png = std::move(png);
    j.png_version = j.reference_version;
  }
  std::lock_guard lock(j.mutex);
  if (j.png.empty()) refuse(404, "job " + j.id + " has no reference yet");
  ApiResponse out;
  out.body = j.png;
  out.content_type = "image/png";
  return out;
}

ApiResponse Studio::job_request(const ApiRequest& r, const std::vector<std::string>& parts) {
  const std::shared_ptr<Job> j = job(parts[2]);
  if (!j) refuse(404, "no job '" + parts[2] + "'");
  const std::string action = parts.size() > 3 ? parts[3] : "";
  const bool post = r.method == "POST";
  if (parts.size() == 3) {
    if (post) refuse(405, r.path + ": use GET");
    const std::string since = param(r, "since", "");
    std::int64_t since_iteration = kNoRows;
    std::int32_t since_layer = 0;
    if (!since.empty()) {
      char tail = 0;
      long long it = 0;
      int layer = 0;
      const int n = std::sscanf(since.c_str(), "%lld:%d%c", &it, &layer, &tail);
      if (n < 1 || n > 2 || it < -2 || layer < 0)
        refuse(400, "since '" + since + "': expected ITERATION or ITERATION:LAYER (-2: every row)");
      since_iteration = it;
      since_layer = layer;
    }
    return json_response(job_state(*j, since_iteration, since_layer));
  }
  if (parts.size() == 4 && (action == "pause" || action == "resume" || action == "stop")) {
    if (!post) refuse(405, r.path + ": use POST");
    if (action == "pause" && j->running()) j->gate.pause();
    if (action == "resume") j->gate.resume();
    if (action == "stop") {
      j->stop.store(true);
      j->gate.release();
    }
    return json_response(job_state(*j));
  }
  if (post) refuse(405, r.path + ": use GET");
  if (parts.size() == 4 && action == "reference.png") return reference_png(*j);
  if (parts.size() == 5 && action == "frames") {
    const std::string& name = parts[4];
    char tail = 0;
    long long n = -1;
    if (std::sscanf(name.c_str(), "%lld.pn%c", &n, &tail) != 2 || tail != 'g' || name != std::to_string(n) + ".png")
      refuse(400, name + ": expected N.png");
    std::lock_guard lock(j->mutex);
    if (n < 0 || n >= static_cast<long long>(j->frames_png.size()))
      refuse(404, "frame " + std::to_string(n) + " is not rendered");
    ApiResponse out;
    out.body = j->frames_png[static_cast<std::size_t>(n)];
    out.content_type = "image/png";
    return out;
  }
  refuse(404, r.path + ": no such job path");
}

}  // namespace lp::studio
