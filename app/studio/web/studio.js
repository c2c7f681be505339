// lightplan studio page. Everything goes through the JSON API (docs/studio.md); the controls are
// made from GET /api/options, and every check is the server's (the CLI's readers).
"use strict";

const $ = (id) => document.getElementById(id);
const BUILTINS = ["builtin:triangle", "builtin:square", "builtin:circle", "builtin:leaf"];
const DEFAULT_SHAPES = ["builtin:triangle", "builtin:square", "builtin:circle"];

async function api(path, body, raw) {
  const init = body === undefined ? {} : { method: "POST", body: raw ? body : JSON.stringify(body),
    headers: { "Content-Type": raw ? "application/octet-stream" : "application/json" } };
  const res = await fetch(path, init);
  const data = await res.json().catch(() => ({ error: "HTTP " + res.status }));
  if (!res.ok) { const e = new Error(data.error || "HTTP " + res.status); e.data = data; throw e; }
  return data;
}

// ---- tabs ----
for (const b of document.querySelectorAll(".tab"))
  b.addEventListener("click", () => {
    for (const t of document.querySelectorAll(".tab")) t.classList.toggle("active", t === b);
    for (const p of document.querySelectorAll(".panel")) p.classList.toggle("active", p.id === "tab-" + b.dataset.tab);
    if (b.dataset.tab === "runs") loadRuns();
    if (b.dataset.tab === "animate") loadAnimInputs();
  });

// ---- the option controls: options.js ----

function setPointer(doc, pointer, value) {
  const keys = pointer.split("/").slice(1);
  let at = doc;
  for (const k of keys.slice(0, -1)) { if (typeof at[k] !== "object" || at[k] === null || Array.isArray(at[k])) at[k] = {}; at = at[k]; }
  at[keys[keys.length - 1]] = value;
}

function getPointer(doc, pointer) {
  let at = doc;
  for (const k of pointer.split("/").slice(1)) { if (at === null || typeof at !== "object" || !(k in at)) return undefined; at = at[k]; }
  return at;
}

// ---- the config the page makes ----
function buildConfig() {
  let doc;
  try { doc = JSON.parse($("extra-config").value || "{}"); } catch (e) { throw { pointer: "extra", message: "not JSON: " + e.message }; }
  if (typeof doc !== "object" || doc === null || Array.isArray(doc)) throw { pointer: "extra", message: "must be a JSON object" };
  const pipeline = Array.isArray(doc.strategy);  // a list of stages: only the JSON says it
  for (const input of activeControls()) {
    if (pipeline && input.dataset.pointer.startsWith("/strategy/")) continue;
    const v = controlValue(input);
    if (v !== undefined) setPointer(doc, input.dataset.pointer, v);
  }
  const guide = $("guide-select").value;
  if (guide) doc.guide = { path: guide, channel: $("guide-channel").value, invert: $("guide-invert").checked, aspect: $("guide-aspect").value };
  const shapes = [...document.querySelectorAll("#shape-list input:checked")].map((i) => i.value);
  if (shapes.length) doc.shapes = shapes;
  return doc;
}

function deletePointer(doc, pointer) {
  const keys = pointer.split("/").slice(1);
  let at = doc;
  for (const k of keys.slice(0, -1)) { if (at === null || typeof at !== "object" || !(k in at)) return; at = at[k]; }
  if (at && typeof at === "object") delete at[keys[keys.length - 1]];
}

// Objects left empty once the controls took their keys.
function prune(doc) {
  for (const k of Object.keys(doc))
    if (doc[k] && typeof doc[k] === "object" && !Array.isArray(doc[k])) { prune(doc[k]); if (!Object.keys(doc[k]).length) delete doc[k]; }
}

