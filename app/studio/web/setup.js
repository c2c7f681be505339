// The Set up tab: the config the page makes from its controls (the option controls of options.js,
// the guide, the shapes and the JSON box), checked by the server as it changes; the workspace's
// guides and shapes, uploads; the config saved, downloaded or loaded.
import { $, api, addOption } from "./dom.js";
import { TYPED, activeControls, controlValue, defaultTypeOf, isTypePicker, setControl, showSections, typePickerId } from "./options.js";

const BUILTINS = ["builtin:triangle", "builtin:square", "builtin:circle", "builtin:leaf"];
const DEFAULT_SHAPES = ["builtin:triangle", "builtin:square", "builtin:circle"];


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

// The config the page shows; throws {pointer, message} when the JSON box does not parse.
export function buildConfig() {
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
    if ($(typePickerId(block))) $(typePickerId(block)).value = typed ? b.type : defaultTypeOf(block);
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
export function scheduleCheck() { clearTimeout(checkTimer); checkTimer = setTimeout(checkConfig, 250); }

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

export async function loadFiles() {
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
  } catch { /* the check reports it */ }
  try {
    const g = await api("/api/guide?" + q);
    $("guide-image").src = "/api/guide.png?" + q;
    $("guide-info").textContent = `${g.path}: ${g.native_width}x${g.native_height}, rendered at ${g.width}x${g.height}; z_LB = ${g.z_lb.toFixed(5)}`;
  } catch (e) { err.textContent = e.message; }
  scheduleCheck();
}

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

// Wires the tab's controls; once, before loadFiles.
export function initSetup() {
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
}
