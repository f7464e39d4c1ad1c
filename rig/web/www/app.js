// Operator panel and monitoring view of hil-monitor.
//
// One WebSocket to the serving hil-monitor (/ws on the same host and port) carries JSON messages
// of the panel protocol: the server sends hello, snapshot, alarms, commands, auth_result,
// command_result, ack_result and error; the panel sends auth, command and ack_alarm. The panel only shows
// the limits of a command: the server validates every command and the panel shows its answer.

const HISTORY_POINTS = 12000;      // 10 minutes of snapshots at 20 Hz
const REDRAW_MS = 100;             // charts and tables at most 10 times a second
const RECONNECT_MIN_MS = 500;
const RECONNECT_MAX_MS = 10000;
const STALE_MS = 2000;             // no snapshot for this long: the header says so
const MESSAGES_KEPT = 100;
const CHART_HEIGHT = 220;
const SMALL_CHART_HEIGHT = 120;

const WINCH_LABELS = ['1 tension A1B1', '2 tension A2B2', '3 tension A3B3', '4 tension A4B4',
  '5 mooring', '6 mooring', '7 mooring', '8 mooring'];
const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#17becf'];
const COMMAND_BUTTONS = ['start', 'hold', 'resume', 'abort', 'estop'];

const $ = (id) => document.getElementById(id);

/** Formats a number with `digits` decimals, or a dash when it is missing. */
function fmt(value, digits, unit = '') {
  if (typeof value !== 'number' || !Number.isFinite(value)) return '–';
  return value.toFixed(digits) + (unit ? ' ' + unit : '');
}

/** Sets an element's text only when it changes (keeps the DOM quiet at 20 Hz). */
function setText(el, text) {
  if (el.textContent !== text) el.textContent = text;
}

/** Creates an element with a class and a text. */
function el(tag, className, text) {
  const e = document.createElement(tag);
  if (className) e.className = className;
  if (text !== undefined) e.textContent = text;
  return e;
}

/**
 * Columns of samples on one time axis, bounded to `capacity` points: the oldest tenth is dropped
 * at once when full, so pushing stays cheap and the arrays handed to the charts stay the same.
 */
class History {
  constructor(names, capacity) {
    this.capacity = capacity;
    this.t = [];
    this.cols = new Map(names.map((n) => [n, []]));
  }

  get length() { return this.t.length; }

  get lastTime() { return this.t.length ? this.t[this.t.length - 1] : -Infinity; }

  /** Appends one sample; `values` maps column names to numbers (missing ones become gaps). */
  push(t, values) {
    this.t.push(t);
    for (const [name, col] of this.cols) {
      const v = values[name];
      col.push(typeof v === 'number' && Number.isFinite(v) ? v : null);
    }
    if (this.t.length > this.capacity) {
      const drop = this.t.length - this.capacity + Math.floor(this.capacity / 10);
      this.t.splice(0, drop);
      for (const col of this.cols.values()) col.splice(0, drop);
    }
  }

  clear() {
    this.t.length = 0;
    for (const col of this.cols.values()) col.length = 0;
  }

  /** The uPlot data of the named columns: [t, col1, col2, ...]. */
  data(names) { return [this.t, ...names.map((n) => this.cols.get(n))]; }
}

/** The values of one snapshot, by column name. */
function sampleOf(s) {
  const v = {
    planned: s.mission?.planned_depth_m,
    alpha: s.alpha_deg,
    beta: s.beta_deg,
    sync_tension: s.sync_error_m_per_min?.tension,
    sync_mooring: s.sync_error_m_per_min?.mooring,
    can: s.can_bus_load_pct,
  };
  for (let i = 0; i < 4; i++) v['d' + i] = s.depth_meters_m?.[i];
  for (let i = 0; i < 8; i++) {
    v['ins' + i] = s.instructed_m_per_min?.[i];
    v['mea' + i] = s.measured_m_per_min?.[i];
    v['valve' + i] = s.valve_v?.[i];
  }
  return v;
}

