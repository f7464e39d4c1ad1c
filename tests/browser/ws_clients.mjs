// WebSocket clients of hil-monitor's panel (the protocol of /work/notes/panel_protocol.md), with
// the `ws` package (`npm ci --prefix tests/js`, or the folder $HIL_JS_DIR names).
//
// Start a dive as an authorised operator, and wait for hil-master's answer:
//   node ws_clients.mjs start --url http://127.0.0.1:PORT/ --token TOKEN --depth 40 --speed 1.5
//     exits 0 when the command_result of stage "master" says accepted, 1 otherwise.
//
// Watch with many clients at once (the performance line "20 browser clients watching at once
// cost the monitor no dropped DDS samples, and each gets updates at least 10 times a second"):
//   node ws_clients.mjs watch --url URL --out FILE.json [--clients 20] [--seconds 20]
//        [--min-rate 10] [--monitor-pid PID --baseline-s 20 --clk-tck 100]
//     With --monitor-pid, first measures hil-monitor's CPU time (/proc/PID/stat utime+stime)
//     over --baseline-s s with no client of ours, then over the window the clients watch. Opens
//     --clients connections (Origin: the panel's own), and once every one has its hello, counts
//     the snapshots each gets for --seconds s. Fails (exit 1) if a client gets fewer than
//     --min-rate snapshots a second, if monitor.samples_dropped grows from the window's first
//     snapshot to its last, if monitor.clients never reaches --clients, or if a client is closed
//     or refused. Writes FILE.json with the figures; exit 2 on bad arguments.
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';

const require = createRequire(process.env.HIL_JS_DIR
  ? path.join(path.resolve(process.env.HIL_JS_DIR), 'package.json')
  : new URL('../js/package.json', import.meta.url));
const WebSocket = require('ws');

const CONNECT_TIMEOUT_MS = 10000;
const COMMAND_TIMEOUT_MS = 10000;

function usage(message) {
  console.error(`ws_clients: ${message}\n` +
    'usage: ws_clients.mjs start --url URL --token TOKEN --depth M --speed M_PER_MIN\n' +
    '       ws_clients.mjs watch --url URL --out FILE.json [--clients N] [--seconds S] [--min-rate HZ]\n' +
    '                      [--monitor-pid PID --baseline-s S --clk-tck HZ]');
  process.exit(2);
}

/** Parses `mode --name value ...`; checks the required names and the numbers. */
function parseArgs(argv) {
  const [mode, ...rest] = argv;
  if (mode !== 'start' && mode !== 'watch') usage(`expected "start" or "watch", got "${mode ?? ''}"`);
  const opts = { mode, clients: '20', seconds: '20', 'min-rate': '10', 'baseline-s': '20', 'clk-tck': '100' };
  for (let i = 0; i < rest.length; i += 2) {
    if (!rest[i].startsWith('--') || rest[i + 1] === undefined) usage(`expected --name value, got "${rest[i]}"`);
    opts[rest[i].slice(2)] = rest[i + 1];
  }
  const required = mode === 'start' ? ['url', 'token', 'depth', 'speed'] : ['url', 'out'];
  for (const name of required) if (!opts[name]) usage(`--${name} is required`);
  const numbers = mode === 'start' ? ['depth', 'speed']
    : ['clients', 'seconds', 'min-rate', 'baseline-s', 'clk-tck', ...(opts['monitor-pid'] ? ['monitor-pid'] : [])];
  for (const name of numbers) {
    const v = Number(opts[name]);
    if (!Number.isFinite(v) || v < 0) usage(`--${name}: expected a number, got "${opts[name]}"`);
    opts[name] = v;
  }
  try {
    const u = new URL(opts.url);
    opts.origin = u.origin;                                   // http://127.0.0.1:PORT
    opts.wsUrl = `ws://${u.host}/ws`;
  } catch {
    usage(`--url: expected http://HOST:PORT/, got "${opts.url}"`);
  }
  return opts;
}