function applyConfig(doc) {
  const rest = JSON.parse(JSON.stringify(doc));
  const pipeline = Array.isArray(doc.strategy);
  for (const input of document.querySelectorAll("#options [data-pointer]"))
    if (!isTypePicker(input)) setControl(input, JSON.parse(input.dataset.default));
  for (const block of Object.keys(TYPED)) {
    const b = doc[block];
    const typed = b && !Array.isArray(b) && typeof b.type === "string";
    if ($(typePickerId(block))) $(typePickerId(block)).value = typed ? b.type : defaultType[block];
    if (typed) delete rest[block].type;
  }
  // Twice: a key that picks a section (simulated annealing's moves), set in the first pass, shows it.
  for (let pass = 0; pass < 2; ++pass) {
    showSections();
    for (const input of activeControls()) {
      const v = getPointer(doc, input.dataset.pointer);
      if (isTypePicker(input) || v === undefined || (pipeline && input.dataset.pointer.startsWith("/strategy/"))) continue;
      setControl(input, v);
      deletePointer(rest, input.dataset.pointer);
    }
  }
  prune(rest);
  const g = doc.guide;
  if (g) {
    const path = typeof g === "string" ? g : g.path;
    if (path && ![...$("guide-select").options].some((o) => o.value === path)) addOption($("guide-select"), path);
    $("guide-select").value = path || "";
    if (typeof g === "object") { $("guide-channel").value = g.channel || "luminance"; $("guide-invert").checked = !!g.invert; $("guide-aspect").value = g.aspect || "refuse"; }
    delete rest.guide;
  }
  if (Array.isArray(doc.shapes)) {
    for (const s of doc.shapes) if (!document.querySelector(`#shape-list input[value="${CSS.escape(s)}"]`)) addShape(s, false);
    for (const i of document.querySelectorAll("#shape-list input")) i.checked = doc.shapes.includes(i.value);
    delete rest.shapes;
  }
  $("extra-config").value = JSON.stringify(rest, null, 2);
  showGuide();
  scheduleCheck();
}

function clearErrors() { for (const e of document.querySelectorAll(".error[data-for]")) e.textContent = ""; }

function showError(pointer, message) {
  let best = null;
  for (const e of document.querySelectorAll(".error[data-for]")) {
    if (e.closest("fieldset") && e.closest("fieldset").hidden) continue;
    const p = e.dataset.for;
    if ((pointer === p || pointer.startsWith(p + "/")) && (!best || p.length > best.dataset.for.length)) best = e;
  }
  (best || $("config-status")).textContent = message;
  if (!best) $("config-status").classList.add("error");
}

let checkTimer = null;
function scheduleCheck() { clearTimeout(checkTimer); checkTimer = setTimeout(checkConfig, 250); }

async function checkConfig() {
  clearErrors();
  $("config-status").textContent = "";
  $("config-status").classList.remove("error");
  let config;
  try { config = buildConfig(); } catch (e) { showError(e.pointer, e.message); return false; }
  try {
    const r = await api("/api/config/check", { config });
    const l = r.layers[0];
    $("config-status").textContent = "config ok: " + r.layers.length + " layer(s), strategy " + l.strategy + ", shapes " + l.shapes.join(", ");
    return true;
  } catch (e) {
    showError((e.data && e.data.pointer) || "", e.message);
    return false;
  }
}

// ---- workspace files ----
function addOption(select, value, text) { const o = document.createElement("option"); o.value = value; o.textContent = text || value; select.appendChild(o); return o; }

function addShape(spec, checked) {
  const label = document.createElement("label");
  const box = document.createElement("input");
  box.type = "checkbox";
  box.value = spec;
  box.checked = checked;
  box.addEventListener("change", scheduleCheck);
  label.append(box, " " + spec.replace("builtin:", ""));
  $("shape-list").appendChild(label);
}

