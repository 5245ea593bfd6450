// The built-in page of maglev-live: a Foxglove WebSocket client (subprotocol
// foxglove.websocket.v1) that plots the key signals of the run, shows the run's state from the
// maglev/live/run channel, and drives a recording's playback through the protocol's
// parameters. Samples are read from their CDR bytes with the layouts of /api/run.json.
"use strict";

// What the page has received and drawn (read by the tests; also handy in the console).
const live = (window.maglevLive = {
  connected: false, closed: false, channels: 0, subscribed: 0, messages: 0, samples: 0,
  runStates: 0, timeNs: 0, draws: 0, pointsDrawn: 0, panels: 0, errors: [],
});

// Panels per IDL type: which columns, how scaled, in what unit. Types not listed get a
// generic panel of their first few floating-point columns.
const PANELS = {
  "maglev::bogie::PlantState": [
    { title: "Pole gaps", unit: "mm", scale: 1e3, columns: ["pole_gap_m[0]", "pole_gap_m[1]", "pole_gap_m[2]", "pole_gap_m[3]"], labels: ["pole 1", "pole 2", "pole 3", "pole 4"] },
    { title: "Centre gap z", unit: "mm", scale: 1e3, columns: ["z_m"], labels: ["z"] },
    { title: "Pitch α and roll β", unit: "mrad", scale: 1e3, columns: ["alpha_rad", "beta_rad"], labels: ["α", "β"] },
  ],
  "maglev::bogie::GapMeasurement": [
    { title: "Measured gaps", unit: "mm", scale: 1e3, columns: ["gap_m[0]", "gap_m[1]", "gap_m[2]", "gap_m[3]"], labels: ["sensor 1", "sensor 2", "sensor 3", "sensor 4"] },
  ],
  "maglev::bogie::CoilCurrent": [
    { title: "Coil currents", unit: "A", scale: 1, columns: ["current_a[0]", "current_a[1]", "current_a[2]", "current_a[3]"], labels: ["coil 1", "coil 2", "coil 3", "coil 4"] },
  ],
  "maglev::bogie::CoilCommand": [
    { title: "Coil voltage commands", unit: "V", scale: 1, columns: ["voltage_v[0]", "voltage_v[1]", "voltage_v[2]", "voltage_v[3]"], labels: ["coil 1", "coil 2", "coil 3", "coil 4"] },
  ],
  "maglev::maggy::MagnetState": [
    { title: "Magnet position x, y, z", unit: "mm", scale: 1e3, columns: ["position_m[0]", "position_m[1]", "position_m[2]"], labels: ["x", "y", "z"] },
    { title: "Attitude ψ, θ", unit: "mrad", scale: 1e3, columns: ["euler_rad[0]", "euler_rad[1]"], labels: ["ψ (roll)", "θ (pitch)"] },
  ],
  "maglev::maggy::FieldMeasurement": [
    { title: "Field readings", unit: "mT", scale: 1e3, columns: ["field_t[0]", "field_t[1]", "field_t[2]", "field_t[3]", "field_t[4]", "field_t[5]", "field_t[6]", "field_t[7]", "field_t[8]"], labels: ["s1 x", "s1 y", "s1 z", "s2 x", "s2 y", "s2 z", "s3 x", "s3 y", "s3 z"] },
  ],
  "maglev::maggy::SolenoidCurrent": [
    { title: "Solenoid currents", unit: "A", scale: 1, columns: ["current_a[0]", "current_a[1]", "current_a[2]", "current_a[3]"], labels: ["coil 1", "coil 2", "coil 3", "coil 4"] },
  ],
  "maglev::maggy::PwmCommand": [
    { title: "PWM duties", unit: "counts", scale: 1, columns: ["duty[0]", "duty[1]", "duty[2]", "duty[3]"], labels: ["coil 1", "coil 2", "coil 3", "coil 4"] },
  ],
};
const COLORS = ["#1971c2", "#e8590c", "#2f9e44", "#c2255c", "#7048e8", "#0c8599", "#f08c00", "#5c940d", "#862e9c"];
const MAX_POINTS = 4000;  // per panel: the history is thinned (every other point) beyond this

const $ = (id) => document.getElementById(id);
const channels = new Map();       // channel id -> advertised channel
const subscriptions = new Map();  // subscription id -> { channel, panels, runState }
let description = null;
let ws = null;
let nextSubscription = 1;
let lastTimeNs = -1;
const panels = [];

function readerFor(kind) {
  switch (kind) {
    case "f64": return (v, o) => v.getFloat64(o, true);
    case "f32": return (v, o) => v.getFloat32(o, true);
    case "i64": return (v, o) => Number(v.getBigInt64(o, true));
    case "u64": return (v, o) => Number(v.getBigUint64(o, true));
    case "i32": return (v, o) => v.getInt32(o, true);
    case "u32": return (v, o) => v.getUint32(o, true);
    case "i16": return (v, o) => v.getInt16(o, true);
    case "u16": return (v, o) => v.getUint16(o, true);
    case "i8": return (v, o) => v.getInt8(o);
    case "u8": case "bool": return (v, o) => v.getUint8(o);
    default: return null;
  }
}

