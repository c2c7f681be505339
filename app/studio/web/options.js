// The option controls, made from GET /api/options: the listing `lightplan options --json` prints
// (docs/options.md), which comes from the describe()s the readers use. One fieldset per section;
// the sections of a typed block (/strategy, /objective), which share its pointer, show only for the
// type its picker chose (and the section a "moves"-like key picks). A control writes its key into the config only when it differs from
// the default, so the config says what the artist changed and nothing else.
import { $ } from "./dom.js";

let specs = { sections: [] };
let onChange = () => {};
// The blocks whose sections a "type" chooses, with each picker's help; defaults from GET /api/info.
export const TYPED = { strategy: "the search method; its options below", objective: "what z measures; its options below" };
const defaultType = { strategy: "", objective: "" };
export function defaultTypeOf(block) { return defaultType[block]; }
// Keys the page sets with its own controls (the guide picker and the shape list), and objects
// that are sections of their own or only JSON can say.
const OWN_CONTROLS = new Set(["/guide", "/guide/path", "/guide/channel", "/guide/invert", "/guide/aspect", "/shapes",
                              "/layers", "/metadata"]);

function optionId(sectionId, key) { return "opt-" + (sectionId + "/" + key).replace(/[^A-Za-z0-9_]/g, "-"); }

function rangeText(o) {
  const r = [];
  if (o.min !== null && o.min !== undefined) r.push((o.min_exclusive ? ">" : ">=") + " " + o.min);
  if (o.max !== null && o.max !== undefined) r.push((o.max_exclusive ? "<" : "<=") + " " + o.max);
  return r.length ? " [" + r.join(", ") + "]" : "";
}

function controlFor(section, o) {
  let input;
  if (o.choices && o.choices.length) {
    input = document.createElement("select");
    if (o.default === null) input.appendChild(document.createElement("option"));  // absent
    for (const c of o.choices) { const opt = document.createElement("option"); opt.textContent = c; input.appendChild(opt); }
    input.value = o.default === null ? "" : o.default;
  } else if (o.type === "boolean") {
    input = document.createElement("input");
    input.type = "checkbox";
    input.checked = !!o.default;
  } else {
    input = document.createElement("input");
    input.type = "text";
    input.value = showValue(o.default);
    input.size = o.type === "array" ? 16 : o.type === "object" ? 28 : 10;
  }
  input.id = optionId(section.id, o.key);
  input.dataset.pointer = section.pointer + "/" + o.key;
  input.dataset.type = o.type;
  input.dataset.default = JSON.stringify(o.default);
  return input;
}

function showValue(v) { return v === null || v === undefined ? "" : typeof v === "object" ? JSON.stringify(v) : String(v); }

// The typed block and type a section belongs to ({block: "strategy", type: "cell_heuristic"} for
// strategy/cell_heuristic/...), or null for a section every config shows (strategy/budget).
function typedOf(section) {
  const p = section.id.split("/");
  return p[0] in TYPED && p.length > 1 && p[1] !== "budget" ? { block: p[0], type: p[1] } : null;
}
function typeSections(block) { return specs.sections.filter((s) => s.select && s.select.type && s.id.startsWith(block + "/")); }
export function typePickerId(block) { return block + "-type"; }
export function isTypePicker(input) { return input.dataset.picker === "type"; }

// The controls for `listing` (GET /api/options) under #options; `defaults` names each typed
// block's default type (GET /api/info), `changed` runs after any control changed.
export function buildOptions(listing, defaults, changed) {
  specs = listing;
  Object.assign(defaultType, defaults);
  onChange = changed;
  const root = $("options");
  root.textContent = "";
  const picked = new Set();
  for (const section of specs.sections) {
    const block = section.id.split("/")[0];
    if (block in TYPED && section.id !== block && !picked.has(block)) { picked.add(block); root.appendChild(typePicker(block)); }
    const fs = document.createElement("fieldset");
    fs.dataset.section = section.id;
    const legend = document.createElement("legend");
    legend.textContent = section.id + ": " + section.title;
    legend.title = section.help || "";
    fs.appendChild(legend);
    let shown = 0;
    for (const o of section.options) {
      const pointer = section.pointer + "/" + o.key;
      if (OWN_CONTROLS.has(pointer) || o.section) continue;  // an object with a section: that section's fieldset
      const input = controlFor(section, o);
      input.addEventListener("change", () => { if (section.rest && section.rest.key === o.key) showSections(); onChange(); });
      const row = optionRow(o.key + (o.unit ? " (" + o.unit + ")" : ""), input);
      row.querySelector(".help").textContent = (o.help || "") + rangeText(o) + (o.note && !(o.help || "").includes(o.note) ? " (" + o.note + ")" : "") +
                                               (o.absent ? "; empty: " + o.absent : "");
      fs.appendChild(row);
      ++shown;
    }
    if (shown) root.appendChild(fs);
  }
  showSections();
}

