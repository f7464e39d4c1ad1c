// Browser test of the operator panel served by hil-monitor (rig/web/www), in headless Chromium.
//
//   node tests/browser/panel_test.mjs --url http://127.0.0.1:PORT/ --token TOKEN --out DIR
//        [--report FILE.html] [--chromium /usr/bin/chromium]
//   node tests/browser/panel_test.mjs --report FILE.html --out DIR [--chromium ...]   (step h only)
//
// The rig behind the panel must be ready for a start (not diving, no latched emergency stop):
// the test starts a dive, holds, resumes, ends with an emergency stop and acknowledges the alarm
// it raised. Prints "ok X: ..." or "FAIL X: ..." per step, writes DIR/panel_test.json
// ({latency_ms, steps}) and the screenshots, and exits 1 on any failure (2 on bad arguments).
// With --report and no --url it only checks the report (step h, no rig and no token needed) and
// writes DIR/report_test.json instead.
// Chromium: --chromium, else $HIL_CHROMIUM, else /usr/bin/chromium. playwright-core:
// `npm ci --prefix tests/js` (or the folder $HIL_JS_DIR names).
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const require = createRequire(process.env.HIL_JS_DIR
  ? path.join(path.resolve(process.env.HIL_JS_DIR), 'package.json')
  : new URL('../js/package.json', import.meta.url));
const { chromium } = require('playwright-core');

const ESTOP_LIMIT_MS = 200;
const COMMAND_BUTTONS = ['#start', '#hold', '#resume', '#abort', '#estop'];