/** The instructed (dashed) and measured series of four winches, from winch `first`. */
function winchSeries(first) {
  const series = [];
  for (let i = first; i < first + 4; i++) {
    const stroke = PALETTE[i - first];
    series.push({ key: 'ins' + i, label: WINCH_LABELS[i] + ' instructed', stroke, dash: [6, 4] });
    series.push({ key: 'mea' + i, label: WINCH_LABELS[i] + ' measured', stroke });
  }
  return series;
}

// Every chart: its container, the unit of its y axis, the narrowest y range it shows (minSpan, in
// that unit: a flat line gets readable ticks) and its series (columns of `samples`).
const CHARTS = [
  { id: 'depth-chart', unit: 'm', invert: true, minSpan: 1, series: [
    { key: 'planned', label: 'planned', stroke: '#000', dash: [8, 4], width: 2 },
    ...[0, 1, 2, 3].map((i) => ({ key: 'd' + i, label: 'depth meter ' + (i + 1), stroke: PALETTE[i] })),
  ] },
  { id: 'attitude-chart', unit: 'deg', limits: true, series: [
    { key: 'alpha', label: 'alpha (heel)', stroke: PALETTE[0] },
    { key: 'beta', label: 'beta (trim)', stroke: PALETTE[1] },
  ] },
  { id: 'tension-chart', unit: 'm/min', minSpan: 0.01, series: winchSeries(0) },
  { id: 'mooring-chart', unit: 'm/min', minSpan: 0.01, series: winchSeries(4) },
  { id: 'sync-chart', unit: 'm/min', minSpan: 0.01, series: [
    { key: 'sync_tension', label: 'tension', stroke: PALETTE[0] },
    { key: 'sync_mooring', label: 'mooring', stroke: PALETTE[1] },
  ] },
  { id: 'valve-chart', unit: 'V', minSpan: 0.01, series: WINCH_LABELS.map((label, i) =>
    ({ key: 'valve' + i, label, stroke: PALETTE[i], dash: i < 4 ? undefined : [6, 4] })) },
  { id: 'can-chart', unit: '%', small: true, minSpan: 5, series: [
    { key: 'can', label: 'CAN bus load', stroke: PALETTE[4] },
  ] },
];

// The live history of every charted value, one point per snapshot.
const samples = new History(CHARTS.flatMap((c) => c.series.map((s) => s.key)), HISTORY_POINTS);

const state = {
  ws: null,
  connected: false,
  authorised: false,
  pendingToken: null,       // sent in the last auth, not answered yet
  acceptedToken: null,      // accepted on an earlier connection: re-sent after a reconnect
  retryMs: RECONNECT_MIN_MS,
  nextRequest: 1,
  requests: new Map(),      // request_id -> its entry in #messages, until its command_result
  lastSnapshotAt: 0,
  framePending: false,
  lastDraw: 0,
  charts: [],               // {def, keys, plot} once uPlot is there
  faults: [],               // the run's faults (hil/fault_event): listed, and marked on the charts
  confirmResolve: null,
};

// What tests (tests/browser/panel_test.mjs) and curious operators can read.
const panel = {
  lastSnapshot: null,
  lastHello: null,
  /** Points in the depth chart (kept also when charts are unavailable). */
  depthPoints: () => samples.length,
};
window.panel = panel;

// ---- charts ----

/** The attitude limits of the last hello, or null. */
function attitudeLimits() {
  return panel.lastHello?.attitude_limits_deg ?? null;
}

/** Draws the safety range (dashed) and the hard limits (solid) of heel and trim. */
/** Each fault's begin and end (hil/fault_event) as a dashed red line across a chart. */
function drawFaults(u) {
  const { ctx } = u;
  const { top, height, left, width } = u.bbox;
  ctx.save();
  ctx.strokeStyle = '#c00000';
  ctx.lineWidth = devicePixelRatio;
  ctx.setLineDash([4 * devicePixelRatio, 3 * devicePixelRatio]);
  for (const f of state.faults) {
    for (const t of [f.began_s, f.ended_s]) {
      if (typeof t !== 'number' || !Number.isFinite(t)) continue;
      const px = Math.round(u.valToPos(t, 'x', true));
      if (px < left || px > left + width) continue;
      ctx.beginPath();
      ctx.moveTo(px, top);
      ctx.lineTo(px, top + height);
      ctx.stroke();
    }
  }
  ctx.restore();
}