async function loadFiles() {
  const { files } = await api("/api/files");
  const guide = $("guide-select"), keep = guide.value;
  guide.textContent = "";
  addOption(guide, "", "(none)");
  for (const f of files) if (f.kind === "image") addOption(guide, f.path);
  if (keep) guide.value = keep;
  else { const bundled = files.find((f) => f.kind === "image" && /strokes\.png$/.test(f.path)); if (bundled) guide.value = bundled.path; }
  $("shape-list").textContent = "";
  for (const b of BUILTINS) addShape(b, DEFAULT_SHAPES.includes(b));
  for (const f of files) if (f.kind === "shape") addShape(f.path, false);
  showGuide();
}

async function showGuide() {
  const path = $("guide-select").value;
  const err = document.querySelector('.error[data-for="/guide"]');
  err.textContent = "";
  if (!path) { $("guide-image").removeAttribute("src"); $("guide-info").textContent = "no guide"; scheduleCheck(); return; }
  const q = new URLSearchParams({ path, channel: $("guide-channel").value, invert: $("guide-invert").checked, aspect: $("guide-aspect").value });
  try {  // at the config's render size, when it gives one: z_LB depends on it
    const size = JSON.parse($("extra-config").value || "{}").size;
    if (Array.isArray(size) && size.length === 2) q.set("size", size[0] + "x" + size[1]);
  } catch (e) { /* the check reports it */ }
  try {
    const g = await api("/api/guide?" + q);
    $("guide-image").src = "/api/guide.png?" + q;
    guideLB = g.z_lb;
    $("guide-info").textContent = `${g.path}: ${g.native_width}x${g.native_height}, rendered at ${g.width}x${g.height}; z_LB = ${g.z_lb.toFixed(5)}`;
  } catch (e) { err.textContent = e.message; }
  scheduleCheck();
}
let guideLB = null;

async function upload(input, folder, errorFor) {
  const file = input.files[0];
  if (!file) return null;
  const err = document.querySelector(`.error[data-for="${errorFor}"]`);
  err.textContent = "";
  try {
    const r = await api("/api/upload?" + new URLSearchParams({ path: folder + "/" + file.name, overwrite: 1 }), await file.arrayBuffer(), true);
    await loadFiles();
    return r.path;
  } catch (e) { err.textContent = e.message; return null; }
  finally { input.value = ""; }
}

$("guide-upload").addEventListener("change", async () => { const p = await upload($("guide-upload"), "uploads", "/guide"); if (p) { $("guide-select").value = p; showGuide(); } });
$("shape-upload").addEventListener("change", async () => { const p = await upload($("shape-upload"), "uploads", "/shapes"); if (p) { const i = document.querySelector(`#shape-list input[value="${CSS.escape(p)}"]`); if (i) i.checked = true; scheduleCheck(); } });
for (const id of ["guide-select", "guide-channel", "guide-invert", "guide-aspect"]) $(id).addEventListener("change", showGuide);
let guideTimer = null;
$("extra-config").addEventListener("input", () => { clearTimeout(guideTimer); guideTimer = setTimeout(showGuide, 400); });
$("config-check").addEventListener("click", checkConfig);
$("config-download").addEventListener("click", () => {
  try {
    const blob = new Blob([JSON.stringify(buildConfig(), null, 2) + "\n"], { type: "application/json" });
    const a = document.createElement("a");
    a.href = URL.createObjectURL(blob);
    a.download = "config.json";
    a.click();
  } catch (e) { showError(e.pointer, e.message); }
});
$("config-load").addEventListener("change", async () => {
  const f = $("config-load").files[0];
  if (!f) return;
  try { applyConfig(JSON.parse(await f.text())); } catch (e) { showError("extra", f.name + ": " + e.message); }
  $("config-load").value = "";
});
$("config-save").addEventListener("click", async () => {
  const body = { path: $("config-save-path").value, config: buildConfig() };
  try {
    let r;
    try { r = await api("/api/config/save", body); }
    catch (e) {  // the server keeps an existing file unless asked to replace it
      if (!/already exists/.test(e.message) || !confirm(body.path + " exists: replace it?")) throw e;
      r = await api("/api/config/save", { ...body, overwrite: true });
    }
    $("config-status").textContent = "saved " + r.path;
  } catch (e) { showError(e.pointer || "", e.message); }
});