/** Parses --name value pairs; exits 2 when a required one is missing. */
function parseArgs(argv) {
  const opts = { chromium: process.env.HIL_CHROMIUM || '/usr/bin/chromium' };
  for (let i = 0; i < argv.length; i += 2) {
    const name = argv[i];
    if (!name.startsWith('--') || argv[i + 1] === undefined) {
      console.error(`panel_test: expected --name value, got "${name}"`);
      process.exit(2);
    }
    opts[name.slice(2)] = argv[i + 1];
  }
  opts.reportOnly = opts.report !== undefined && opts.url === undefined;
  for (const required of opts.reportOnly ? ['out'] : ['url', 'token', 'out']) {
    if (!opts[required]) {
      console.error(`panel_test: --${required} is required (usage: --url URL --token TOKEN --out DIR ` +
        '[--report FILE.html] [--chromium PATH], or --report FILE.html --out DIR [--chromium PATH])');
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

/** The ids of the command buttons whose disabled state is not `disabled`. */
async function buttonsNot(page, disabled) {
  const wrong = [];
  for (const sel of COMMAND_BUTTONS) {
    if ((await page.locator(sel).isDisabled({ timeout: 1000 })) !== disabled) wrong.push(sel);
  }
  return wrong;
}

/** Fills the start inputs, clicks #start and confirms in the page's dialog. */
async function startDive(page, depth, speed) {
  await page.fill('#target-depth', depth, { timeout: 2000 });
  await page.fill('#speed', speed, { timeout: 2000 });
  await page.click('#start', { timeout: 2000 });
  const text = await page.locator('#confirm-text').textContent({ timeout: 2000 });
  const want = `Start a dive to ${depth} m at ${speed} m/min?`;
  if (text.trim() !== want) throw new Error(`the confirmation says "${text.trim()}", expected "${want}"`);
  await page.click('#confirm-ok', { timeout: 2000 });
}

/** Resolves true if #mission-state shows `text` within `ms`, false if not. */
async function becomesWithin(page, text, ms) {
  return waitText(page, '#mission-state', text, ms).then(() => true, () => false);
}

/**
 * Clicks #estop with a real mouse event (after scrolling to the bottom: it must stay in view) and
 * measures in the page, from just before the click to the MutationObserver seeing
 * "emergency_stop" in #mission-state; also when the click event reached the page, in ms.
 */
async function emergencyStop(page) {
  await page.evaluate(() => window.scrollTo(0, document.body.scrollHeight));
  const box = await page.locator('#estop').boundingBox({ timeout: 2000 });
  const view = page.viewportSize();
  if (!box || box.y < 0 || box.x < 0 || box.y + box.height > view.height || box.x + box.width > view.width) {
    throw new Error(`#estop is not in the viewport after scrolling (box ${JSON.stringify(box)})`);
  }
  await page.evaluate(() => {
    const target = document.querySelector('#mission-state');
    window.__estop = { t0: performance.now(), clicked: null, seen: null };
    document.querySelector('#estop').addEventListener('click', () => {
      window.__estop.clicked = performance.now();
    }, { capture: true, once: true });
    new MutationObserver((records, observer) => {
      if (target.textContent.trim() === 'emergency_stop') {
        window.__estop.seen = performance.now();
        observer.disconnect();
      }
    }).observe(target, { childList: true, characterData: true, subtree: true });
  });
  await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
  await page.waitForFunction(() => window.__estop.seen !== null, null, { timeout: 2000 })
    .catch(() => { throw new Error('#mission-state did not become "emergency_stop" within 2 s'); });
  return page.evaluate(() => ({ total: window.__estop.seen - window.__estop.t0,
    input: (window.__estop.clicked ?? window.__estop.t0) - window.__estop.t0 }));
}

/** Checks that the report's images are there and drawn, and screenshots it. */
async function checkReport(browser, reportFile, outDir) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  try {
    await page.goto(pathToFileURL(path.resolve(reportFile)).href, { timeout: 10000, waitUntil: 'load' });
    const images = await page.evaluate(() => [...document.images].map((i) =>
      ({ src: i.getAttribute('src'), ok: i.complete && i.naturalWidth > 0 })));
    await page.screenshot({ path: path.join(outDir, 'report.png'), fullPage: true, timeout: 10000 });
    if (images.length < 4) throw new Error(`${images.length} <img> in ${reportFile}, expected at least 4`);
    const broken = images.filter((i) => !i.ok).map((i) => i.src);
    if (broken.length) throw new Error(`images not drawn: ${broken.join(', ')}`);
    return `${images.length} images drawn, report.png saved`;
  } finally {
    await page.close();
  }
}

/** Runs the steps in order; returns their results. */
async function run(opts, results) {
  let latency = null;
  const pageErrors = [];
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
  const skip = (names, why) => {
    for (const name of names) {
      results.push({ step: name, ok: false, message: `skipped: ${why}` });
      console.log(`FAIL ${name}: skipped, ${why}`);
    }
  };

  if (!fs.existsSync(opts.chromium)) {
    throw new Error(`no Chromium at ${opts.chromium} (install chromium, or give --chromium PATH or HIL_CHROMIUM)`);
  }
  const browser = await chromium.launch({ executablePath: opts.chromium, headless: true,
    args: ['--no-sandbox'], timeout: 30000 });
  if (opts.reportOnly) {
    try {
      await step('h', () => checkReport(browser, opts.report, opts.out));
    } finally {
      await browser.close();
    }
    return latency;
  }
  try {
    const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
    page.setDefaultTimeout(5000);
    page.on('pageerror', (e) => pageErrors.push(e.message));

    const loaded = await step('a', async () => {
      await page.goto(opts.url, { timeout: 10000, waitUntil: 'load' });
      await waitText(page, '#conn-state', 'connected', 5000);
      const enabled = await buttonsNot(page, true);
      if (enabled.length) throw new Error(`enabled without a token: ${enabled.join(' ')}`);
      return 'connected, command buttons disabled without a token';
    });
    const authorised = loaded && await step('b', async () => {
      await page.fill('#token', opts.token);
      await page.click('#unlock');
      await waitText(page, '#auth-status', 'authorised', 3000);
      const disabled = await buttonsNot(page, false);
      if (disabled.length) throw new Error(`still disabled after unlocking: ${disabled.join(' ')}`);
      return 'authorised, command buttons enabled';
    });
    if (!authorised) {
      if (loaded) skip(['c', 'd', 'e', 'f', 'g'], 'the panel is not authorised');
      else skip(['b', 'c', 'd', 'e', 'f', 'g'], 'the panel did not load');
    } else {
      await step('c', async () => {
        const refusals = () => page.evaluate(() => [...document.querySelectorAll('#messages .refused')]
          .filter((e) => /3\.0|speed/.test(e.textContent)).map((e) => e.textContent.trim()));
        const before = (await refusals()).length;
        await startDive(page, '60', '3.0');
        await page.waitForFunction((n) => [...document.querySelectorAll('#messages .refused')]
          .filter((e) => /3\.0|speed/.test(e.textContent)).length > n, before, { timeout: 2000 })
          .catch(() => { throw new Error('no refusal with "3.0" or "speed" in #messages within 2 s'); });
        if (await becomesWithin(page, 'diving', 1000)) throw new Error('the mission became diving after a refused start');
        return `refused: ${(await refusals())[0]}`;
      });
      await step('d', async () => {
        const points = await page.evaluate(() => window.panel.depthPoints());
        await startDive(page, '60', '2.0');
        await waitText(page, '#mission-state', 'diving', 2000).catch(async (e) => {
          const last = await page.locator('#messages li').first().textContent({ timeout: 1000 }).catch(() => '');
          throw new Error(`${e.message}; last command result: "${last.trim()}"`);
        });
        await page.waitForFunction((n) => window.panel.depthPoints() > n, points, { timeout: 2000 })
          .catch(() => { throw new Error(`the depth chart did not grow from ${points} points within 2 s`); });
        return `diving, depth chart ${points} -> ${await page.evaluate(() => window.panel.depthPoints())} points`;
      });
      await step('e', async () => {
        await page.click('#hold');
        await waitText(page, '#mission-state', 'holding', 2000);
        await page.click('#resume');
        await waitText(page, '#mission-state', 'diving', 2000);
        return 'hold -> holding, resume -> diving';
      });
      await step('f', async () => {
        await page.waitForTimeout(500);    // a few redraws of the resumed dive
        const file = path.join(opts.out, 'panel_diving.png');
        await page.screenshot({ path: file, fullPage: true, timeout: 10000 });
        return `screenshot ${file}`;
      });
      await step('g', async () => {
        const measured = await emergencyStop(page);
        latency = measured.total;
        const shown = `emergency_stop shown ${latency.toFixed(1)} ms after the click ` +
          `(the click event reached the page after ${measured.input.toFixed(1)} ms)`;
        if (latency > ESTOP_LIMIT_MS) throw new Error(`${shown}, limit ${ESTOP_LIMIT_MS} ms`);
        await page.waitForFunction(() => {
          const speeds = window.panel.lastSnapshot?.instructed_m_per_min;
          return Array.isArray(speeds) && speeds.length === 8 && speeds.every((v) => v === 0);
        }, null, { timeout: 2000 }).catch(async () => {
          const speeds = await page.evaluate(() => window.panel.lastSnapshot?.instructed_m_per_min);
          throw new Error(`instructed speeds not all 0 within 2 s: ${JSON.stringify(speeds)}`);
        });
        return `${shown}, instructed speeds 0`;
      });
      await step('i', async () => {
        // The emergency stop raised a critical alarm; acknowledging it marks it by this panel.
        const alarm = page.locator('#alarms li', { hasText: 'emergency stop by' }).first();
        await alarm.locator('button.ack').click({ timeout: 5000 });
        await alarm.locator('.ackd', { hasText: 'acknowledged by' }).waitFor({ timeout: 2000 });
        return `alarm acknowledged: ${(await alarm.locator('.ackd').textContent()).trim()}`;
      });
    }
    if (opts.report) await step('h', () => checkReport(browser, opts.report, opts.out));
    await step('page', async () => {
      if (pageErrors.length) throw new Error(`uncaught errors in the panel: ${pageErrors.join(' | ')}`);
      return 'no uncaught errors in the panel';
    });
  } finally {
    await browser.close();
  }
  return latency;
}

const opts = parseArgs(process.argv.slice(2));
fs.mkdirSync(opts.out, { recursive: true });
const steps = [];
let latency = null;
try {
  latency = await run(opts, steps);
} catch (e) {
  const message = e.message.split('\n')[0];
  steps.push({ step: 'browser', ok: false, message });
  console.log(`FAIL browser: ${message}`);
}
const summary = { latency_ms: latency === null ? null : Number(latency.toFixed(1)), steps };
fs.writeFileSync(path.join(opts.out, opts.reportOnly ? 'report_test.json' : 'panel_test.json'),
  JSON.stringify(summary, null, 2) + '\n');
const failed = steps.filter((s) => !s.ok).length;
console.log(`${steps.length - failed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