function drawLimits(u) {
  const lim = attitudeLimits();
  if (!lim) return;
  const { ctx } = u;
  const { left, width } = u.bbox;
  const lines = [
    [lim.safe_heel, PALETTE[0], [6, 4]], [lim.limit_heel, PALETTE[0], []],
    [lim.safe_trim, PALETTE[1], [6, 4]], [lim.limit_trim, PALETTE[1], []],
  ];
  ctx.save();
  ctx.lineWidth = devicePixelRatio;
  for (const [value, color, dash] of lines) {
    if (typeof value !== 'number') continue;
    ctx.strokeStyle = color;
    ctx.setLineDash(dash.map((d) => d * devicePixelRatio));
    for (const y of [value, -value]) {
      const py = Math.round(u.valToPos(y, 'y', true));
      ctx.beginPath();
      ctx.moveTo(left, py);
      ctx.lineTo(left + width, py);
      ctx.stroke();
    }
  }
  ctx.restore();
}

/** Widens the attitude chart's y range so that the hard limits are always in view. */
function attitudeRange(u, min, max) {
  const lim = attitudeLimits();
  const edge = Math.max(lim?.limit_heel ?? 0, lim?.limit_trim ?? 0);
  const lo = Math.min(min ?? 0, -edge);
  const hi = Math.max(max ?? 0, edge);
  const pad = (hi - lo) * 0.05 || 1;
  return [lo - pad, hi + pad];
}

/** A y range at least `span` wide around the data (a flat depth would otherwise get ticks 0.001 m apart). */
function spanRange(span) {
  return (u, min, max) => {
    if (min == null || max == null) return [0, span];
    const mid = (min + max) / 2;
    const half = Math.max((max - min) * 0.55, span / 2);
    return [mid - half, mid + half];
  };
}

/** A legend value formatter: the value at the cursor, or the latest one when the cursor is away. */
function legendValue(digits) {
  return (u, value, sidx, idx) => {
    if (idx != null) return fmt(value, digits);
    const col = u.data[sidx];
    return fmt(col[col.length - 1], digits);
  };
}

/** The uPlot options of one chart definition. */
function chartOptions(def, width) {
  const y = { auto: true };
  if (def.invert) y.dir = -1;
  if (def.limits) y.range = attitudeRange;
  else if (def.minSpan) y.range = spanRange(def.minSpan);
  return {
    width,
    height: def.small ? SMALL_CHART_HEIGHT : CHART_HEIGHT,
    scales: { x: { time: false }, y },
    axes: [{ label: 'rig time (s)' }, { label: def.unit }],
    series: [
      { label: 't (s)', value: legendValue(1) },
      ...def.series.map((s) => ({
        label: s.label, stroke: s.stroke, dash: s.dash, width: s.width ?? 1, spanGaps: false,
        points: { show: false }, value: legendValue(2),
      })),
    ],
    hooks: { draw: def.limits ? [drawLimits, drawFaults] : [drawFaults] },
  };
}

/** Creates the charts, or shows the banner when uPlot is not there. */
function createCharts() {
  if (typeof window.uPlot !== 'function') {
    const banner = $('banner');
    banner.textContent = 'charts unavailable: uPlot not installed (npm ci --prefix rig/web)';
    banner.hidden = false;
    return;
  }
  for (const def of CHARTS) {
    const box = $(def.id);
    const keys = def.series.map((s) => s.key);
    const plot = new window.uPlot(chartOptions(def, box.clientWidth || 400), samples.data(keys), box);
    state.charts.push({ def, keys, plot });
    new ResizeObserver(() => {
      if (box.clientWidth > 0) plot.setSize({ width: box.clientWidth, height: plot.height });
    }).observe(box);
  }
}