const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
const nowMs = () => Number(process.hrtime.bigint()) / 1e6;

/** Opens one connection; resolves with the socket once its hello arrived. */
function connect(opts, onMessage) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(opts.wsUrl, { origin: opts.origin, handshakeTimeout: CONNECT_TIMEOUT_MS });
    const timer = setTimeout(() => { ws.terminate(); reject(new Error(`no hello within ${CONNECT_TIMEOUT_MS} ms`)); },
      CONNECT_TIMEOUT_MS);
    ws.on('unexpected-response', (req, res) => {
      clearTimeout(timer);
      reject(new Error(`HTTP ${res.statusCode} on the upgrade of ${opts.wsUrl}`));
      ws.terminate();
    });
    ws.on('error', (e) => { clearTimeout(timer); reject(new Error(`${opts.wsUrl}: ${e.message}`)); });
    ws.on('message', (data) => {
      let msg;
      try { msg = JSON.parse(data.toString()); } catch { msg = { type: '(not JSON)' }; }
      if (msg.type === 'hello') { clearTimeout(timer); resolve(ws); }
      onMessage(msg, ws);
    });
  });
}

/** Waits for the first message `pred` accepts on `ws` (after this call), or throws after `ms`. */
function nextMessage(ws, pred, ms, what) {
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => { ws.off('message', on); reject(new Error(`no ${what} within ${ms} ms`)); }, ms);
    function on(data) {
      let msg;
      try { msg = JSON.parse(data.toString()); } catch { return; }
      if (pred(msg)) { clearTimeout(timer); ws.off('message', on); resolve(msg); }
    }
    ws.on('message', on);
  });
}

/** Authorises with the token and sends a start; resolves with hil-master's command_result. */
async function startDive(opts) {
  const ws = await connect(opts, () => {});
  try {
    const auth = nextMessage(ws, (m) => m.type === 'auth_result', COMMAND_TIMEOUT_MS, 'auth_result');
    ws.send(JSON.stringify({ type: 'auth', token: opts.token }));
    const a = await auth;
    if (!a.ok) throw new Error(`auth refused: ${a.reason}`);
    const request_id = 'load-start';
    const result = nextMessage(ws, (m) => m.type === 'command_result' && m.request_id === request_id,
      COMMAND_TIMEOUT_MS, `command_result for ${request_id}`);
    ws.send(JSON.stringify({ type: 'command', request_id, kind: 'start', target_depth_m: opts.depth,
      speed_m_per_min: opts.speed }));
    const r = await result;
    if (r.stage !== 'master' || !r.accepted) {
      throw new Error(`start refused at stage "${r.stage}": ${r.reason} (${JSON.stringify(r)})`);
    }
    return r;
  } finally {
    ws.close();
  }
}

/** utime + stime of a process, in clock ticks (fields 14 and 15 of /proc/PID/stat). */
function cpuTicks(pid) {
  const stat = fs.readFileSync(`/proc/${pid}/stat`, 'utf8');
  const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');   // fields from 3 on
  return Number(fields[11]) + Number(fields[12]);
}

/** Runs `fn` while measuring the CPU time of `pid`; returns % of one core over the wall time. */
async function cpuPercentOver(pid, clkTck, fn) {
  const t0 = nowMs(), c0 = cpuTicks(pid);
  const value = await fn();
  const t1 = nowMs(), c1 = cpuTicks(pid);
  const pct = ((c1 - c0) / clkTck) / ((t1 - t0) / 1000) * 100;
  return { value, pct: Number(pct.toFixed(1)), cpu_s: (c1 - c0) / clkTck, wall_s: (t1 - t0) / 1000 };
}

const stats = (xs) => ({ min: Math.min(...xs), mean: xs.reduce((a, b) => a + b, 0) / xs.length, max: Math.max(...xs) });
const round = (x, d = 2) => Number(x.toFixed(d));

