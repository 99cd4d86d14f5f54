// The paper's Fig. 5, played through the browser against `tandem demo` (the onboard on the
// simulated earthquake site with the Fig. 5 timeline, the station serving this UI), as an operator
// would: (a) the path to CP 3 collapses, the robot replans on its own and the operator lowers the
// autonomy; (b) the other path collapses too, the robot asks to fail the mission, the operator
// declines by removing CP 3 from the running behavior; (c) the damaged arm says it reached CP 4's
// lever, the operator deploys the flippers before the measurement by another runtime
// modification; (d) the robot finishes on its own. Every click, key press and drag is counted per
// step and printed; a screenshot of the site view is kept at each step.

import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { afterAll, afterEach, beforeAll, describe, expect, it } from 'vitest';
import type { Browser, Locator, Page } from 'playwright-core';
import { artifacts, client, Demo, launchBrowser, received, screenshot, type Client } from './harness';

// simulated seconds per real second: the whole mission in about half a minute, and still seconds of
// real time between (a) and the robot reaching the second collapse, for the operator to react
const TIME_SCALE = 10;

type Kind = 'clicks' | 'keys' | 'drags';
/** The operator's actions, counted per step of Fig. 5. */
class Actions {
  readonly steps = new Map<string, Record<Kind, number> & { did: string[] }>();
  private step = 'start';
  begin(step: string) {
    this.step = step;
    this.steps.set(step, { clicks: 0, keys: 0, drags: 0, did: [] });
  }
  private add(kind: Kind, n: number, what: string) {
    const s = this.steps.get(this.step)!;
    s[kind] += n;
    s.did.push(what);
  }
  async click(l: Locator, what: string) {
    await l.click();
    this.add('clicks', 1, what);
  }
  /** a <select>: one click opens it, one chooses */
  async choose(l: Locator, value: string, what: string) {
    await l.selectOption(value);
    this.add('clicks', 2, what);
  }
  async drag(from: Locator, to: Locator, what: string) {
    await from.dragTo(to);
    this.add('drags', 1, what);
  }
  total(step: string) {
    const s = this.steps.get(step)!;
    return s.clicks + s.keys + s.drags;
  }
  print() {
    const rows = [...this.steps].map(([step, s]) => `  ${step.padEnd(6)} ${String(s.clicks + s.keys + s.drags).padStart(2)} actions (${s.clicks} clicks, ${s.keys} key presses, ${s.drags} drags): ${s.did.join('; ') || 'nothing to do'}`);
    console.log(`\nFig. 5 through the browser: the operator's actions per step\n${rows.join('\n')}\n`);
  }
}

let demo: Demo;
let browser: Browser;
let op: Client;
let page: Page;
let act: Actions;

beforeAll(async () => {
  demo = await new Demo().start(TIME_SCALE);
  browser = await launchBrowser();
  op = await client(browser, demo);
  page = op.page;
  act = new Actions();
});

afterEach(async ({ task }) => {
  if (task.result?.state === 'fail' && page) {
    await screenshot(page, `failed-fig5-${task.name.replace(/[^a-z0-9]+/gi, '-')}`);
    console.error('page errors:', op.errors, '\ndemo:\n' + demo.logs.slice(-30).join('\n'));
  }
});

afterAll(async () => {
  act?.print();
  await browser?.close();
  await demo?.stop();
});

const site = () => page.getByTestId('site-view');
const checkpoint = (id: string) => page.getByTestId(`checkpoint-${id}`);
async function siteShot(name: string) {
  mkdirSync(artifacts, { recursive: true });
  await site().screenshot({ path: join(artifacts, `${name}.png`) });
}

/** The switch dialog: the checker's verdict and the diff B -> B', read before anything is sent. */
async function review(expected: string[]) {
  await page.getByTestId('switch-verdict').filter({ hasText: 'accepts the new version' }).waitFor({ timeout: 15_000 });
  const diff = await page.getByTestId('switch-diff').textContent();
  for (const line of expected) expect(diff).toContain(line);
}