// ---- rendering ----

/** Updates the fixed header from a snapshot, at once (the emergency stop shows without delay). */
function renderHeader(s) {
  const m = s.mission ?? {};
  const st = typeof m.state === 'string' ? m.state : 'unknown';
  setText($('mission-state'), st);
  const header = $('header');
  header.classList.remove(...[...header.classList].filter((c) => c.startsWith('state-')));
  header.classList.add('state-' + st.replace(/[^\w-]/g, '_'));
  setText($('hdr-phase'), m.phase ?? '–');
  setText($('hdr-depth'), fmt(m.depth_m, 2, 'm'));
  setText($('hdr-planned'), fmt(m.planned_depth_m, 2, 'm'));
  setText($('hdr-target'), fmt(m.target_depth_m, 1, 'm'));
  setText($('hdr-speed'), fmt(m.speed_m_per_min, 2, 'm/min'));
  setText($('hdr-time'), fmt(s.t_s, 1, 's'));
}

/** Rebuilds the node health table. */
function renderNodes(nodes) {
  const tbody = $('nodes').tBodies[0];
  const rows = (nodes ?? []).map((n) => {
    const tr = el('tr', n.alive ? '' : 'missing');
    const cells = [n.name, n.role, n.state, n.alive ? 'alive' : 'missing',
      fmt(n.loop_period_ms, 2), fmt(n.jitter_mean_us, 1), fmt(n.jitter_p99_us, 1),
      fmt(n.jitter_max_us, 1), String(n.overruns ?? '–'), String(n.rejected_samples ?? '–')];
    for (const c of cells) tr.append(el('td', '', String(c ?? '–')));
    return tr;
  });
  tbody.replaceChildren(...rows);
}

/** Shows the monitor's own counters and the CAN bus load. */
function renderCounters(s) {
  setText($('mon-received'), String(s.monitor?.samples_received ?? '–'));
  setText($('mon-dropped'), String(s.monitor?.samples_dropped ?? '–'));
  $('mon-dropped').classList.toggle('bad', (s.monitor?.samples_dropped ?? 0) > 0);
  setText($('mon-clients'), String(s.monitor?.clients ?? '–'));
  const load = s.can_bus_load_pct;
  const known = typeof load === 'number' && Number.isFinite(load);
  setText($('can-load'), known ? fmt(load, 1, '%') : 'n/a');
  if (known) $('can-chart').hidden = false;
}

/** Redraws charts and tables, at most every REDRAW_MS, on an animation frame. */
function frame(now) {
  state.framePending = false;
  const wait = state.lastDraw + REDRAW_MS - now;
  if (wait > 0) {
    state.framePending = true;
    setTimeout(() => requestAnimationFrame(frame), wait);
    return;
  }
  state.lastDraw = now;
  for (const c of state.charts) c.plot.setData(samples.data(c.keys));
  const s = panel.lastSnapshot;
  if (s) {
    renderNodes(s.nodes);
    renderCounters(s);
  }
}

/** Asks for a redraw on a coming animation frame. */
function scheduleRedraw() {
  if (!state.framePending) {
    state.framePending = true;
    requestAnimationFrame(frame);
  }
}

/** Shows whether the connection is up and whether snapshots still arrive. */
function renderConnection(text, detail = '') {
  setText($('conn-state'), text);
  setText($('conn-detail'), detail);
  $('header').classList.toggle('offline', text !== 'connected');
}

/** Flags the header when snapshots stopped coming on an open connection. */
function checkStale() {
  if (!state.connected) return;
  const age = performance.now() - state.lastSnapshotAt;
  const stale = state.lastSnapshotAt > 0 && age > STALE_MS;
  setText($('conn-detail'), stale ? `no data for ${(age / 1000).toFixed(0)} s` : '');
  $('header').classList.toggle('stale', stale);
}

