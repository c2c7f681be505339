// The Animate tab: a preview of a run's motion rendered in memory and played on a canvas, and a
// render into the workspace (frames, MP4, glTF scene) with progress, pause and stop. On load the
// tab attaches to a running preview or render, as the Optimize tab does to its run.
import { $, api, addOption, setJobButtons, followJob } from "./dom.js";
import { buildConfig } from "./setup.js";

const player = { frames: [], index: 0, playing: false, fps: 30, last: 0, job: null };
let render = null;  // the render job's id

export async function loadAnimInputs() {
  const { files } = await api("/api/files");
  const sel = $("anim-run"), keep = sel.value;
  sel.textContent = "";
  for (const f of files) if (f.kind === "run" || f.kind === "pattern") addOption(sel, f.path);
  if (keep) sel.value = keep;
  else { const p = [...sel.options].find((o) => o.value === $("run-output").value); if (p) sel.value = p.value; }
}

// Draws frame i; the canvas takes the frame's size, so a square or portrait frame is not cut to
// the previous frame's shape. data-shown says which it holds: JOB:FRAME.
function showFrame(i) {
  if (!player.frames.length) return;
  player.index = Math.max(0, Math.min(i, player.frames.length - 1));
  const img = player.frames[player.index];
  const c = $("player");
  if (img.complete && img.naturalWidth) {
    if (c.width !== img.naturalWidth || c.height !== img.naturalHeight) { c.width = img.naturalWidth; c.height = img.naturalHeight; }
    c.getContext("2d").drawImage(img, 0, 0);
    c.dataset.shown = `${player.job}:${player.index}`;
  }
  $("scrub").value = player.index;
  $("frame-info").textContent = `frame ${player.index + 1} / ${player.frames.length} at ${player.fps} fps`;
}

function tick(t) {
  if (!player.playing) return;
  if (t - player.last >= 1000 / player.fps) {
    player.last = t;
    let next = player.index + 1;
    if (next >= player.frames.length) { if ($("loop").checked) next = 0; else { player.playing = false; return; } }
    showFrame(next);
  }
  requestAnimationFrame(tick);
}

function animConfig() { try { return buildConfig(); } catch (e) { $("anim-error").textContent = e.message; return null; } }

// Follows preview job `s`, loading each frame as it is rendered.
function followPreview(s) {
  player.frames = []; player.index = 0; player.fps = s.fps; player.playing = false; player.job = s.id;
  delete $("player").dataset.shown;
  followJob(s.id, (st) => {
    while (player.frames.length < st.frames_done) {
      const img = new Image();
      const n = player.frames.length;
      img.onload = () => { if (n === 0) showFrame(0); };
      img.src = `/api/jobs/${st.id}/frames/${n}.png`;
      player.frames.push(img);
    }
    $("scrub").max = Math.max(0, player.frames.length - 1);
    $("frame-info").textContent = st.state === "running" ? `job ${st.id}: rendering ${st.frames_done} / ${st.frames_total}` : `${player.frames.length} frames at ${st.fps} fps`;
    if (st.state === "failed") $("anim-error").textContent = st.message;
  });
}

// Follows render job `s`: its progress, state and buttons.
function followRender(s) {
  render = s.id;
  const show = (st) => {
    $("render-progress").max = st.frames_total; $("render-progress").value = st.frames_done;
    $("render-status").textContent = `job ${st.id}, ${st.output}: ${st.state}${st.paused ? " (paused)" : ""}: ${st.frames_done} / ${st.frames_total} frames ${st.message}`;
    $("render-warnings").textContent = (st.warnings || []).map((w) => "warning: " + w).join("\n");
    setJobButtons("render-", st.state, st.paused);
  };
  show(s);
  followJob(s.id, show);
}

// The newest running preview and render of `jobs` (GET /api/jobs), followed.
export function attachAnimateJobs(jobs) {
  const newest = (kind) => jobs.filter((j) => j.kind === kind && j.state === "running").sort((a, b) => Number(b.id) - Number(a.id))[0];
  const preview = newest("preview"), rendering = newest("animate");
  if (preview) followPreview(preview);
  if (rendering) followRender(rendering);
  return Boolean(preview || rendering);
}

async function startPreview() {
  $("anim-error").textContent = "";
  const config = animConfig();
  if (!config) return;
  try {
    followPreview(await api("/api/preview", { run: $("anim-run").value, config, frames: Number($("anim-frames").value) }));
  } catch (e) { $("anim-error").textContent = e.message; }
}

async function startRender() {
  $("render-status").textContent = "";
  const config = animConfig();
  if (!config) return;
  const body = { run: $("anim-run").value, config, frames: Number($("anim-frames").value), output: $("anim-output").value,
                 sequence: $("anim-sequence").checked, force: $("anim-force").checked };
  if ($("anim-video").value) body.video = $("anim-video").value;
  if ($("anim-export").value) body.export = $("anim-export").value;
  try { followRender(await api("/api/animate", body)); } catch (e) { $("render-status").textContent = e.message; }
}

export function initAnimate() {
  $("play").addEventListener("click", () => { if (!player.frames.length) return; player.playing = true; requestAnimationFrame(tick); });
  $("player-pause").addEventListener("click", () => { player.playing = false; });
  $("scrub").addEventListener("input", () => { player.playing = false; showFrame(Number($("scrub").value)); });
  $("preview-start").addEventListener("click", startPreview);
  $("render-start").addEventListener("click", startRender);
  for (const action of ["pause", "resume", "stop"])
    $("render-" + action).addEventListener("click", async () => { if (render) await api(`/api/jobs/${render}/${action}`, {}); });
}
