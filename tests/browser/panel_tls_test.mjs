// Browser test of the operator panel over TLS with two operators and a viewer, in headless
// Chromium: three browser contexts on the https:// panel (the server's certificate is the
// test's own, self-signed: ignoreHTTPSErrors).
//
//   node tests/browser/panel_tls_test.mjs --url https://127.0.0.1:PORT/ --token TOKEN
//        --operator NAME --cert-operator NAME2 --cert CERT.pem --cert-key KEY.pem --out DIR
//        [--chromium /usr/bin/chromium]
//
// NAME commands with TOKEN; NAME2 with the client certificate CERT.pem (its CN) alone.
// Steps: a the pages load over https and their WebSockets over wss; b NAME unlocks (authorised
// as NAME); b2 NAME2's page is authorised by its certificate, no token; c the viewer's command
// buttons, the emergency stop's too, are disabled, and a wrong token leaves it a viewer; d the
// viewer's own WebSocket, bypassing the page, sends an emergency stop and a start: both are
// refused by the panel, never sent; e NAME starts a dive (confirmed), NAME2 holds it, NAME
// stops it with the emergency stop, one click, no confirmation; f NAME acknowledges the
// emergency stop's alarm, which then names them; g the command log every page shows names the
// operator of each command. The rig must be ready for a start. Prints "ok X: ..."
// or "FAIL X: ..." per step, writes DIR/panel_tls_test.json and screenshots, exits 1 on any
// failure (2 on bad arguments).
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';

const require = createRequire(process.env.HIL_JS_DIR
  ? path.join(path.resolve(process.env.HIL_JS_DIR), 'package.json')
  : new URL('../js/package.json', import.meta.url));
const { chromium } = require('playwright-core');

const COMMAND_BUTTONS = ['#start', '#hold', '#resume', '#abort', '#estop'];
const VIEWER_REFUSAL = 'not authorised';

/** Parses --name value pairs; exits 2 when a required one is missing. */
function parseArgs(argv) {
  const opts = { chromium: process.env.HIL_CHROMIUM || '/usr/bin/chromium' };
  for (let i = 0; i < argv.length; i += 2) {
    const name = argv[i];
    if (!name.startsWith('--') || argv[i + 1] === undefined) {
      console.error(`panel_tls_test: expected --name value, got "${name}"`);
      process.exit(2);
    }
    opts[name.slice(2)] = argv[i + 1];
  }
    for (const required of ['url', 'token', 'operator', 'cert-operator', 'cert', 'cert-key', 'out']) {
    if (!opts[required]) {
            console.error(`panel_tls_test: --${required} is required (usage: --url URL --token TOKEN --operator NAME ` +
        '--cert-operator NAME2 --cert CERT.pem --cert-key KEY.pem --out DIR [--chromium PATH])');
      process.exit(2);
    }
  }
  return opts;
}

/** Waits until the text of `selector` is exactly `text`. */
async function waitText(page, selector, text, timeout) {
  try {
    await page.waitForFunction(([sel, want]) => document.querySelector(sel)?.textContent.trim() === want,
      [selector, text], { timeout, polling: 'raf' });
  } catch {
    const now = await page.locator(selector).textContent({ timeout: 1000 }).catch(() => null);
    throw new Error(`${selector} is not "${text}" within ${timeout} ms (it says ${JSON.stringify(now?.trim())})`);
  }
}

/** The command buttons whose disabled state is not `disabled`. */
async function buttonsNot(page, disabled) {
  const wrong = [];
  for (const sel of COMMAND_BUTTONS) {
    if ((await page.locator(sel).isDisabled({ timeout: 1000 })) !== disabled) wrong.push(sel);
  }
  return wrong;
}

/**
 * A page in a context of its own (its own storage: nothing shared with the others), presenting
 * `clientCertificates` (Playwright's option) to the server if given.
 */
async function openPage(browser, url, name, pageErrors, sockets, clientCertificates = undefined) {
  const context = await browser.newContext({ ignoreHTTPSErrors: true, viewport: { width: 1400, height: 900 },
    clientCertificates });
  const page = await context.newPage();
  page.setDefaultTimeout(5000);
  page.on('pageerror', (e) => pageErrors.push(`${name}: ${e.message}`));
  page.on('websocket', (ws) => sockets.push(ws.url()));
  await page.goto(url, { timeout: 10000, waitUntil: 'load' });
  await waitText(page, '#conn-state', 'connected', 5000);
  return page;
}

/**
 * From the viewer's page, bypassing its buttons: a WebSocket of its own to the panel, the
 * messages sent as they are, and every command_result with their request ids collected.
 */