/** Enables the command buttons only when connected and authorised. */
function updateControls() {
  const can = state.connected && state.authorised;
  for (const id of COMMAND_BUTTONS) $(id).disabled = !can;
  for (const b of document.querySelectorAll('#alarms button.ack')) b.disabled = !can;
  $('unlock').disabled = !state.connected;
  $('watch-note').hidden = state.authorised;
}

/** Adds an entry at the top of #messages and returns it. */
function addMessage(text, className) {
  const li = el('li', className, text);
  const list = $('messages');
  list.prepend(li);
  while (list.children.length > MESSAGES_KEPT) list.lastElementChild.remove();
  return li;
}

/** Shows the alarm list, newest first, with an acknowledge button per open alarm. */
function renderAlarms(alarms) {
  const items = [...(alarms ?? [])].reverse().map((a) => {
    const li = el('li', 'severity-' + a.severity + (a.acknowledged ? ' acknowledged' : ''));
    li.append(el('span', 'when', fmt(a.t_s, 1, 's')), el('span', 'severity', a.severity),
      el('span', 'source', `${a.source} #${a.code}`), el('span', 'text', a.text));
    if (a.acknowledged) {
      li.append(el('span', 'ackd', `acknowledged${a.acknowledged_by ? ' by ' + a.acknowledged_by : ''}`));
    } else {
      const b = el('button', 'ack', 'acknowledge');
      b.type = 'button';
      b.disabled = !(state.connected && state.authorised);
      b.addEventListener('click', () => {
        if (send({ type: 'ack_alarm', id: a.id })) b.disabled = true;
      });
      li.append(b);
    }
    return li;
  });
  $('alarms').replaceChildren(...items);
}

/** Shows the faults of the run in plan order, and marks them on the charts. */
function renderFaults(faults) {
  state.faults = Array.isArray(faults) ? faults : [];
  const items = state.faults.map((f) => {
    const li = el('li', typeof f.ended_s === 'number' ? 'fault ended' : 'fault active');
    const span = typeof f.ended_s === 'number'
      ? `${fmt(f.began_s, 1, 's')} to ${fmt(f.ended_s, 1, 's')}` : `since ${fmt(f.began_s, 1, 's')}`;
    li.append(el('span', 'when', span), el('span', 'kind', `#${f.index} ${f.kind}`), el('span', 'target', f.target));
    return li;
  });
  $('faults').replaceChildren(...items);
  for (const c of state.charts) c.plot.redraw(false);
}

/** Shows the command log, newest first. */
function renderCommands(commands) {
  const rows = [...(commands ?? [])].reverse().map((c) => {
    const tr = el('tr', 'outcome-' + c.outcome);
    const start = c.kind === 'start';
    for (const v of [c.command_id, c.issuer, c.kind, start ? fmt(c.target_depth_m, 1) : '',
      start ? fmt(c.speed_m_per_min, 2) : '', c.outcome, c.stage, c.reason]) {
      tr.append(el('td', '', String(v ?? '')));
    }
    return tr;
  });
  $('command-log').tBodies[0].replaceChildren(...rows);
}

/** Shows the ranges of hello.panel_limits beside the start inputs (they do not block). */
function applyLimits(limits) {
  if (!limits) return;
  const set = (input, hint, lo, hi, unit) => {
    $(input).min = lo;
    $(input).max = hi;
    setText($(hint), `(${lo}–${hi} ${unit})`);
  };
  set('target-depth', 'depth-range', limits.min_depth_m, limits.max_depth_m, 'm');
  set('speed', 'speed-range', limits.min_speed_m_per_min, limits.max_speed_m_per_min, 'm/min');
}

// ---- protocol ----

/** Sends one message; false when the connection is not open. */
function send(msg) {
  if (!state.ws || state.ws.readyState !== WebSocket.OPEN) return false;
  state.ws.send(JSON.stringify(msg));
  return true;
}

/** Sends a command and shows it as pending in #messages until its command_result. */
function sendCommand(kind, params, description) {
  const request_id = 'r' + state.nextRequest++;
  if (!send({ type: 'command', request_id, kind, ...params })) {
    addMessage(`${description}: not sent, disconnected`, 'refused local');
    return;
  }
  const entry = addMessage(`${description}: sent (${request_id}), waiting for the answer`, 'pending');
  state.requests.set(request_id, { entry, description });
}