function makePanel(topic, spec, layout) {
  const byPath = new Map(layout.map((c) => [c.path, c]));
  const fields = spec.columns.map((path) => byPath.get(path)).filter(Boolean);
  if (fields.length === 0) return null;
  const element = document.createElement("div");
  element.className = "panel";
  const heading = document.createElement("h3");
  heading.textContent = `${spec.title} `;
  const small = document.createElement("small");
  small.textContent = `${spec.unit} · ${topic}`;
  heading.appendChild(small);
  element.appendChild(heading);
  $("plots").appendChild(element);
  const series = [{ label: "t (s)" }];
  fields.forEach((_, i) => series.push({ label: spec.labels[i] ?? fields[i].path, stroke: COLORS[i % COLORS.length], width: 1.25 }));
  const plot = new uPlot({
    width: Math.max(300, element.clientWidth - 16), height: 200, series,
    scales: { x: { time: false } }, legend: { live: false },
    axes: [{ label: "simulated time (s)" }, { label: spec.unit, size: 60 }],
    cursor: { drag: { x: true, y: false } },
  }, [[], ...fields.map(() => [])], element);
  const panel = {
    plot, element, dirty: false, stride: 1, seen: 0,
    fields: fields.map((f) => ({ offset: f.offset, read: readerFor(f.kind) })),
    scale: spec.scale, data: [[], ...fields.map(() => [])],
  };
  panels.push(panel);
  live.panels = panels.length;
  return panel;
}

function genericSpec(layout) {
  const columns = layout.filter((c) => (c.kind === "f64" || c.kind === "f32") && !c.path.startsWith("stamp.")).slice(0, 4);
  return { title: "", unit: "", scale: 1, columns: columns.map((c) => c.path), labels: columns.map((c) => c.path) };
}

function addSample(panel, timeNs, view) {
  panel.seen += 1;
  if (panel.seen % panel.stride !== 0) return;
  const d = panel.data;
  d[0].push(timeNs * 1e-9);
  for (let i = 0; i < panel.fields.length; ++i) {
    const f = panel.fields[i];
    d[i + 1].push(f.offset < view.byteLength ? f.read(view, f.offset) * panel.scale : null);
  }
  if (d[0].length > MAX_POINTS) {  // thin the history: keep every other point, sample half as often
    for (let i = 0; i < d.length; ++i) d[i] = d[i].filter((_, k) => k % 2 === 0);
    panel.stride *= 2;
  }
  panel.dirty = true;
}

function clearPlots() {
  for (const panel of panels) {
    panel.data = panel.data.map(() => []);
    panel.stride = 1;
    panel.seen = 0;
    panel.dirty = true;
  }
}

function draw() {
  for (const panel of panels) {
    if (!panel.dirty) continue;
    panel.dirty = false;
    panel.plot.setData(panel.data);
    live.draws += 1;
    live.pointsDrawn += panel.data[0].length;
  }
}
setInterval(draw, 150);
window.addEventListener("resize", () => {
  for (const panel of panels) panel.plot.setSize({ width: Math.max(300, panel.element.clientWidth - 16), height: 200 });
});

function fmt(value, digits = 3) {
  return typeof value === "number" && Number.isFinite(value) ? value.toFixed(digits) : "–";
}

function showRunState(state) {
  live.runStates += 1;
  live.lastRunState = state;
  $("run-state").textContent = state.state ?? "–";
  $("step").textContent = `${state.step ?? "–"} / ${state.total_steps ?? "–"}`;
  $("sim-time").textContent = `${fmt(state.sim_time_s, 4)} / ${fmt(state.duration_s, 3)} s`;
  $("rtf").textContent = fmt(state.real_time_factor, 3);
  $("rate").textContent = fmt(state.steps_per_s, 0);
  $("slowest").textContent = state.slowest ?? "–";
  const body = $("participants").querySelector("tbody");
  body.replaceChildren();
  for (const p of state.participants ?? []) {
    const row = document.createElement("tr");
    const cells = [p.name, p.state, p.completed_step, p.lag_steps, p.detail];
    cells.forEach((text, i) => {
      const cell = document.createElement("td");
      cell.textContent = text ?? "";
      if (i === 1) cell.className = `state-${p.state}`;
      if (i === 4) cell.className = "detail";
      row.appendChild(cell);
    });
    body.appendChild(row);
  }
  $("pacing").textContent = state.pacing ? JSON.stringify(state.pacing, null, 1) : (state.mode === "recording" ? "recording" : "lockstep (as fast as the run goes)");
  const events = $("events");
  events.replaceChildren();
  const list = state.events ?? [];
  if (list.length === 0) {
    const li = document.createElement("li");
    li.className = "none";
    li.textContent = "none";
    events.appendChild(li);
  }
  for (const e of list) {
    const li = document.createElement("li");
    li.textContent = `step ${e.step}: ${e.what}`;
    if (/fail|abort/.test(e.what)) li.className = "bad";
    events.appendChild(li);
  }
  const clients = state.clients ?? [];
  $("connection").textContent = `${clients.length} client(s); page: ${live.samples} samples, ${live.draws} draws` +
    (state.feed ? `\nfeed: ${state.feed.batches} batches, ${state.feed.samples} samples` : "") +
    clients.map((c) => `\n#${c.id} ${c.peer}: sent ${c.sent_messages}, dropped ${c.dropped}`).join("");
  if (state.playback) {
    $("playback").hidden = false;
    $("play").textContent = state.playback.paused ? "play" : "pause";
    const span = state.playback.end_s - state.playback.start_s;
    if (!seeking && span > 0) $("seek").value = (state.playback.position_s - state.playback.start_s) / span;
    $("loop").checked = state.playback.loop;
    if (document.activeElement !== $("speed")) $("speed").value = String(state.playback.rate);
    live.playback = state.playback;
  }
}