describe('Fig. 5 through the browser', () => {
  it('starts the Site Patrol at full autonomy; the site view shows the site and the robot', async () => {
    act.begin('start');
    await act.click(page.getByTestId('tab-runtime'), 'Runtime');
    await act.choose(page.getByTestId('start-behavior'), 'site_patrol.yaml', 'choose Site Patrol');
    await act.choose(page.getByTestId('start-autonomy'), 'full', 'autonomy full');
    await act.click(page.getByTestId('start'), 'Start');
    await expect.poll(() => page.getByTestId('run-status').textContent()).toContain('Site Patrol running');
    await site().waitFor();
    await page.getByTestId('robot').waitFor();
    for (const cp of ['cp1', 'cp2', 'cp3', 'cp4']) await checkpoint(cp).waitFor();
    await siteShot('fig5-0-start-site');
  });

  it('a: the path to CP 3 is blocked, the robot replans on its own, the operator lowers the autonomy', async () => {
    await expect.poll(() => page.getByTestId('walkway-w7').getAttribute('data-blocked'), { timeout: 90_000 }).toBe('true');
    act.begin('a');
    // the robot drives on around it: its path to CP 3 goes over f now
    await expect.poll(() => page.getByTestId('robot-where').textContent()).toContain('cp3');
    expect(await page.getByTestId('walkway-w9').getAttribute('data-blocked')).toBe('false');
    await act.click(page.getByTestId('autonomy-high'), 'autonomy high');
    await expect.poll(() => page.getByTestId('autonomy').getAttribute('data-level')).toBe('high');
    await siteShot('fig5-a-site');
    await screenshot(page, 'fig5-a');
  });

  it('b: CP 3 unreachable, the robot suggests failing the mission; the operator removes CP 3 instead', async () => {
    const request = page.getByTestId('request').filter({ hasText: '/cp3/go wants to take unreachable' });
    await request.waitFor({ timeout: 90_000 });
    expect(await page.getByTestId('walkway-w9').getAttribute('data-blocked')).toBe('true');
    act.begin('b');
    await siteShot('fig5-b-site-request');
    await screenshot(page, 'fig5-b-request');
    await act.click(page.getByTestId('modify-/cp3/go'), 'Modify instead (locks /cp3/go)');
    await page.getByTestId('runtime-edit-banner').filter({ hasText: 'locked: /cp3/go' }).waitFor();
    await act.drag(page.getByTestId('library-SkipCheckpoint'), page.getByTestId('port-go-unreachable'), 'SkipCheckpoint onto go.unreachable');
    await page.getByTestId('state-skip_checkpoint').waitFor();
    await act.click(page.getByTestId('switch-button'), 'Switch to this version…');
    await review(['+ state /cp3/skip_checkpoint (SkipCheckpoint): done → done', "~ /cp3/go: transition 'unreachable': failed → skip_checkpoint"]);
    await screenshot(page, 'fig5-b-switch-review');
    await act.click(page.getByTestId('switch-send'), 'Switch now (then unlocks /cp3/go)');
    await page.getByTestId('switch-result').filter({ hasText: /^switched.*\/cp3\/go unlocked/ }).waitFor({ timeout: 30_000 });
    await expect.poll(() => checkpoint('cp3').getAttribute('data-status'), { timeout: 30_000 }).toBe('skipped');
    await siteShot('fig5-b-site');
  });

  it('c: the damaged arm proposes success at CP 4; the operator deploys the flippers before the measurement', async () => {
    const request = page.getByTestId('request').filter({ hasText: '/cp4/lift wants to take done' });
    await request.waitFor({ timeout: 90_000 });
    act.begin('c');
    // what the operator sees: the arm is damaged and the camera is below CP 4's lever (1.6 m)
    const arm = page.getByTestId('site-arm');
    expect(await arm.getAttribute('data-damaged')).toBe('true');
    expect(Number(await arm.getAttribute('data-height'))).toBeLessThan(1.55);
    await siteShot('fig5-c-site-request');
    await act.click(page.getByTestId('modify-/cp4/lift'), 'Modify instead (locks /cp4/lift)');
    await page.getByTestId('runtime-edit-banner').filter({ hasText: 'locked: /cp4/lift' }).waitFor();
    await act.drag(page.getByTestId('library-SetFlippers'), page.getByTestId('port-lift-done'), 'SetFlippers onto lift.done');
    await page.getByTestId('state-set_flippers').waitFor();
    await act.click(page.getByTestId('switch-button'), 'Switch to this version…');
    await review(['+ state /cp4/set_flippers (SetFlippers): done → read', "~ /cp4/lift: transition 'done': read → set_flippers"]);
    await screenshot(page, 'fig5-c-switch-review');
    await act.click(page.getByTestId('switch-send'), 'Switch now (then unlocks /cp4/lift)');
    await page.getByTestId('switch-result').filter({ hasText: /^switched.*\/cp4\/lift unlocked/ }).waitFor({ timeout: 30_000 });
    await expect.poll(() => page.getByTestId('site-flippers').getAttribute('data-deployed'), { timeout: 30_000 }).toBe('true');
    await expect.poll(() => checkpoint('cp4').getAttribute('data-status'), { timeout: 60_000 }).toBe('measured');
    await siteShot('fig5-c-site');
  });

  it('d: the robot finishes the mission on its own, with the true readings', async () => {
    act.begin('d');
    await expect.poll(() => page.getByTestId('run-status').textContent(), { timeout: 90_000 }).toContain('finished: done');
    const readings = Object.fromEntries(
      await Promise.all(['cp1', 'cp2', 'cp3', 'cp4'].map(async (id) => [id, [await checkpoint(id).getAttribute('data-status'), await checkpoint(id).getAttribute('data-reading')]])),
    );
    // the site file's true readings (examples/sim/earthquake_site.yaml)
    expect(readings).toEqual({ cp1: ['measured', '4.2'], cp2: ['measured', '12'], cp3: ['skipped', ''], cp4: ['measured', '65'] });
    await siteShot('fig5-d-site');
    await screenshot(page, 'fig5-d');
    // two switches, one start: the engine never restarted
    const statuses = (await received(page, 'status')).map((m) => m.status);
    expect(statuses.filter((s) => s === 'switched')).toHaveLength(2);
    expect(statuses.filter((s) => s === 'started')).toHaveLength(1);
    expect(act.total('a')).toBeLessThanOrEqual(1);
    expect(act.total('b')).toBeLessThanOrEqual(4);
    expect(act.total('c')).toBeLessThanOrEqual(6);
    expect(act.total('d')).toBe(0);
    expect(op.errors).toEqual([]);
  });
});
