// The Optimize tab: start a run and follow one job (its live reference, curve and numbers), pause,
// resume and stop it. The job picker lists this studio's optimize jobs and says which one the tab
// shows; on load the tab attaches to the newest running one, so a reload during a run shows it.
import { $, api, fmt, addOption, setJobButtons, followJob } from "./dom.js";
import { buildConfig } from "./setup.js";
import { CurveChart } from "./curve_chart.js";

let shown = null;  // {id, source, rows, version, loading, layer, ended}
let chart = null;

function emptyRows() { return { iteration: [], wall_s: [], z: [], z_min: [], z_max: [] }; }

// A fast run sends thousands of rows a second; drawn whole at every event they froze the page
// (and Selenium with it) within a minute. Past kPageCurve rows every other one goes, the first
// (the starting pattern) and the newest kept, as the server thins its own copy.
const kPageCurve = 4000;
function thinRows(rows) {
  if (rows.z.length <= kPageCurve) return;
  for (const k of Object.keys(rows)) rows[k] = rows[k].filter((_, i, a) => i % 2 === 0 || i === a.length - 1);
}

function jobLabel(s) { return `job ${s.id}: ${s.output} (${s.state}${s.paused ? ", paused" : ""})`; }

function listJob(s) {
  const select = $("job-select");
  const o = [...select.options].find((x) => x.value === String(s.id)) || addOption(select, String(s.id));
  o.textContent = jobLabel(s);
}

function addRows(points) {
  for (const p of points || []) {  // [iteration, evaluations, z_reference, z_min, z_max, wall_s, instances, layer]
    if (p[7] !== shown.layer) { shown.layer = p[7]; shown.rows = emptyRows(); }
    if (p[0] < 0) continue;
    const r = shown.rows;
    r.iteration.push(p[0]); r.z.push(p[2]); r.z_min.push(p[3]); r.z_max.push(p[4]); r.wall_s.push(p[5]);
  }
  thinRows(shown.rows);
}

function showReference(s) {
  if (s.reference_version === shown.version || shown.loading) return;
  shown.loading = true;
  shown.version = s.reference_version;
  const img = new Image(), id = shown.id;
  img.onload = () => {
    shown.loading = false;
    if (id !== shown.id) return;
    $("reference").src = img.src;
    $("reference-info").textContent = `job ${id}: reference after iteration ${s.iteration}`;
  };
  img.onerror = () => { shown.loading = false; };
  img.src = `/api/jobs/${s.id}/reference.png?v=${s.reference_version}`;
}

function onRunState(s) {
  // A button's answer ("running", as the job was when it was asked) can arrive after the stream's
  // final state: once a run has ended, nothing older is shown over it. Nor another job's.
  if (!shown || s.id !== shown.id || shown.ended) return;
  if (s.state !== "running") shown.ended = true;
  addRows(s.points);
  listJob(s);
  $("state").textContent = s.state + (s.paused ? " (paused)" : "") + (s.layers > 1 ? `, layer ${s.layer + 1}/${s.layers}` : "");
  $("iteration").textContent = s.iteration < 0 ? "-" : s.iteration;
  $("evals-rate").textContent = fmt(s.evals_per_s, 0);
  $("instances").textContent = s.instances;
  $("z-value").textContent = s.iteration < -1 ? "-" : fmt(s.z_reference, 6);
  const lb = s.z_lb[s.layer], label = (s.z_lb_label || [])[s.layer] || "z_LB";
  $("z-ratio-label").textContent = "z / " + label;
  $("z-ratio").textContent = lb > 0 ? fmt(s.z_reference / lb, 3) : "-";
  chart.show([{ label: "z_reference", color: "#1d5fa8", ...shown.rows, reference: lb, reference_label: label }]);
  showReference(s);
  setJobButtons("", s.state, s.paused);
  $("opt-warnings").textContent = (s.warnings || []).map((w) => "warning: " + w).join("\n");
  $("start").disabled = s.state === "running";
  if (s.state !== "running") {
    $("opt-message").textContent = s.state + ": " + s.message + " -> " + s.output;
    if (shown.source) shown.source.close();
  }
}

// Shows job state `s` in the tab: a running job is followed (the stream's first event holds its
// rows so far), an ended one read once.
async function showJob(s) {
  if (shown && shown.source) shown.source.close();
  shown = { id: s.id, rows: emptyRows(), version: -1, loading: false, layer: 0, ended: false, source: null };
  listJob(s);
  $("job-select").value = String(s.id);
  $("opt-message").textContent = "";
  $("reference").removeAttribute("src");
  $("reference-info").textContent = "";
  if (s.state === "running") {
    onRunState(s);
    shown.source = followJob(s.id, onRunState);
  } else onRunState(await api(`/api/jobs/${s.id}?since=-2`));
}

// The newest running optimize job of `jobs` (GET /api/jobs), shown; every optimize job listed.
// Returns whether one was running.
export async function attachOptimizeJobs(jobs) {
  const mine = jobs.filter((j) => j.kind === "optimize");
  for (const j of mine) listJob(j);
  const running = mine.filter((j) => j.state === "running").sort((a, b) => Number(b.id) - Number(a.id));
  if (running.length) await showJob(running[0]);
  return running.length > 0;
}

export function initOptimize() {
  chart = new CurveChart($("curve"), "curve");
  addOption($("job-select"), "", "no job");  // until one is started or attached
  $("start").addEventListener("click", async () => {
    $("opt-error").textContent = "";
    $("opt-message").textContent = "";
    let config;
    try { config = buildConfig(); } catch (e) { $("opt-error").textContent = e.message; return; }
    try {
      await showJob(await api("/api/optimize", { config, output: $("run-output").value, force: $("run-force").checked }));
    } catch (e) { $("opt-error").textContent = e.message; }
  });
  for (const action of ["pause", "resume", "stop"])
    $(action).addEventListener("click", async () => { if (shown) onRunState(await api(`/api/jobs/${shown.id}/${action}`, {})); });
  $("job-select").addEventListener("change", async () => {
    if (!$("job-select").value) return;
    try { await showJob(await api(`/api/jobs/${$("job-select").value}`)); } catch (e) { $("opt-error").textContent = e.message; }
  });
}