function setParameters(parameters) {
  if (!ws || ws.readyState !== WebSocket.OPEN) return;
  ws.send(JSON.stringify({ op: "setParameters", parameters, id: `page-${Date.now()}` }));
}
let seeking = false;
$("play").addEventListener("click", () => setParameters([{ name: "playback.paused", value: !(live.playback?.paused ?? false) }]));
$("speed").addEventListener("change", (e) => setParameters([{ name: "playback.rate", value: Number(e.target.value), type: "float64" }]));
$("loop").addEventListener("change", (e) => setParameters([{ name: "playback.loop", value: e.target.checked }]));
$("seek").addEventListener("input", () => { seeking = true; });
$("seek").addEventListener("change", (e) => {
  seeking = false;
  const p = live.playback;
  if (!p) return;
  setParameters([{ name: "playback.position_s", value: p.start_s + Number(e.target.value) * (p.end_s - p.start_s), type: "float64" }]);
});

function subscribeAll() {
  if (!description) return;
  const wanted = [];
  const layoutOf = new Map((description.topics ?? []).map((t) => [t.channel, t]));
  for (const [id, channel] of channels) {
    if ([...subscriptions.values()].some((s) => s.channel === id)) continue;
    const topic = layoutOf.get(id);
    let entry = null;
    if (id === description.run_channel) {
      entry = { channel: id, runState: true, panels: [] };
    } else if (topic && topic.layout) {
      const specs = PANELS[channel.schemaName] ?? [genericSpec(topic.layout)];
      entry = { channel: id, runState: false, panels: specs.map((s) => makePanel(channel.topic, s, topic.layout)).filter(Boolean) };
      if (entry.panels.length === 0) entry = null;
    }
    if (!entry) continue;
    const sub = nextSubscription++;
    subscriptions.set(sub, entry);
    wanted.push({ id: sub, channelId: id });
  }
  if (wanted.length) ws.send(JSON.stringify({ op: "subscribe", subscriptions: wanted }));
  live.subscribed = subscriptions.size;
}

const textDecoder = new TextDecoder();
function onBinary(buffer) {
  const view = new DataView(buffer);
  const op = view.getUint8(0);
  if (op === 2) {
    const t = Number(view.getBigUint64(1, true));
    if (lastTimeNs >= 0 && t + 1e6 < lastTimeNs) clearPlots();  // a seek back (or a new run)
    lastTimeNs = t;
    live.timeNs = t;
    return;
  }
  if (op !== 1) return;
  live.messages += 1;
  const sub = subscriptions.get(view.getUint32(1, true));
  if (!sub) return;
  const timeNs = Number(view.getBigUint64(5, true));
  const payload = new DataView(buffer, 13);
  if (sub.runState) {
    showRunState(JSON.parse(textDecoder.decode(payload)));
    return;
  }
  live.samples += 1;
  for (const panel of sub.panels) addSample(panel, timeNs, payload);
}

function onText(text) {
  const message = JSON.parse(text);
  switch (message.op) {
    case "serverInfo":
      $("mode").textContent = message.metadata?.mode ?? "live";
      $("mode").className = `badge ${message.metadata?.mode ?? "live"}`;
      break;
    case "advertise":
      for (const c of message.channels) channels.set(c.id, c);
      live.channels = channels.size;
      subscribeAll();
      break;
    case "unadvertise":
      for (const id of message.channelIds) channels.delete(id);
      break;
    case "status":
      if (message.level >= 2) live.errors.push(message.message);
      break;
  }
}

async function start() {
  description = await (await fetch("api/run.json", { cache: "no-store" })).json();
  $("scenario").textContent = description.mode === "recording" ? `${description.scenario} (recording)` : description.scenario;
  document.title = `maglev live · ${description.scenario}`;
  ws = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/`, ["foxglove.websocket.v1"]);
  ws.binaryType = "arraybuffer";
  ws.onopen = () => { live.connected = true; };
  ws.onclose = () => {
    live.connected = false;
    live.closed = true;
    $("mode").textContent = "disconnected (the run or the server ended)";
    $("mode").className = "badge closed";
  };
  ws.onmessage = (event) => {
    try {
      if (typeof event.data === "string") onText(event.data);
      else onBinary(event.data);
    } catch (error) {
      live.errors.push(String(error));
    }
  };
}
start().catch((error) => { live.errors.push(String(error)); $("mode").textContent = `error: ${error}`; });
