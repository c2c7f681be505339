// The Runs tab: the workspace's run files and sweeps with their summaries, one run's final pattern,
// snapshots and record, and the z curves of the checked runs on one chart.
import { $, api, fmt, textElement } from "./dom.js";
import { CurveChart } from "./curve_chart.js";

const COLORS = ["#1d5fa8", "#c0392b", "#27ae60", "#8e44ad", "#d35400", "#16a085", "#7f8c8d", "#2c3e50"];
let overlayChart = null;

export async function loadRuns() {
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
    try { lines.push("config: " + JSON.stringify(JSON.parse(d.config), null, 1)); } catch { /* no config */ }
    $("detail-text").textContent = lines.join("\n");
  } catch (e) { $("detail-text").textContent = e.message; }
}

$("runs-refresh").addEventListener("click", loadRuns);

// The checked runs' curves (GET /api/runs/curve, at most 2,000 rows each) on one chart; a run that
// cannot be read gets a line of its own under it.
async function overlayChecked() {
  const paths = [...document.querySelectorAll("#runs-table tbody input:checked")].map((b) => b.value);
  const curves = [], failed = [];
  for (const [k, path] of paths.entries()) {
    try {
      const c = await api("/api/runs/curve?" + new URLSearchParams({ path, max_points: 2000 }));
      curves.push({ label: path, color: COLORS[k % COLORS.length], iteration: c.iteration, wall_s: c.wall_s, z: c.z_reference,
                    reference: c.z_lb, reference_label: c.z_lb_label || "z_LB" });
    } catch (e) { failed.push(textElement("div", path + ": " + e.message, "error")); }
  }
  overlayChart.show(curves);
  $("overlay-legend").replaceChildren(...failed);
}

export function initRuns() {
  overlayChart = new CurveChart($("overlay-chart"), "overlay");
  $("runs-refresh").addEventListener("click", loadRuns);
  $("overlay").addEventListener("click", overlayChecked);
}