// ---- charts ----
// lb: the reference z is read against (dashed), named `label` ("z_LB": a proven bound; "z_ht": density's best halftone).
function drawChart(canvas, series, lb, label = "z_LB") {
  const ctx = canvas.getContext("2d"), W = canvas.width, H = canvas.height, L = 56, R = 10, T = 10, B = 30;
  ctx.clearRect(0, 0, W, H);
  let xmax = 1, ymin = Infinity, ymax = -Infinity;
  for (const s of series) for (let i = 0; i < s.x.length; i++) {
    xmax = Math.max(xmax, s.x[i]);
    ymin = Math.min(ymin, s.lo ? s.lo[i] : s.y[i]); ymax = Math.max(ymax, s.hi ? s.hi[i] : s.y[i]);
  }
  if (lb != null) ymin = Math.min(ymin, lb);
  if (!isFinite(ymin)) { ymin = 0; ymax = 1; }
  if (ymax - ymin < 1e-9) { ymax += 0.01; ymin -= 0.01; }
  const px = (x) => L + (W - L - R) * Math.max(0, x) / xmax, py = (y) => T + (H - T - B) * (ymax - y) / (ymax - ymin);
  ctx.strokeStyle = "#bbb"; ctx.fillStyle = "#555"; ctx.font = "11px sans-serif";
  for (let k = 0; k <= 4; k++) {
    const y = ymin + (ymax - ymin) * k / 4;
    ctx.beginPath(); ctx.moveTo(L, py(y)); ctx.lineTo(W - R, py(y)); ctx.stroke();
    ctx.fillText(y.toFixed(4), 2, py(y) + 4);
  }
  ctx.fillText("iteration " + Math.round(xmax), W - R - 90, H - 8);
  for (const s of series) {
    if (s.lo && s.x.length) {
      ctx.fillStyle = s.band;
      ctx.beginPath();
      ctx.moveTo(px(s.x[0]), py(s.hi[0]));
      for (let i = 1; i < s.x.length; i++) ctx.lineTo(px(s.x[i]), py(s.hi[i]));
      for (let i = s.x.length - 1; i >= 0; i--) ctx.lineTo(px(s.x[i]), py(s.lo[i]));
      ctx.closePath(); ctx.fill();
    }
    ctx.strokeStyle = s.color; ctx.lineWidth = 1.5;
    ctx.beginPath();
    for (let i = 0; i < s.x.length; i++) (i ? ctx.lineTo : ctx.moveTo).call(ctx, px(s.x[i]), py(s.y[i]));
    ctx.stroke();
  }
  if (lb != null) {
    ctx.setLineDash([5, 4]); ctx.strokeStyle = "#b00020";
    ctx.beginPath(); ctx.moveTo(L, py(lb)); ctx.lineTo(W - R, py(lb)); ctx.stroke(); ctx.setLineDash([]);
    ctx.fillStyle = "#b00020"; ctx.fillText(label, W - R - 30, py(lb) - 3);
  }
  ctx.lineWidth = 1;
}

// ---- optimize ----
let run = null;  // {id, source, curve: {x, y, lo, hi}, version, loading}

function setButtons(prefix, state, paused) {
  const running = state === "running";
  $(prefix + "pause").disabled = !running || paused;
  $(prefix + "resume").disabled = !running || !paused;
  $(prefix + "stop").disabled = !running;
}

function fmt(v, d) { return v === null || v === undefined || !isFinite(v) ? "-" : Number(v).toFixed(d); }

// A fast run sends thousands of rows a second; drawn whole at every event they froze the page
// (and Selenium with it) within a minute. Past kPageCurve rows every other one goes, the first
// (the starting pattern) and the newest kept, as the server thins its own copy.
const kPageCurve = 4000;
function thinCurve(c) {
  if (c.x.length <= kPageCurve) return;
  for (const k of ["x", "y", "lo", "hi"]) c[k] = c[k].filter((_, i, a) => i % 2 === 0 || i === a.length - 1);
}