// A typed block's picker, before its sections: it chooses which of them show.
function typePicker(block) {
  const fs = document.createElement("fieldset");
  const legend = document.createElement("legend");
  legend.textContent = block;
  const pick = document.createElement("select");
  pick.id = typePickerId(block);
  pick.dataset.pointer = "/" + block + "/type";
  pick.dataset.type = "choice";
  pick.dataset.picker = "type";
  pick.dataset.default = JSON.stringify(null);  // always written: the config says which it runs
  for (const s of typeSections(block)) { const opt = document.createElement("option"); opt.textContent = s.select.type; pick.appendChild(opt); }
  pick.value = defaultType[block];
  pick.addEventListener("change", () => { showSections(); onChange(); });
  const row = optionRow("type", pick);
  row.querySelector(".help").textContent = TYPED[block];
  fs.append(legend, row);
  return fs;
}

function optionRow(text, input) {
  const row = document.createElement("div");
  row.className = "option";
  const label = document.createElement("label");
  label.textContent = text;
  const help = document.createElement("span");
  help.className = "help";
  const err = document.createElement("div");
  err.className = "error";
  if (input) { label.htmlFor = input.id; err.dataset.for = input.dataset.pointer; row.append(label, input, help, err); }
  else row.append(label, help, err);
  return row;
}

// Which sections of each typed block apply: the chosen type's, its sub-sections, and the section
// its rest key picks.
export function showSections() {
  const type = {}, wanted = {};
  for (const block of Object.keys(TYPED)) {
    type[block] = $(typePickerId(block)) ? $(typePickerId(block)).value : null;
    wanted[block] = new Set();
    const chosen = typeSections(block).find((s) => s.select.type === type[block]);
    if (chosen && chosen.rest) {
      const picker = document.querySelector(`#options [data-pointer="${chosen.pointer}/${chosen.rest.key}"]`);
      const picked = chosen.rest.sections[picker ? picker.value : ""];
      if (picked) wanted[block].add(picked.split("/")[1]);
    }
  }
  for (const fs of document.querySelectorAll("#options fieldset[data-section]")) {
    const section = specs.sections.find((s) => s.id === fs.dataset.section);
    const t = typedOf(section);
    const on = t === null || t.type === type[t.block] || (wanted[t.block].has(t.type) && section.id === t.block + "/" + t.type);
    fs.hidden = !on;
    for (const input of fs.querySelectorAll("[data-pointer]")) input.disabled = !on;
  }
}

export function activeControls() { return [...document.querySelectorAll("#options [data-pointer]")].filter((i) => !i.disabled); }

// The control's value for the config, or undefined when it is the default (or empty: absent).
export function controlValue(input) {
  const def = JSON.parse(input.dataset.default);
  if (input.type === "checkbox") return input.checked === def ? undefined : input.checked;
  const t = input.value.trim();
  if (t === "") return undefined;
  let v = t;
  if (input.dataset.type === "integer" || input.dataset.type === "number") v = isFinite(Number(t)) ? Number(t) : t;  // the server says what is wrong
  // Arrays and objects with no section of their own ("objective") are edited as JSON.
  else if (input.dataset.type === "array" || input.dataset.type === "object") { try { v = JSON.parse(t); } catch { v = t; } }
  if (isTypePicker(input)) return v;
  return JSON.stringify(v) === JSON.stringify(def) ? undefined : v;
}

export function setControl(input, v) {
  if (input.type === "checkbox") input.checked = !!v;
  else input.value = showValue(v);
}