async function watch(opts) {
  const result = { url: opts.url, clients: opts.clients, window_s: opts.seconds, min_rate_hz: opts['min-rate'],
    ok: false, failures: [] };
  const failures = result.failures;
  const pid = opts['monitor-pid'];
  if (pid) {
    console.log(`baseline: hil-monitor (pid ${pid}) CPU over ${opts['baseline-s']} s with no client of ours`);
    const base = await cpuPercentOver(pid, opts['clk-tck'], () => sleep(opts['baseline-s'] * 1000));
    result.cpu_baseline = { pct_of_one_core: base.pct, cpu_s: round(base.cpu_s), wall_s: round(base.wall_s) };
  }

  // Every client counts its snapshots; the window opens once all of them have their hello.
  let window = null;                 // { start, end } in nowMs()
  const clients = [];
  const closedEarly = [];
  const onMessage = (client) => (msg) => {
    if (msg.type !== 'snapshot' || !window) return;
    const t = nowMs();
    if (t < window.start || t > window.end) return;
    client.count += 1;
    if (msg.t_s !== client.lastT) { client.distinctT += 1; client.lastT = msg.t_s; }
    if (client.last !== null) client.maxGapMs = Math.max(client.maxGapMs, t - client.last);
    client.last = t;
    const sec = Math.floor((t - window.start) / 1000);
    client.perSecond[sec] = (client.perSecond[sec] ?? 0) + 1;
    const m = msg.monitor ?? {};
    if (!window.first) window.first = { t, monitor: m, state: msg.mission?.state };
    window.last = { t, monitor: m, state: msg.mission?.state };
    window.maxClients = Math.max(window.maxClients, Number(m.clients) || 0);
    if (typeof m.samples_dropped !== 'number') window.noDropped += 1;
  };
  const opened = await Promise.allSettled(Array.from({ length: opts.clients }, (_, i) => {
    const client = { i, count: 0, distinctT: 0, lastT: undefined, last: null, maxGapMs: 0, perSecond: [] };
    clients.push(client);
    return connect(opts, onMessage(client)).then((ws) => {
      client.ws = ws;
      ws.on('close', (code) => { if (window && nowMs() < window.end) closedEarly.push(`client ${i} (code ${code})`); });
    });
  }));
  const refused = opened.map((o, i) => o.status === 'rejected' ? `client ${i}: ${o.reason.message}` : null).filter(Boolean);
  if (refused.length) failures.push(`${refused.length} of ${opts.clients} clients not connected: ${refused.join('; ')}`);
  console.log(`${opts.clients - refused.length} of ${opts.clients} clients connected; watching for ${opts.seconds} s`);

  const measure = async () => {
    window = { start: nowMs(), end: nowMs() + opts.seconds * 1000, first: null, last: null, maxClients: 0, noDropped: 0 };
    await sleep(opts.seconds * 1000 + 50);
  };
  if (pid) {
    const w = await cpuPercentOver(pid, opts['clk-tck'], measure);
    result.cpu_with_clients = { pct_of_one_core: w.pct, cpu_s: round(w.cpu_s), wall_s: round(w.wall_s) };
  } else {
    await measure();
  }
  for (const c of clients) c.ws?.close();

  const live = clients.filter((c) => c.ws);
  const rates = live.map((c) => c.count / opts.seconds);
  const whole = Math.floor(opts.seconds);
  const worstSecond = (c) => Math.min(...Array.from({ length: whole }, (_, s) => c.perSecond[s] ?? 0));
  result.per_client = live.map((c) => ({ client: c.i, snapshots: c.count, rate_hz: round(c.count / opts.seconds),
    worst_second: worstSecond(c), max_gap_ms: round(c.maxGapMs, 1),
    new_t_s_hz: round(c.distinctT / opts.seconds) }));
  if (rates.length) {
    const r = stats(rates);
    result.rate_hz = { min: round(r.min), mean: round(r.mean), max: round(r.max) };
    result.worst_second = Math.min(...live.map(worstSecond));
    result.max_gap_ms = round(Math.max(...live.map((c) => c.maxGapMs)), 1);
    // Information only: snapshots whose t_s (the latest ground truth) differs from the previous one.
    result.new_t_s_hz = stats(live.map((c) => c.distinctT / opts.seconds));
    for (const k of Object.keys(result.new_t_s_hz)) result.new_t_s_hz[k] = round(result.new_t_s_hz[k]);
  }
  const first = window.first?.monitor ?? {}, last = window.last?.monitor ?? {};
  result.samples_dropped = { first: first.samples_dropped ?? null, last: last.samples_dropped ?? null };
  result.samples_received = { first: first.samples_received ?? null, last: last.samples_received ?? null };
  result.monitor_clients_max = window.maxClients;
  result.mission_state = { first: window.first?.state ?? null, last: window.last?.state ?? null };

  const slow = result.per_client.filter((c) => c.rate_hz < opts['min-rate']);
  if (slow.length) {
    failures.push(`${slow.length} clients below ${opts['min-rate']} updates/s: ` +
      slow.slice(0, 5).map((c) => `client ${c.client} ${c.rate_hz}/s`).join(', ') + (slow.length > 5 ? ', ...' : ''));
  }
  if (!window.first) failures.push('no snapshot in the window');
  if (window.noDropped) failures.push(`${window.noDropped} snapshots without monitor.samples_dropped`);
  if (typeof first.samples_dropped === 'number' && typeof last.samples_dropped === 'number' &&
      last.samples_dropped > first.samples_dropped) {
    failures.push(`monitor.samples_dropped grew from ${first.samples_dropped} to ${last.samples_dropped}`);
  }
  if (window.maxClients < opts.clients) failures.push(`monitor.clients reached ${window.maxClients}, expected >= ${opts.clients}`);
  if (closedEarly.length) failures.push(`closed during the window: ${closedEarly.join(', ')}`);
  result.ok = failures.length === 0;
  return result;
}