/** Shows a command_result in the entry of its request (or a new one). */
function onCommandResult(r) {
  const req = state.requests.get(r.request_id);
  state.requests.delete(r.request_id);
  const description = req?.description ?? `request ${r.request_id ?? '?'}`;
  const verdict = r.accepted ? 'accepted' : 'refused';
  const id = r.command_id ? ` (command ${r.command_id})` : '';
  const text = `${description}: ${verdict} by ${r.stage}${id}: ${r.reason ?? ''}`;
  const entry = req?.entry ?? addMessage('', '');
  entry.textContent = text;
  entry.className = verdict;
}

/** Handles the answer to auth. */
function onAuthResult(r) {
  // The operator the session commands as: a wrong token on an authorised session leaves it so.
  const operator = typeof r.operator === 'string' ? r.operator : '';
  state.authorised = r.ok === true || operator !== '';
  if (r.ok === true) {
    state.acceptedToken = state.pendingToken;
    setText($('auth-status'), 'authorised');
  } else if (state.authorised) {
    setText($('auth-status'), `token refused: ${r.reason ?? ''}; still authorised`);
  } else {
    state.acceptedToken = null;
    setText($('auth-status'), `token refused: ${r.reason ?? ''}`);
  }
  setText($('operator-name'), state.authorised ? `as ${operator}` : '');
  $('auth-status').className = state.authorised ? 'ok' : 'bad';
  state.pendingToken = null;
  updateControls();
}

/** Takes one snapshot: header now, charts and tables on the next redraw. */
function onSnapshot(s) {
  panel.lastSnapshot = s;
  state.lastSnapshotAt = performance.now();
  renderHeader(s);
  // One point per new rig time (snapshots may repeat the latest ground truth's time).
  if (typeof s.t_s === 'number' && Number.isFinite(s.t_s) && s.t_s !== samples.lastTime) {
    if (s.t_s < samples.lastTime) samples.clear();   // a new run: its time starts again
    samples.push(s.t_s, sampleOf(s));
  }
  scheduleRedraw();
}

/** Dispatches one server message by its type. */
function onMessage(msg) {
  switch (msg.type) {
    case 'hello':
      panel.lastHello = msg;
      applyLimits(msg.panel_limits);
      setText($('hdr-scenario'), `${msg.scenario ?? '?'} (${msg.mode ?? '?'})`);
      for (const c of state.charts) if (c.def.limits) c.plot.redraw(false);
      // A client certificate of an operator: the session commands from the start.
      if (typeof msg.operator === 'string' && msg.operator !== '') {
        state.authorised = true;
        setText($('auth-status'), 'authorised by certificate');
        setText($('operator-name'), `as ${msg.operator}`);
        $('auth-status').className = 'ok';
        updateControls();
      }
      break;
    case 'snapshot': onSnapshot(msg); break;
    case 'alarms': renderAlarms(msg.alarms); break;
    case 'faults': renderFaults(msg.faults); break;
    case 'commands': renderCommands(msg.commands); break;
    case 'auth_result': onAuthResult(msg); break;
    case 'command_result': onCommandResult(msg); break;
    case 'error': addMessage(`server: ${msg.reason ?? 'error'}`, 'refused error'); break;
    case 'ack_result':
      if (!msg.ok) addMessage(`acknowledging alarm ${msg.id}: ${msg.reason ?? 'refused'}`, 'refused');
      break;
    default: break;   // a newer server's message: ignored
  }
}

