// What every part of the page uses: element look-up, the JSON API, numbers as text, options of a
// select. Text goes into the page through textContent only (names of files come from anyone).

export const $ = (id) => document.getElementById(id);

export async function api(path, body, raw) {
  const init = body === undefined ? {} : { method: "POST", body: raw ? body : JSON.stringify(body),
    headers: { "Content-Type": raw ? "application/octet-stream" : "application/json" } };
  const res = await fetch(path, init);
  const data = await res.json().catch(() => ({ error: "HTTP " + res.status }));
  if (!res.ok) { const e = new Error(data.error || "HTTP " + res.status); e.data = data; throw e; }
  return data;
}

export function fmt(v, d) { return v === null || v === undefined || !isFinite(v) ? "-" : Number(v).toFixed(d); }

export function addOption(select, value, text) {
  const o = document.createElement("option");
  o.value = value;
  o.textContent = text || value;
  select.appendChild(o);
  return o;
}

// An element holding text, for the places that build small pieces of the page.
export function textElement(tag, text, className) {
  const e = document.createElement(tag);
  e.textContent = text;
  if (className) e.className = className;
  return e;
}

// A job's pause, resume and stop buttons (ids PREFIX + "pause", ...) for its state.
export function setJobButtons(prefix, state, paused) {
  const running = state === "running";
  $(prefix + "pause").disabled = !running || paused;
  $(prefix + "resume").disabled = !running || !paused;
  $(prefix + "stop").disabled = !running;
}

// Follows a job's Server-Sent Events until it ends; returns the EventSource, which the caller
// closes to stop following it sooner.
export function followJob(id, onState) {
  const source = new EventSource(`/api/jobs/${id}/events`);
  source.addEventListener("state", (ev) => {
    const s = JSON.parse(ev.data);
    onState(s);
    if (s.state !== "running") source.close();
  });
  return source;
}
