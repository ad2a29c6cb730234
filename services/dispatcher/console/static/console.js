// The Sayso console's only script: live updates from the event stream, relative times, and small
// conveniences. Every page works without it (plain links and forms); it only keeps pages current.

const body = document.body;
const live = document.getElementById("live");
const regions = [...document.querySelectorAll("[data-live]")];
const KEEPALIVE_GRACE_MS = 40000; // the server pings every 15 s: two missed pings and a margin

// -- the connection indicator ------------------------------------------------------------------------
function setLive(state, text) {
  if (!live) return;
  live.dataset.state = state;
  live.querySelector(".text").textContent = text;
}

// -- times ---------------------------------------------------------------------------------------------
function ago(date) {
  const s = Math.max(0, (Date.now() - date.getTime()) / 1000);
  if (s >= 86400) return `${Math.round(s / 86400)} d ago`;
  if (s >= 3600) return `${Math.round(s / 3600)} h ago`;
  if (s >= 60) return `${Math.round(s / 60)} min ago`;
  return `${Math.round(s)} s ago`;
}

function localTime(date) {
  const p = (n) => String(n).padStart(2, "0");
  return `${date.getFullYear()}-${p(date.getMonth() + 1)}-${p(date.getDate())} ` +
    `${p(date.getHours())}:${p(date.getMinutes())}:${p(date.getSeconds())}`;
}

function refreshTimes(root = document) {
  for (const t of root.querySelectorAll("time[datetime]")) {
    const date = new Date(t.dateTime);
    if (Number.isNaN(date.getTime())) continue;
    if (t.hasAttribute("data-ago")) {
      t.textContent = ago(date);
      t.title = localTime(date);
    } else if (!t.dataset.local) {
      t.dataset.local = "1";
      t.title = t.textContent; // the server's UTC stays readable on hover
      t.textContent = localTime(date);
    }
  }
}

// -- live regions: re-fetch their server-rendered HTML when an event concerns them ----------------------
let timer = null;
let refreshing = false;
let again = false;

function schedule(delay = 120) {
  if (timer !== null) return;
  timer = setTimeout(refresh, delay); // a burst of events becomes one refresh
}

async function refresh() {
  timer = null;
  if (refreshing) { again = true; return; }
  refreshing = true;
  try {
    for (const region of regions) await refreshRegion(region);
  } finally {
    refreshing = false;
    if (again) { again = false; schedule(300); }
  }
}

async function refreshRegion(region) {
  let response;
  try {
    response = await fetch(region.dataset.live, { credentials: "same-origin", headers: { Accept: "text/html" } });
  } catch {
    return; // the stream's own error handling says we are disconnected
  }
  if (response.status === 401) { location.reload(); return; } // the session ended: the login page
  if (!response.ok) return;
  const html = await response.text();
  const before = new Set([...region.querySelectorAll("[data-incident]")].map((e) => e.dataset.incident));
  const focused = document.activeElement?.closest?.("[data-incident]")?.dataset.incident;
  region.innerHTML = html;
  for (const row of region.querySelectorAll("tr[data-incident]")) {
    if (before.size && !before.has(row.dataset.incident)) row.classList.add("arrived");
  }
  if (focused) region.querySelector(`[data-incident="${CSS.escape(focused)}"] a`)?.focus();
  refreshTimes(region);
}

function concerns(kind, data) {
  if (kind === "resync") return true;
  const incident = regions.map((r) => r.dataset.incident).find(Boolean);
  if (!incident) return kind === "incident"; // the list: any incident change
  return (kind === "incident" || kind === "delivery") && data.incident_id === incident;
}

// -- the event stream -----------------------------------------------------------------------------------
let source = null;
let lastSeen = Date.now();
let wasDown = false;

function connect() {
  const url = body.dataset.events;
  if (!url || !("EventSource" in window)) return;
  source = new EventSource(url);
  source.onopen = () => {
    lastSeen = Date.now();
    setLive("live", "Live");
    if (wasDown) schedule(0); // events may have been missed: reload what is shown
    wasDown = false;
  };
  source.onerror = () => {
    wasDown = true;
    setLive("down", "Disconnected — reconnecting…");
    if (source.readyState === EventSource.CLOSED) setTimeout(recover, 3000); // refused: is the session gone?
  };
  for (const kind of ["incident", "decision", "delivery", "resync", "ping"]) {
    source.addEventListener(kind, (event) => {
      lastSeen = Date.now();
      if (kind === "ping") return;
      let data = {};
      try { data = JSON.parse(event.data); } catch { /* an event without JSON still means "something changed" */ }
      if (regions.length && concerns(kind, data)) schedule();
    });
  }
}

async function recover() {
  try {
    const r = await fetch(regions[0]?.dataset.live || location.href, { credentials: "same-origin" });
    if (r.status === 401) { location.reload(); return; }
  } catch { /* still down */ }
  source?.close();
  connect();
}

// A connection can die without closing (a network that drops packets): no ping for too long, start over.
setInterval(() => {
  if (source && source.readyState === EventSource.OPEN && Date.now() - lastSeen > KEEPALIVE_GRACE_MS) {
    source.close();
    wasDown = true;
    setLive("down", "Disconnected — reconnecting…");
    connect();
  }
}, 5000);

// -- forms ------------------------------------------------------------------------------------------------
for (const input of document.querySelectorAll("input[data-remember]")) {
  const key = `sayso.${input.dataset.remember}`;
  if (!input.value) input.value = localStorage.getItem(key) || "";
  input.form?.addEventListener("submit", () => { if (input.value.trim()) localStorage.setItem(key, input.value.trim()); });
}
for (const form of document.querySelectorAll("form[data-tz]")) {
  form.addEventListener("submit", () => {
    const until = form.querySelector("input[name=until]");
    const offset = form.querySelector("input[name=tz_offset]");
    if (until && offset && until.value) offset.value = String(new Date(until.value).getTimezoneOffset());
  });
}
// Opening one action closes the others, and focuses its first field.
const actions = [...document.querySelectorAll(".actions details")];
for (const d of actions) {
  d.addEventListener("toggle", () => {
    if (!d.open) return;
    for (const other of actions) if (other !== d) other.open = false;
    const fields = [...d.querySelectorAll("input:not([type=hidden]):not([type=checkbox]), textarea, select")];
    (fields.find((f) => !f.value) || fields[0])?.focus();
  });
}

refreshTimes();
setInterval(() => refreshTimes(), 10000);
connect();