/** Opens the WebSocket; on close, reconnects with exponential backoff. */
function connect() {
  renderConnection('connecting');
  const scheme = location.protocol === 'https:' ? 'wss:' : 'ws:';
  const ws = new WebSocket(`${scheme}//${location.host}/ws`);
  state.ws = ws;
  ws.addEventListener('open', () => {
    state.connected = true;
    state.retryMs = RECONNECT_MIN_MS;
    renderConnection('connected');
    // The token accepted before, or one entered whose answer never came (the server closes a
    // connection that has not authenticated in time when every viewer slot is taken): sent at
    // once, before anything else.
    const token = state.acceptedToken ?? state.pendingToken;
    if (token) {
      state.pendingToken = token;
      send({ type: 'auth', token });
    }
    updateControls();
  });
  ws.addEventListener('message', (ev) => {
    let msg;
    try {
      msg = JSON.parse(ev.data);
    } catch {
      console.warn('panel: a message that is not JSON', ev.data);
      return;
    }
    onMessage(msg);
  });
  ws.addEventListener('close', (ev) => {
    state.ws = null;
    state.connected = false;
    state.authorised = false;
    setText($('operator-name'), '');
    for (const { entry, description } of state.requests.values()) {
      entry.textContent = `${description}: no answer, the connection closed (outcome unknown: see the command log)`;
      entry.className = 'lost';
    }
    state.requests.clear();
    if (state.acceptedToken) setText($('auth-status'), 'reconnecting: the token will be sent again');
    updateControls();
    const delay = state.retryMs * (0.8 + 0.4 * Math.random());
    state.retryMs = Math.min(state.retryMs * 2, RECONNECT_MAX_MS);
    // The server's reason, when it closed the connection itself (e.g. too many wrong tokens).
    const why = ev.reason ? `${ev.reason}; ` : '';
    renderConnection('disconnected', `${why}retry in ${(delay / 1000).toFixed(1)} s`);
    setTimeout(connect, delay);
  });
}

// ---- controls ----

/** Shows the confirmation dialog; resolves true on Confirm, false on Cancel or Escape. */
function confirmInPage(text) {
  setText($('confirm-text'), text);
  $('confirm').hidden = false;
  $('confirm-cancel').focus();
  return new Promise((resolve) => { state.confirmResolve = resolve; });
}

/** Closes the confirmation dialog with an answer. */
function closeConfirm(answer) {
  if (!state.confirmResolve) return;
  $('confirm').hidden = true;
  const resolve = state.confirmResolve;
  state.confirmResolve = null;
  resolve(answer);
}

/** Start: confirm in the page, then send the values as typed (the server judges the range). */
async function onStart() {
  const depthText = $('target-depth').value.trim();
  const speedText = $('speed').value.trim();
  const depth = Number(depthText);
  const speed = Number(speedText);
  if (depthText === '' || speedText === '' || !Number.isFinite(depth) || !Number.isFinite(speed)) {
    addMessage('start: target depth and speed must be numbers', 'refused local');
    return;
  }
  const description = `start a dive to ${depthText} m at ${speedText} m/min`;
  if (await confirmInPage(`Start a dive to ${depthText} m at ${speedText} m/min?`)) {
    sendCommand('start', { target_depth_m: depth, speed_m_per_min: speed }, description);
  }
}

/** Wires the buttons and inputs. */
function bindControls() {
  $('unlock').addEventListener('click', () => {
    const token = $('token').value.trim();
    state.pendingToken = token;
    if (send({ type: 'auth', token })) setText($('auth-status'), 'checking the token');
  });
  $('token').addEventListener('keydown', (e) => { if (e.key === 'Enter') $('unlock').click(); });
  $('start').addEventListener('click', onStart);
  for (const kind of ['hold', 'resume', 'abort']) {
    $(kind).addEventListener('click', () => sendCommand(kind, {}, kind));
  }
  $('estop').addEventListener('click', () => sendCommand('emergency_stop', {}, 'EMERGENCY STOP'));
  $('confirm-ok').addEventListener('click', () => closeConfirm(true));
  $('confirm-cancel').addEventListener('click', () => closeConfirm(false));
  document.addEventListener('keydown', (e) => { if (e.key === 'Escape') closeConfirm(false); });
}

createCharts();
bindControls();
updateControls();
setInterval(checkStale, 500);
connect();