function onRunState(s) {
  // A button's answer ("running", as the job was when it was asked) can arrive after the stream's
  // final state: once a run has ended, nothing older is shown over it.
  if (run.ended) return;
  if (s.state !== "running") run.ended = true;
  const c = run.curve;
  for (const p of s.points || []) {
    if (p[7] !== run.layer) { run.layer = p[7]; c.x = []; c.y = []; c.lo = []; c.hi = []; }
    if (p[0] < 0) continue;
    c.x.push(p[0]); c.y.push(p[2]); c.lo.push(p[3]); c.hi.push(p[4]);
  }
  thinCurve(c);
  $("state").textContent = s.state + (s.paused ? " (paused)" : "") + (s.layers > 1 ? `, layer ${s.layer + 1}/${s.layers}` : "");
  $("iteration").textContent = s.iteration < 0 ? "-" : s.iteration;
  $("evals-rate").textContent = fmt(s.evals_per_s, 0);
  $("instances").textContent = s.instances;
  $("z-value").textContent = s.iteration < -1 ? "-" : fmt(s.z_reference, 6);
  const lb = s.z_lb[s.layer], label = (s.z_lb_label || [])[s.layer] || "z_LB";
  $("z-ratio-label").textContent = "z / " + label;
  $("z-ratio").textContent = lb > 0 ? fmt(s.z_reference / lb, 3) : "-";
  drawChart($("curve"), [{ ...c, color: "#1d5fa8", band: "rgba(29,95,168,0.18)" }], lb, label);
  if (s.reference_version !== run.version && !run.loading) {
    run.loading = true;
    run.version = s.reference_version;
    const img = new Image();
    img.onload = () => { $("reference").src = img.src; run.loading = false; $("reference-info").textContent = "reference after iteration " + s.iteration; };
    img.onerror = () => { run.loading = false; };
    img.src = `/api/jobs/${s.id}/reference.png?v=${s.reference_version}`;
  }
  setButtons("", s.state, s.paused);
  $("start").disabled = s.state === "running";
  if (s.state !== "running") {
    $("opt-message").textContent = s.state + ": " + s.message + " -> " + s.output;
    run.source.close();
  }
}

$("start").addEventListener("click", async () => {
  $("opt-error").textContent = "";
  $("opt-message").textContent = "";
  let config;
  try { config = buildConfig(); } catch (e) { $("opt-error").textContent = e.message; return; }
  try {
    const s = await api("/api/optimize", { config, output: $("run-output").value, force: $("run-force").checked });
    if (run && run.source) run.source.close();
    run = { id: s.id, curve: { x: [], y: [], lo: [], hi: [] }, version: -1, loading: false, layer: 0 };
    run.source = new EventSource(`/api/jobs/${s.id}/events`);
    run.source.addEventListener("state", (ev) => onRunState(JSON.parse(ev.data)));
    onRunState(s);
  } catch (e) { $("opt-error").textContent = e.message; }
});
for (const action of ["pause", "resume", "stop"])
  $(action).addEventListener("click", async () => { if (run) onRunState(await api(`/api/jobs/${run.id}/${action}`, {})); });

// ---- animate ----
async function loadAnimInputs() {
  const { files } = await api("/api/files");
  const sel = $("anim-run"), keep = sel.value;
  sel.textContent = "";
  for (const f of files) if (f.kind === "run" || f.kind === "pattern") addOption(sel, f.path);
  if (keep) sel.value = keep;
  else if (run) { const p = [...sel.options].find((o) => o.value === $("run-output").value); if (p) sel.value = p.value; }
}

const player = { frames: [], index: 0, playing: false, fps: 30, last: 0, job: null };