const opts = parseArgs(process.argv.slice(2));
if (opts.mode === 'start') {
  try {
    const r = await startDive(opts);
    console.log(`start to ${opts.depth} m at ${opts.speed} m/min: command ${r.command_id} accepted by hil-master (${r.reason})`);
    process.exit(0);
  } catch (e) {
    console.log(`FAIL start: ${e.message}`);
    process.exit(1);
  }
}

let result;
try {
  result = await watch(opts);
} catch (e) {
  result = { ok: false, failures: [`${e.message}`] };
}
fs.mkdirSync(path.dirname(path.resolve(opts.out)), { recursive: true });
fs.writeFileSync(opts.out, JSON.stringify(result, null, 2) + '\n');
if (result.rate_hz) {
  console.log(`updates per client: min ${result.rate_hz.min}/s, mean ${result.rate_hz.mean}/s, max ${result.rate_hz.max}/s ` +
    `(worst whole second ${result.worst_second}, longest gap ${result.max_gap_ms} ms; ` +
    `snapshots with a new t_s: min ${result.new_t_s_hz.min}/s, mean ${result.new_t_s_hz.mean}/s)`);
}
if (result.samples_dropped) {
  console.log(`monitor.samples_dropped: ${result.samples_dropped.first} at the first snapshot, ` +
    `${result.samples_dropped.last} at the last (samples_received ${result.samples_received.first} -> ` +
    `${result.samples_received.last}); monitor.clients up to ${result.monitor_clients_max}; ` +
    `mission ${result.mission_state.first} -> ${result.mission_state.last}`);
}
if (result.cpu_baseline) {
  console.log(`hil-monitor CPU: ${result.cpu_baseline.pct_of_one_core} % of one core without clients, ` +
    `${result.cpu_with_clients?.pct_of_one_core} % with ${opts.clients} clients`);
}
for (const f of result.failures) console.log(`FAIL: ${f}`);
console.log(result.ok ? `ok: ${opts.clients} clients for ${opts.seconds} s` : 'FAIL: see above');
process.exit(result.ok ? 0 : 1);
