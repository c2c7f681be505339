// The z curves, drawn by uPlot (uPlot.iife.min.js, loaded before the modules: its one global,
// `uPlot`). A chart owns three view controls: x as iterations or wall time, x linear or log, y as z
// or z over the curve's reference (z_LB, density's z_ht or in_motion's z_est). Dragging across
// zooms x, a double click zooms out; the legend reads the values under the cursor. The chart's
// uPlot is the host element's `chart` (tests read what it draws there).

import { addOption, textElement } from "./dom.js";

const uPlot = globalThis.uPlot;
const kBandFill = "rgba(29,95,168,0.18)";

function readout(digits) { return (u, v) => (v === null || v === undefined ? "-" : Number(v).toPrecision(digits)); }
function integerReadout(u, v) { return v === null || v === undefined ? "-" : String(Math.round(v)); }

// One curve's rows as x and y columns for the view; log x leaves out x <= 0.
function curveColumns(c, view) {
  const xs = view.x === "wall_s" ? c.wall_s : c.iteration;
  const scale = view.y === "ratio" ? (c.reference > 0 ? 1 / c.reference : null) : 1;
  const keep = [];
  for (let i = 0; i < xs.length; i++) if (view.xscale !== "log" || xs[i] > 0) keep.push(i);
  const col = (a) => keep.map((i) => (scale === null || a[i] === null ? null : a[i] * scale));
  return { x: keep.map((i) => xs[i]), z: col(c.z), lo: c.z_min ? col(c.z_min) : null, hi: c.z_max ? col(c.z_max) : null };
}

// The dashed line the curves are read against: the lowest reference in z, 1 in z / reference.
function boundOf(curves, view) {
  if (view.y === "ratio") return { value: 1, label: "1 = " + (curves[0] ? curves[0].reference_label : "z_LB") };
  let best = null;
  for (const c of curves) if (c.reference > 0 && (best === null || c.reference < best.reference)) best = c;
  return best ? { value: best.reference, label: best.reference_label } : null;
}

// The view's selects, PREFIX-x, PREFIX-xscale and PREFIX-y, in a row above the chart.
function viewControls(prefix) {
  const row = document.createElement("div");
  row.className = "chart-view";
  const choices = { x: [["iteration", "iteration"], ["wall_s", "wall time"]], xscale: [["linear", "linear"], ["log", "log"]],
                    y: [["z", "z"], ["ratio", "z / reference"]] };
  for (const [key, options] of Object.entries(choices)) {
    const select = document.createElement("select");
    select.id = `${prefix}-${key}`;
    select.setAttribute("aria-label", { x: "x axis", xscale: "x scale", y: "y axis" }[key]);
    for (const [value, text] of options) addOption(select, value, text);
    row.append(key === "xscale" ? "" : key + " ", select);
  }
  row.append(textElement("span", "drag to zoom, double-click to zoom out", "muted"));
  return row;
}

export class CurveChart {
  // host: the element the chart goes in; prefix: the ids of its controls (PREFIX-x, -xscale, -y).
  constructor(host, prefix) {
    this.host = host;
    this.prefix = prefix;
    this.curves = [];
    this.plot = null;
    this.key = "";
    this.zoomed = false;
    host.before(viewControls(prefix));
    for (const k of ["x", "xscale", "y"])
      document.getElementById(`${prefix}-${k}`).addEventListener("change", () => { this.key = ""; this.zoomed = false; this.draw(); });
  }

  view() {
    const v = (k) => document.getElementById(`${this.prefix}-${k}`).value;
    return { x: v("x"), xscale: v("xscale"), y: v("y") };
  }

  // curves: [{label, color, iteration, wall_s, z, z_min?, z_max?, reference, reference_label}]
  show(curves) {
    this.curves = curves;
    this.draw();
  }

  draw() {
    const view = this.view();
    const bound = boundOf(this.curves, view);
    const band = this.curves.length === 1 && this.curves[0].z_min;
    const { data, series } = band ? this.bandData(view, bound) : this.joinedData(view, bound);
    const key = JSON.stringify([view, series.map((s) => s.label)]);
    if (key !== this.key || !this.plot) {
      if (this.plot) this.plot.destroy();
      this.plot = new uPlot(this.options(view, series, band), data, this.host);
      this.host.chart = this.plot;
      this.key = key;
    } else this.plot.setData(data, !this.zoomed);
    const width = this.fitWidth();
    if (Math.abs(this.plot.width - width) > 4) this.plot.setSize({ width, height: 360 });
  }

  // The column's width, up to 640 px (640 while the tab is hidden and has none).
  fitWidth() {
    const w = this.host.parentElement ? this.host.parentElement.clientWidth : 0;
    return w > 0 ? Math.max(320, Math.min(640, w - 2)) : 640;
  }

  // One curve: z, its z_min..z_max band, the bound.
  bandData(view, bound) {
    const c = this.curves[0], cols = curveColumns(c, view);
    const series = [{ label: c.label, stroke: c.color, width: 1.5, value: readout(6) },
                    { label: "z_min", stroke: kBandFill, value: readout(6) },
                    { label: "z_max", stroke: kBandFill, value: readout(6) }];
    const data = [cols.x, cols.z, cols.lo, cols.hi];
    if (bound) { series.push(boundSeries(bound)); data.push(cols.x.map(() => bound.value)); }
    return { data, series };
  }

  // Several curves on one x: uPlot.join aligns them, the gaps spanned.
  joinedData(view, bound) {
    const tables = this.curves.map((c) => { const cols = curveColumns(c, view); return [cols.x, cols.z]; });
    const data = tables.length ? uPlot.join(tables) : [[]];
    const series = this.curves.map((c) => ({ label: c.label, stroke: c.color, width: 1.5, spanGaps: true, value: readout(6) }));
    if (bound && tables.length) { series.push(boundSeries(bound)); data.push(data[0].map(() => bound.value)); }
    return { data, series };
  }

  options(view, series, band) {
    const xLabel = view.x === "wall_s" ? "wall time (s)" : "iteration";
    const reference = this.curves[0] ? this.curves[0].reference_label : "z_LB";
    return {
      width: this.fitWidth(), height: 360,
      scales: { x: { time: false, distr: view.xscale === "log" ? 3 : 1 } },
      axes: [{ label: xLabel }, { label: view.y === "ratio" ? "z / " + reference : "z", size: 70 }],
      series: [{ label: xLabel, value: view.x === "wall_s" ? readout(4) : integerReadout }, ...series],
      bands: band ? [{ series: [3, 2], fill: kBandFill }] : [],
      cursor: { drag: { x: true, y: false } },
      hooks: {
        setSelect: [(u) => { if (u.select.width > 0) this.zoomed = true; }],
        ready: [(u) => u.over.addEventListener("dblclick", () => { this.zoomed = false; })],
      },
    };
  }
}

function boundSeries(bound) { return { label: bound.label, stroke: "#b00020", dash: [5, 4], width: 1, value: readout(6) }; }
