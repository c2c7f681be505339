// The option controls, made from GET /api/options: the listing `lightplan options --json` prints
// (docs/options.md), which comes from the describe()s the readers use. One fieldset per section;
// the strategy sections, which share /strategy, show only for the chosen type (and the section a
// "moves"-like key picks). A control writes its key into the config only when it differs from
// the default, so the config says what the artist changed and nothing else.
"use strict";

let specs = { sections: [] };
let defaultStrategy = "";  // GET /api/info's default_strategy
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

// The section's strategy name ("cell_heuristic" for strategy/cell_heuristic/...), or null.
function strategyOf(section) { const p = section.id.split("/"); return p[0] === "strategy" && p[1] !== "budget" ? p[1] : null; }
function strategySections() { return specs.sections.filter((s) => s.select && s.select.type); }

function buildOptions() {
  const root = $("options");
  root.textContent = "";
  for (const section of specs.sections) {
    if (section.id === "strategy/budget") root.appendChild(strategyPicker());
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
      input.addEventListener("change", () => { if (section.rest && section.rest.key === o.key) showSections(); scheduleCheck(); });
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

// The type picker, before the strategy sections: it chooses which of them show.
function strategyPicker() {
  const fs = document.createElement("fieldset");
  const legend = document.createElement("legend");
  legend.textContent = "strategy";
  const pick = document.createElement("select");
  pick.id = "strategy-type";
  pick.dataset.pointer = "/strategy/type";
  pick.dataset.type = "choice";
  pick.dataset.default = JSON.stringify(null);  // always written: the config says which it runs
  for (const s of strategySections()) { const opt = document.createElement("option"); opt.textContent = s.select.type; pick.appendChild(opt); }
  pick.value = defaultStrategy;
  pick.addEventListener("change", () => { showSections(); scheduleCheck(); });
  const row = optionRow("type", pick);
  row.querySelector(".help").textContent = "the search method; its options below";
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

// Which strategy sections apply: the chosen type's, its sub-sections, and the section its rest key picks.
function showSections() {
  const type = $("strategy-type") ? $("strategy-type").value : null;
  const wanted = new Set();
  const chosen = specs.sections.find((s) => s.select && s.select.type === type);
  if (chosen && chosen.rest) {
    const picker = document.querySelector(`#options [data-pointer="${chosen.pointer}/${chosen.rest.key}"]`);
    const picked = chosen.rest.sections[picker ? picker.value : ""];
    if (picked) wanted.add(picked.split("/")[1]);
  }
  for (const fs of document.querySelectorAll("#options fieldset[data-section]")) {
    const section = specs.sections.find((s) => s.id === fs.dataset.section);
    const name = strategyOf(section);
    const on = name === null || name === type || (wanted.has(name) && section.id === "strategy/" + name);
    fs.hidden = !on;
    for (const input of fs.querySelectorAll("[data-pointer]")) input.disabled = !on;
  }
}

function activeControls() { return [...document.querySelectorAll("#options [data-pointer]")].filter((i) => !i.disabled); }

// The control's value for the config, or undefined when it is the default (or empty: absent).
function controlValue(input) {
  const def = JSON.parse(input.dataset.default);
  if (input.type === "checkbox") return input.checked === def ? undefined : input.checked;
  const t = input.value.trim();
  if (t === "") return undefined;
  let v = t;
  if (input.dataset.type === "integer" || input.dataset.type === "number") v = isFinite(Number(t)) ? Number(t) : t;  // the server says what is wrong
  // Arrays and objects with no section of their own ("objective") are edited as JSON.
  else if (input.dataset.type === "array" || input.dataset.type === "object") { try { v = JSON.parse(t); } catch (e) { v = t; } }
  if (input.id === "strategy-type") return v;
  return JSON.stringify(v) === JSON.stringify(def) ? undefined : v;
}

function setControl(input, v) {
  if (input.type === "checkbox") input.checked = !!v;
  else input.value = showValue(v);
}