function showFrame(i) {
  if (!player.frames.length) return;
  player.index = Math.max(0, Math.min(i, player.frames.length - 1));
  const img = player.frames[player.index];
  const c = $("player");
  if (img.complete && img.naturalWidth) {
    if (c.width !== img.naturalWidth) { c.width = img.naturalWidth; c.height = img.naturalHeight; }
    c.getContext("2d").drawImage(img, 0, 0);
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

$("play").addEventListener("click", () => { if (!player.frames.length) return; player.playing = true; requestAnimationFrame(tick); });
$("player-pause").addEventListener("click", () => { player.playing = false; });
$("scrub").addEventListener("input", () => { player.playing = false; showFrame(Number($("scrub").value)); });

function animConfig() { try { return buildConfig(); } catch (e) { $("anim-error").textContent = e.message; return null; } }

function follow(id, onState) {
  const source = new EventSource(`/api/jobs/${id}/events`);
  source.addEventListener("state", (ev) => { const s = JSON.parse(ev.data); onState(s); if (s.state !== "running") source.close(); });
  return source;
}

$("preview-start").addEventListener("click", async () => {
  $("anim-error").textContent = "";
  const config = animConfig();
  if (!config) return;
  try {
    const s = await api("/api/preview", { run: $("anim-run").value, config, frames: Number($("anim-frames").value) });
    player.frames = []; player.index = 0; player.fps = s.fps; player.playing = false;
    follow(s.id, (st) => {
      while (player.frames.length < st.frames_done) {
        const img = new Image();
        const n = player.frames.length;
        img.onload = () => { if (n === 0) showFrame(0); };
        img.src = `/api/jobs/${st.id}/frames/${n}.png`;
        player.frames.push(img);
      }
      $("scrub").max = Math.max(0, player.frames.length - 1);
      $("frame-info").textContent = st.state === "running" ? `rendering ${st.frames_done} / ${st.frames_total}` : `${player.frames.length} frames at ${st.fps} fps`;
      if (st.state === "failed") $("anim-error").textContent = st.message;
    });
  } catch (e) { $("anim-error").textContent = e.message; }
});

let render = null;
$("render-start").addEventListener("click", async () => {
  $("render-status").textContent = "";
  const config = animConfig();
  if (!config) return;
  const body = { run: $("anim-run").value, config, frames: Number($("anim-frames").value), output: $("anim-output").value,
                 sequence: $("anim-sequence").checked, force: $("anim-force").checked };
  if ($("anim-video").value) body.video = $("anim-video").value;
  if ($("anim-export").value) body.export = $("anim-export").value;
  try {
    const s = await api("/api/animate", body);
    render = s.id;
    const show = (st) => {
      $("render-progress").max = st.frames_total; $("render-progress").value = st.frames_done;
      $("render-status").textContent = `${st.state}${st.paused ? " (paused)" : ""}: ${st.frames_done} / ${st.frames_total} frames ${st.message}`;
      setButtons("render-", st.state, st.paused);
    };
    show(s);
    follow(s.id, show);
  } catch (e) { $("render-status").textContent = e.message; }
});
for (const action of ["pause", "resume", "stop"])
  $("render-" + action).addEventListener("click", async () => { if (render) await api(`/api/jobs/${render}/${action}`, {}); });

// ---- runs ----
const COLORS = ["#1d5fa8", "#c0392b", "#27ae60", "#8e44ad", "#d35400", "#16a085", "#7f8c8d", "#2c3e50"];

async function loadRuns() {
  const { runs } = await api("/api/runs");
  const body = document.querySelector("#runs-table tbody");
  body.textContent = "";
  const rows = [];
  for (const r of runs) {
    if (r.kind === "sweep") for (const s of r.runs) rows.push({ path: s.file, kind: "run", status: s.status, z_final: s.z_final, wall_s: s.wall_s, strategy: "sweep " + (r.name || r.path) });
    else rows.push(r);
  }
  for (const r of rows) {
    const tr = document.createElement("tr");
    const cells = [r.path, r.strategy || r.kind, r.status, fmt(r.z_final, 5), r.z_ratio == null ? "-" : `${fmt(r.z_ratio, 3)} ${r.z_lb_label || "z_LB"}`, r.wall_s == null ? "-" : fmt(r.wall_s, 1) + " s", r.iterations >= 0 ? r.iterations : "-"];
    const box = document.createElement("input");
    box.type = "checkbox"; box.value = r.path; box.disabled = r.kind !== "run";
    const td0 = document.createElement("td"); td0.appendChild(box); tr.appendChild(td0);
    for (const c of cells) { const td = document.createElement("td"); td.textContent = c; tr.appendChild(td); }
    tr.addEventListener("click", (ev) => { if (ev.target !== box && r.kind === "run") showRun(r.path); });
    body.appendChild(tr);
  }
}

async function showRun(path) {
  $("detail-title").textContent = path;
  $("detail-text").textContent = "";
  try {
    const d = await api("/api/runs/detail?" + new URLSearchParams({ path }));
    $("detail-pattern").src = d.status === "running" ? "" : "/api/runs/pattern.png?" + new URLSearchParams({ path });
    const snaps = d.snapshots || [];
    $("snapshot").max = Math.max(0, snaps.length - 1); $("snapshot").value = snaps.length ? snaps.length - 1 : 0;
    const showSnap = () => {
      if (!snaps.length || !d.snapshot_images) { $("snapshot-info").textContent = "no snapshots"; $("detail-snapshot").removeAttribute("src"); return; }
      const k = Number($("snapshot").value);
      $("detail-snapshot").src = "/api/runs/pattern.png?" + new URLSearchParams({ path, snapshot: k });
      $("snapshot-info").textContent = `snapshot ${k + 1}/${snaps.length}, after iteration ${snaps[k]}`;
    };
    $("snapshot").oninput = showSnap;
    showSnap();
    const lines = [`status ${d.status} (${d.stop_reason || ""}), strategy ${d.strategy}, z_final ${fmt(d.z_final, 6)}, z/${d.z_lb_label || "z_LB"} ${fmt(d.z_ratio, 3)}`];
    if (d.animation) lines.push(`animation: ${d.animation.frames} frames, z static ${fmt(d.animation.z_static, 5)}, mean ${fmt(d.animation.z_mean, 5)}, worst ${fmt(d.animation.z_worst, 5)}`);
    try { lines.push("config: " + JSON.stringify(JSON.parse(d.config), null, 1)); } catch (e) { /* no config */ }
    $("detail-text").textContent = lines.join("\n");
  } catch (e) { $("detail-text").textContent = e.message; }
}

$("runs-refresh").addEventListener("click", loadRuns);
$("overlay").addEventListener("click", async () => {
  const paths = [...document.querySelectorAll("#runs-table tbody input:checked")].map((b) => b.value);
  const series = [], legend = [];
  let lb = null, label = "z_LB";
  for (const [k, path] of paths.entries()) {
    try {
      const c = await api("/api/runs/curve?" + new URLSearchParams({ path, max_points: 2000 }));
      const color = COLORS[k % COLORS.length];
      series.push({ x: c.iteration, y: c.z_reference, color });
      legend.push(`<span style="color:${color}">&#9632;</span> ${path.replace(/[<>&]/g, "")}`);
      if (c.z_lb != null && (lb === null || c.z_lb < lb)) lb = c.z_lb, label = c.z_lb_label || "z_LB";
    } catch (e) { legend.push(path + ": " + e.message); }
  }
  drawChart($("overlay-chart"), series, lb, label);
  $("overlay-legend").innerHTML = legend.join(" &nbsp; ");
});

// ---- start ----
(async () => {
  const info = await api("/api/info");
  $("workspace").textContent = info.workspace;
  defaultType.strategy = info.default_strategy;
  defaultType.objective = info.default_objective;
  specs = await api("/api/options");
  buildOptions();
  await loadFiles();
})();
