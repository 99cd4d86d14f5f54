// Runtime control in a real browser against a real station and onboard, beyond the mission of
// mission.e2e.ts: operator input prompts as forms (number with limits, 2D point, selection), the
// log with severities, userdata read on demand, an operator-role client that attaches to the
// running behavior, pause and resume, repeat, a lock at a chosen level of the active path, a switch
// the checker refuses and one the robot refuses (shown before and after sending), a guarded
// preempt, and link health when the robot goes away.

import { readFileSync } from 'node:fs';
import { afterAll, afterEach, beforeAll, describe, expect, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { client, launchBrowser, received, screenshot, Stack, type Client } from './harness';

const DRILL = readFileSync(new URL('./fixtures/runtime_drill.yaml', import.meta.url), 'utf8');
const TAKEOVER = `format: 1
name: Takeover Drill
description: Works, then asks before it finishes.
author: the e2e test
interface:
  outcomes: [finished, failed]
root:
  container: state_machine
  initial: work
  states:
    - name: work
      implementation: Wait
      parameters: {seconds: 0.2}
      transitions: {done: finished}
      autonomy: {done: full}
`;

let stack: Stack;
let browser: Browser;
let sue: Client; // the behavior supervisor
let page: Page;
let otto: Client | undefined; // an operator who joins later

beforeAll(async () => {
  stack = await new Stack().start();
  stack.writeLibraryFile('runtime_drill.yaml', DRILL);
  stack.writeLibraryFile('takeover_drill.yaml', TAKEOVER);
  browser = await launchBrowser();
  sue = await client(browser, stack, 'supervisor');
  page = sue.page;
});

afterEach(async ({ task }) => {
  if (task.result?.state === 'fail' && page) {
    await screenshot(page, `failed-runtime-${task.name.replace(/[^a-z0-9]+/gi, '-')}`);
    console.error('page errors:', sue.errors, '\nstation and onboard:\n' + stack.logs.slice(-30).join('\n'));
  }
});

afterAll(async () => {
  await browser?.close();
  await stack?.stop();
});

const status = () => page.getByTestId('run-status').textContent();

describe('runtime control', () => {
  it('starts a behavior from the library', async () => {
    await page.getByTestId('tab-runtime').click();
    await page.getByTestId('start-behavior').selectOption('runtime_drill.yaml');
    await page.getByTestId('start-autonomy').selectOption('high');
    await page.getByTestId('start').click();
    await expect.poll(status).toContain('Runtime Drill running');
  });

  it('asks for a number as a form: limits are checked before sending', async () => {
    const prompt = page.getByTestId('input-prompt');
    await prompt.waitFor();
    expect(await prompt.getAttribute('data-type')).toBe('number');
    expect(await prompt.textContent()).toContain('How far may the robot drive?');
    await page.getByTestId('input-value').fill('12');
    await page.getByTestId('input-send').click();
    await prompt.getByText('at most 10').waitFor();
    await page.getByTestId('input-value').fill('ten');
    await page.getByTestId('input-send').click();
    await prompt.getByText("'ten' is no number").waitFor();
    await screenshot(page, 'runtime-01-input-number');
    await page.getByTestId('input-value').fill('7.5');
    await page.getByTestId('input-value').press('Enter');
    await expect.poll(() => prompt.getAttribute('data-type')).toBe('point2d');
  });

  it('asks for a 2D point with one field per coordinate', async () => {
    expect(await page.getByTestId('input-prompt').textContent()).toContain('Where should it look?');
    await page.getByTestId('input-x').fill('1.5');
    await page.getByTestId('input-y').fill('-2');
    await screenshot(page, 'runtime-02-input-point');
    await page.getByTestId('input-send').click();
    await expect.poll(() => page.getByTestId('input-prompt').getAttribute('data-type')).toBe('selection');
  });

  it('asks to choose one of the options', async () => {
    const options = await page.getByTestId('input-value').locator('option').allTextContents();
    expect(options).toEqual(['gripper', 'camera']);
    await page.getByTestId('input-value').selectOption('camera');
    await page.getByTestId('input-send').click();
    await page.getByTestId('active-/work/step').waitFor();
    expect(await page.getByTestId('input-prompt').count()).toBe(0);
  });

  it('logs with severities, and filters them', async () => {
    const log = page.getByTestId('log');
    const line = log.getByTestId('logline').filter({ hasText: 'looking at' });
    await line.waitFor();
    expect(await line.textContent()).toContain('warning');
    expect(await line.textContent()).toMatch(/looking at \{"x":1\.5,"y":-2(\.0)?\}/); // the robot writes -2 as -2.0
    await page.getByTestId('log-level').selectOption('warning');
    await expect.poll(() => log.getByTestId('logline').filter({ hasText: "started 'Runtime Drill'" }).count()).toBe(0);
    expect(await line.count()).toBe(1);
    await screenshot(page, 'runtime-03-log-warnings');
    await page.getByTestId('log-level').selectOption('info');
    await expect.poll(() => log.getByTestId('logline').filter({ hasText: "started 'Runtime Drill'" }).count()).toBe(1);
  });

  it('reads userdata on demand: the answers the operator gave', async () => {
    const panel = page.getByTestId('userdata-panel');
    await panel.waitFor();
    await expect.poll(() => page.getByTestId('userdata-target-value').textContent()).toBe('–'); // not read yet
    await page.getByTestId('userdata-target').click();
    await expect.poll(() => page.getByTestId('userdata-target-value').textContent()).toBe('{"x":1.5,"y":-2}');
    await page.getByTestId('userdata-read-all').click();
    await expect.poll(() => page.getByTestId('userdata-tool-value').textContent()).toBe('"camera"');
    await screenshot(page, 'runtime-04-userdata');
  });

  it('an operator attaches to the running behavior, sees its role and may command it but not change it', async () => {
    otto = await client(browser, stack, 'operator');
    const p = otto.page;
    await p.getByTestId('tab-runtime').click();
    await p.getByTestId('active-/work/step').waitFor();
    expect(await p.getByTestId('role').textContent()).toBe('operator');
    // attaching again gives the same picture
    const snapshots = (await received(p, 'snapshot')).length;
    await p.getByTestId('attach').click();
    await expect.poll(async () => (await received(p, 'snapshot')).length).toBeGreaterThan(snapshots);
    await expect.poll(() => p.getByTestId('state-step').getAttribute('data-active')).toBe('true');
    for (const id of ['pause', 'repeat', 'preempt', 'force-/work/step-done', 'autonomy-low']) expect(await p.getByTestId(id).isDisabled(), id).toBe(false);
    for (const id of ['save', 'saveas', 'edit-running', 'lock-/work']) expect(await p.getByTestId(id).isDisabled(), id).toBe(true);
    await screenshot(p, 'runtime-05-operator');
  });

  it('pauses and resumes (the operator pauses, everyone sees it)', async () => {
    await otto!.page.getByTestId('pause').click();
    await expect.poll(status).toContain('paused');
    await page.getByTestId('resume').waitFor();
    await screenshot(page, 'runtime-06-paused');
    await page.getByTestId('resume').click();
    await expect.poll(status).not.toContain('paused');
    await otto!.context.close();
    otto = undefined;
  });

  it('repeats the active state: it is entered again', async () => {
    const before = (await received(page, 'entered', '/work/step')).length;
    expect(before).toBe(1);
    await page.getByTestId('repeat').click();
    await expect.poll(async () => (await received(page, 'entered', '/work/step')).length).toBe(2);
    await expect.poll(() => page.getByTestId('state-step').getAttribute('data-active')).toBe('true');
  });

  it('locks a chosen level of the active path: the container, not the leaf', async () => {
    const levels = await page.getByTestId('active-path').locator('.level').allTextContents();
    expect(levels.map((l) => l.replace(/(un)?lock$/, ''))).toEqual(['/', 'work', 'step']);
    await page.getByTestId('lock-/work').click();
    await page.getByTestId('unlock-/work').waitFor();
    expect(await page.getByTestId('lock-/work/step').isVisible()).toBe(true); // the leaf stays unlocked
    await screenshot(page, 'runtime-07-locked-container');
    await page.getByTestId('unlock-/work').click();
    await page.getByTestId('lock-/work').waitFor();
  });

  it('a new version with an error: the switch shows the checker refusing it and cannot be sent', async () => {
    await page.getByTestId('lock-/work/step').click();
    await page.getByTestId('unlock-/work/step').waitFor();
    await page.getByTestId('edit-running').click();
    await page.getByTestId('runtime-edit-banner').waitFor();
    // the locked leaf is selected inside its container; a new state after it, left unconnected
    await expect.poll(() => page.getByTestId('state-name').inputValue()).toBe('step');
    await page.getByTestId('add-Log').click();
    await page.getByTestId('state-name').fill('wrap_up');
    await page.getByTestId('state-name').press('Enter');
    await page.getByTestId('param-text').fill('wrapping up');
    await page.getByTestId('param-text').press('Enter');
    await page.getByTestId('switch-button').click();
    const verdict = page.getByTestId('switch-verdict');
    await verdict.waitFor();
    expect(await verdict.textContent()).toMatch(/The checker finds \d+ errors?: the robot would refuse it/);
    expect(await verdict.textContent()).toContain('/work/wrap_up');
    expect(await page.getByTestId('switch-send').isDisabled()).toBe(true);
    expect(await page.getByTestId('switch-diff').textContent()).toContain('+ state /work/wrap_up (Log)');
    await screenshot(page, 'runtime-08-switch-refused-by-checker');
    await page.getByTestId('switch-close').click();
  });

  it('fixed, the checker accepts it; unlocked meanwhile, the robot refuses the switch and says why', async () => {
    await page.getByTestId('state-wrap_up').locator('.title').click();
    await page.getByTestId('target-done').selectOption('done');
    await page.getByTestId('state-step').locator('.title').click();
    await page.getByTestId('target-done').selectOption('wrap_up');
    await page.getByTestId('switch-button').click();
    await page.getByTestId('switch-verdict').filter({ hasText: 'accepts the new version' }).waitFor();
    const diff = await page.getByTestId('switch-diff').textContent();
    expect(diff).toContain('+ state /work/wrap_up (Log): done → done');
    expect(diff).toContain("~ /work/step: transition 'done': done → wrap_up");
    // someone unlocks the state before the switch is sent: the robot no longer accepts it
    const unlock = await stack.api('POST', '/api/command', 'supervisor', { type: 'unlock', path: '/work/step' });
    expect(unlock.body.accepted, JSON.stringify(unlock.body)).toBe(true);
    await expect.poll(() => page.getByTestId('switch-dialog').textContent()).toContain('Locked now: nothing');
    await page.getByTestId('switch-send').click();
    const result = page.getByTestId('switch-result');
    await result.waitFor({ timeout: 20_000 });
    expect(await result.textContent()).toMatch(/^not switched: .*lock/);
    await screenshot(page, 'runtime-09-switch-refused-by-robot');
    await page.getByTestId('switch-close').click();
    await page.getByText('Back to runtime').click();
    await expect.poll(() => page.getByTestId('state-wrap_up').count()).toBe(0); // B still runs
  });

  it('preempt asks first; cancelled, nothing happens; confirmed, the behavior stops', async () => {
    await page.getByTestId('preempt').click();
    await page.getByTestId('confirm-dialog').waitFor();
    await screenshot(page, 'runtime-10-preempt-confirmation');
    await page.getByTestId('confirm-cancel').click();
    await page.waitForTimeout(300);
    expect(await status()).toContain('running');
    await page.getByTestId('preempt').click();
    await page.getByTestId('confirm-ok').click();
    await expect.poll(status, { timeout: 10_000 }).toContain('finished: preempted');
    await page.getByTestId('start-panel').waitFor();
  });

  it('declining a request by modifying instead: lock, a state dropped onto the outcome, switch, unlock', async () => {
    await page.getByTestId('start-behavior').selectOption('takeover_drill.yaml');
    await page.getByTestId('start-autonomy').selectOption('high');
    await page.getByTestId('start').click();
    await page.getByTestId('request').waitFor({ timeout: 15_000 });
    // one click locks the requesting state and opens it in the editor (the editor still holds the
    // unswitched edit of the drill: discarding it is confirmed)
    page.once('dialog', (d) => void d.accept());
    await page.getByTestId('modify-/work').click();
    await page.getByTestId('runtime-edit-banner').filter({ hasText: 'locked: /work' }).waitFor();
    await expect.poll(() => page.getByTestId('state-name').inputValue()).toBe('work');
    // one drag: a Wait from the library onto work's 'done' takes that outcome over
    await page.getByTestId('library-Wait').dragTo(page.getByTestId('port-work-done'));
    await page.getByTestId('state-wait').waitFor();
    await page.getByTestId('switch-button').click();
    await page.getByTestId('switch-verdict').filter({ hasText: 'accepts the new version' }).waitFor();
    const diff = await page.getByTestId('switch-diff').textContent();
    expect(diff).toContain('+ state /wait (Wait): done → finished');
    expect(diff).toContain("~ /work: transition 'done': finished → wait");
    expect(diff).toMatch(/~ \/work: autonomy 'done': full → (none|—|-)/);
    await screenshot(page, 'runtime-11-takeover-review');
    await page.getByTestId('switch-send').click();
    await page.getByTestId('switch-result').filter({ hasText: '/work unlocked' }).waitFor({ timeout: 20_000 });
    await expect.poll(status, { timeout: 10_000 }).toContain('finished: finished');
    expect((await received(page, 'entered', '/wait')).length).toBe(1); // the new state ran
  });

  it('link health: the robot goes away, the page says so', async () => {
    await expect.poll(() => page.getByTestId('heartbeat').getAttribute('class')).toContain('ok');
    stack.onboard!.kill('SIGKILL');
    await expect.poll(() => page.getByTestId('robot-link').getAttribute('data-state'), { timeout: 10_000 }).toBe('disconnected');
    expect(await page.getByTestId('station-link').getAttribute('data-state')).toBe('open'); // the station is still there
    await expect.poll(() => page.getByTestId('heartbeat').getAttribute('class'), { timeout: 10_000 }).not.toContain('ok');
    await screenshot(page, 'runtime-12-robot-lost');
    expect(sue.errors).toEqual([]);
  });
});