async function sendBypassingThePage(page, messages) {
  return page.evaluate(async (msgs) => {
    const ws = new WebSocket(`wss://${location.host}/ws`);
    const results = {};
    const want = msgs.map((m) => m.request_id);
    await new Promise((resolve, reject) => {
      const timer = setTimeout(() => reject(new Error(`answers: ${JSON.stringify(results)}`)), 3000);
      ws.onopen = () => { for (const m of msgs) ws.send(JSON.stringify(m)); };
      ws.onerror = () => reject(new Error('the WebSocket failed'));
      ws.onmessage = (ev) => {
        const m = JSON.parse(ev.data);
        if (m.type === 'command_result' && want.includes(m.request_id)) results[m.request_id] = m;
        if (want.every((id) => results[id])) {
          clearTimeout(timer);
          resolve();
        }
      };
    });
    ws.close();
    return results;
  }, messages);
}

/** Runs the steps in order; returns their results. */
async function run(opts, results) {
  const pageErrors = [];
  const sockets = [];
  const step = async (name, fn) => {
    try {
      const message = await fn();
      results.push({ step: name, ok: true, message });
      console.log(`ok ${name}: ${message}`);
      return true;
    } catch (e) {
      const message = e.message.split('\n')[0];    // Playwright appends a call log
      results.push({ step: name, ok: false, message });
      console.log(`FAIL ${name}: ${message}`);
      return false;
    }
  };
  if (!fs.existsSync(opts.chromium)) {
    throw new Error(`no Chromium at ${opts.chromium} (install chromium, or give --chromium PATH or HIL_CHROMIUM)`);
  }
  const browser = await chromium.launch({ executablePath: opts.chromium, headless: true,
    args: ['--no-sandbox'], timeout: 30000 });
  try {
        let op = null;
    let certOp = null;
    let viewer = null;
    const loaded = await step('a', async () => {
      if (!opts.url.startsWith('https://')) throw new Error(`the panel's URL ${opts.url} is not https://`);
      op = await openPage(browser, opts.url, 'operator', pageErrors, sockets);
            viewer = await openPage(browser, opts.url, 'viewer', pageErrors, sockets);
      const origin = new URL(opts.url).origin;
      certOp = await openPage(browser, opts.url, opts['cert-operator'], pageErrors, sockets,
        [{ origin, certPath: opts.cert, keyPath: opts['cert-key'] }]);
      const plain = sockets.filter((u) => !u.startsWith('wss://'));
      if (sockets.length < 3 || plain.length) throw new Error(`WebSockets ${JSON.stringify(sockets)}: expected wss:// only`);
      for (const page of [op, viewer, certOp]) {
        const protocol = await page.evaluate(() => location.protocol);
        if (protocol !== 'https:') throw new Error(`the page's protocol is ${protocol}`);
      }
            return `the three pages on https, WebSockets ${sockets.join(' ')}`;
    });
    if (!loaded) return;
    const authorised = await step('b', async () => {
      await op.fill('#token', opts.token);
      await op.click('#unlock');
      await waitText(op, '#auth-status', 'authorised', 3000);
      await waitText(op, '#operator-name', `as ${opts.operator}`, 1000);
      const disabled = await buttonsNot(op, false);
      if (disabled.length) throw new Error(`still disabled after unlocking: ${disabled.join(' ')}`);
            return `authorised as ${opts.operator}, command buttons enabled`;
    });
    const certAuthorised = await step('b2', async () => {
      const name = opts['cert-operator'];
      await waitText(certOp, '#auth-status', 'authorised by certificate', 3000);
      await waitText(certOp, '#operator-name', `as ${name}`, 1000);
      if (await certOp.inputValue('#token') !== '') throw new Error('a token was entered');
      const disabled = await buttonsNot(certOp, false);
      if (disabled.length) throw new Error(`disabled for ${name}: ${disabled.join(' ')}`);
      return `authorised as ${name} by the client certificate alone, command buttons enabled`;
    });
    await step('c', async () => {
      const enabled = await buttonsNot(viewer, true);
      if (enabled.length) throw new Error(`enabled for the viewer: ${enabled.join(' ')}`);
      await viewer.fill('#token', 'not-a-token-of-anyone');
      await viewer.click('#unlock');
      await viewer.waitForFunction(() => document.querySelector('#auth-status')?.textContent.startsWith('token refused'),
        null, { timeout: 3000 }).catch(() => { throw new Error('no "token refused" for a wrong token within 3 s'); });
      const after = await buttonsNot(viewer, true);
      if (after.length) throw new Error(`enabled after a wrong token: ${after.join(' ')}`);
      return 'every command button disabled, the emergency stop too; a wrong token leaves it so';
    });
    await step('d', async () => {
      const answers = await sendBypassingThePage(viewer, [
        { type: 'command', request_id: 'viewer-estop', kind: 'emergency_stop' },
        { type: 'command', request_id: 'viewer-start', kind: 'start', target_depth_m: 60, speed_m_per_min: 2.0 },
      ]);
      for (const [id, r] of Object.entries(answers)) {
        if (r.accepted !== false || r.stage !== 'panel' || r.command_id !== 0 || !r.reason.includes(VIEWER_REFUSAL)) {
          throw new Error(`${id}: ${JSON.stringify(r)}, expected refused by the panel ("${VIEWER_REFUSAL}")`);
        }
      }
      if (await viewer.locator('#mission-state').textContent() === 'emergency_stop') {
        throw new Error('the mission shows emergency_stop after the viewer\'s refused one');
      }
      return `both refused: "${answers['viewer-estop'].reason}"`;
    });
        if (!authorised || !certAuthorised) return;
    await step('e', async () => {
      await op.fill('#target-depth', '60');
      await op.fill('#speed', '2.0');
      await op.click('#start');
      await op.click('#confirm-ok', { timeout: 2000 });
            await waitText(op, '#mission-state', 'diving', 3000);
      await certOp.click('#hold');
      await waitText(op, '#mission-state', 'holding', 3000);
      await op.click('#estop');
      const confirmShown = await op.locator('#confirm-text').isVisible();
      await waitText(op, '#mission-state', 'emergency_stop', 2000);
      if (confirmShown) throw new Error('a confirmation was shown for the emergency stop');
            await waitText(viewer, '#mission-state', 'emergency_stop', 2000);
      await waitText(certOp, '#mission-state', 'emergency_stop', 2000);
      await op.screenshot({ path: path.join(opts.out, 'panel_tls_operator.png'), fullPage: true, timeout: 10000 });
      await viewer.screenshot({ path: path.join(opts.out, 'panel_tls_viewer.png'), fullPage: true, timeout: 10000 });
            return `diving, ${opts['cert-operator']} holds, then one click: emergency_stop on every page, no confirmation`;
    });
    await step('f', async () => {
      const alarm = op.locator('#alarms li', { hasText: 'emergency stop by' }).first();
      const viewerAck = viewer.locator('#alarms li', { hasText: 'emergency stop by' }).first().locator('button.ack');
      if (await viewerAck.count() && !(await viewerAck.isDisabled())) throw new Error('the viewer\'s ack button is enabled');
      await alarm.locator('button.ack').click({ timeout: 5000 });
      const by = `acknowledged by hil-monitor/panel/${opts.operator}`;
      await alarm.locator('.ackd', { hasText: by }).waitFor({ timeout: 2000 })
        .catch(() => { throw new Error(`no "${by}" on the alarm within 2 s`); });
      return by;
    });
        await step('g', async () => {
      // Newest first: the emergency stop, the hold, the start.
      const want = [opts.operator, opts['cert-operator'], opts.operator].map((n) => `hil-monitor/panel/${n}`);
      for (const [name, page] of [['operator', op], ['viewer', viewer], ['certificate operator', certOp]]) {
        const issuers = await page.evaluate(() => [...document.querySelectorAll('#command-log tbody tr')]
          .map((tr) => tr.children[1]?.textContent));
        if (JSON.stringify(issuers) !== JSON.stringify(want)) {
          throw new Error(`the ${name}'s command log names ${JSON.stringify(issuers)}, expected ${JSON.stringify(want)}`);
        }
      }
      return `every command log names ${want.join(', ')} (newest first)`;
    });
    await step('page', async () => {
      if (pageErrors.length) throw new Error(`uncaught errors in the panel: ${pageErrors.join(' | ')}`);
            return 'no uncaught errors in any page';
    });
  } finally {
    await browser.close();
  }
}

const opts = parseArgs(process.argv.slice(2));
fs.mkdirSync(opts.out, { recursive: true });
const steps = [];
try {
  await run(opts, steps);
} catch (e) {
  steps.push({ step: 'browser', ok: false, message: e.message.split('\n')[0] });
  console.log(`FAIL browser: ${e.message.split('\n')[0]}`);
}
fs.writeFileSync(path.join(opts.out, 'panel_tls_test.json'), JSON.stringify({ steps }, null, 2) + '\n');
const failed = steps.filter((s) => !s.ok).length;
console.log(`${steps.length - failed} passed, ${failed} failed`);
process.exit(failed || steps.length === 0 ? 1 : 0);
