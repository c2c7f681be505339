// lightplan studio page, as ES modules without shared state: dom.js (helpers), options.js (the
// option controls), setup.js, optimize.js, animate.js, runs.js (one tab each), curve_chart.js
// (uPlot). Everything goes through the JSON API (docs/studio.md); the controls are made from
// GET /api/options, and every check is the server's (the CLI's readers).
import { $, api } from "./dom.js";
import { buildOptions } from "./options.js";
import { initSetup, loadFiles, scheduleCheck } from "./setup.js";
import { attachOptimizeJobs, initOptimize } from "./optimize.js";
import { attachAnimateJobs, initAnimate, loadAnimInputs } from "./animate.js";
import { initRuns, loadRuns } from "./runs.js";

function showTab(name) {
  for (const t of document.querySelectorAll(".tab")) t.classList.toggle("active", t.dataset.tab === name);
  for (const p of document.querySelectorAll(".panel")) p.classList.toggle("active", p.id === "tab-" + name);
  if (name === "runs") loadRuns();
  if (name === "animate") loadAnimInputs();
}

for (const b of document.querySelectorAll(".tab")) b.addEventListener("click", () => showTab(b.dataset.tab));
initSetup();
initOptimize();
initAnimate();
initRuns();

(async () => {
  const info = await api("/api/info");
  $("workspace").textContent = info.workspace;
  buildOptions(await api("/api/options"), { strategy: info.default_strategy, objective: info.default_objective }, scheduleCheck);
  await loadFiles();
  // A page loaded (or reloaded) while jobs run shows them: the run on its tab, a preview or render on its.
  const { jobs } = await api("/api/jobs");
  const optimizing = await attachOptimizeJobs(jobs), animating = attachAnimateJobs(jobs);
  if (optimizing) showTab("optimize");
  else if (animating) showTab("animate");
})();
