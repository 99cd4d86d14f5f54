// The whole job, in a real browser against a real station and onboard: build a behavior from
// nothing in the editor (add states, connect them, set autonomy and parameters), save it and find
// it on disk, start it, confirm a waiting transition, force another, lock, change the running
// behavior (a state after the locked one), switch, and see the new state run. An observer sees all
// of it and can command nothing.

import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import { afterAll, afterEach, beforeAll, describe, expect, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { client, connect, launchBrowser, screenshot, Stack, tandemBinary, waitFor, type Client } from './harness';

let stack: Stack;
let browser: Browser;
let sue: Client; // the behavior supervisor
let page: Page;

beforeAll(async () => {
  stack = await new Stack().start();
  browser = await launchBrowser();
  sue = await client(browser, stack, 'supervisor');
  page = sue.page;
});

afterEach(async ({ task }) => {
  if (task.result?.state === 'fail' && page) {
    await screenshot(page, `failed-${task.name.replace(/[^a-z0-9]+/gi, '-')}`);
    console.error('page errors:', sue.errors, '\nstation and onboard:\n' + stack.logs.slice(-30).join('\n'));
  }
});

afterAll(async () => {
  await browser?.close();
  await stack?.stop();
});

async function commit(testId: string, value: string) {
  const field = page.getByTestId(testId);
  await field.fill(value);
  await field.press('Enter');
}

async function selectState(name: string) {
  await page.getByTestId(`state-${name}`).locator('.title').click();
  await expect.poll(() => page.getByTestId('state-name').inputValue()).toBe(name);
}

async function deselect() {
  const pane = page.locator('[data-testid=editor-canvas] .react-flow__pane');
  const box = (await pane.boundingBox())!;
  await page.mouse.click(box.x + 30, box.y + box.height - 30);
}

describe('a behavior from nothing to a runtime switch', () => {
  it('logs in as supervisor and shows link health', async () => {
    await expect.poll(() => page.getByTestId('station-link').getAttribute('data-state')).toBe('open');
    await expect.poll(() => page.getByTestId('robot-link').getAttribute('data-state')).toBe('connected');
    await expect.poll(() => page.getByTestId('heartbeat').textContent(), { timeout: 5000 }).toMatch(/heartbeat \d+\.\d s/);
    await expect.poll(() => page.getByTestId('role').textContent()).toBe('supervisor');
    await screenshot(page, '01-editor-empty');
  });

  it('fills in the dashboard: overview and a behavior parameter', async () => {
    await page.getByTestId('tab-dashboard').click();
    await commit('behavior-name', 'E2E Patrol');
    await page.getByTestId('behavior-description').fill('Greets, waits for the operator, and works until told otherwise.');
    await page.getByTestId('behavior-author').click(); // the description commits when it loses focus
    await commit('behavior-author', 'the e2e test');
    await page.getByTestId('new-parameter-name').fill('pause');
    await page.getByTestId('add-parameter').click();
    await commit('parameter-pause-default', '0.2');
    await expect.poll(() => page.getByTestId('doc-title').textContent()).toContain('E2E Patrol');
    await screenshot(page, '02-dashboard');
  });

  it('adds states, connects them by dragging and from the inspector, sets autonomy and parameters', async () => {
    await page.getByTestId('tab-editor').click();
    await page.getByTestId('library-search').fill('log');
    await page.getByTestId('add-Log').click(); // a new state is selected
    await commit('state-name', 'greet');
    await commit('param-text', 'Hello from the editor');
    await page.getByTestId('library-search').fill('');
    // with 'greet' selected, the next state follows it: greet.done -> hold
    await page.getByTestId('add-Wait').click();
    await commit('state-name', 'hold');
    await page.getByTestId('param-seconds-ref').selectOption('pause');
    await page.getByTestId('autonomy-done').selectOption('full');
    await expect.poll(() => page.getByTestId('target-done').inputValue()).toBe('');
    await selectState('greet');
    await expect.poll(() => page.getByTestId('target-done').inputValue()).toBe('hold');

    // a state on its own, connected by dragging hold.done onto it
    await deselect();
    await page.getByTestId('add-Wait').click();
    await commit('state-name', 'stuck');
    await commit('param-seconds', '3600');
    await page.getByTestId('autonomy-done').selectOption('full');
    await connect(page, 'hold', 'done', 'state-stuck');
    await selectState('hold');
    await expect.poll(() => page.getByTestId('target-done').inputValue()).toBe('stuck');

    // stuck.done -> work (the add follows the selected state), work.done -> finished from the inspector
    await selectState('stuck');
    await page.getByTestId('add-Wait').click();
    await commit('state-name', 'work');
    await commit('param-seconds', '3600');
    await connect(page, 'work', 'done', 'outcome-finished');
    await selectState('work');
    await expect.poll(() => page.getByTestId('target-done').inputValue()).toBe('finished');
    await page.getByTestId('fit').click();
    // the checker, through the station: no errors left (the unused 'failed' outcome is a warning)
    await expect.poll(() => page.getByTestId('error-count').textContent(), { timeout: 10_000 }).toBe('0 errors');
    await screenshot(page, '03-editor-built');
  });

  it('saves through the station and the file is on disk', async () => {
    await page.getByTestId('save').click();
    await page.getByTestId('saveas-file').fill('e2e_patrol.yaml');
    await page.getByTestId('saveas-ok').click();
    await page.getByTestId('toast').filter({ hasText: 'saved e2e_patrol.yaml' }).waitFor();
    const text = stack.readLibraryFile('e2e_patrol.yaml');
    expect(text).toContain('name: E2E Patrol');
    expect(text).toMatch(/- name: hold\n\s+implementation: Wait\n\s+parameters:\n\s+seconds: !param pause/);
    expect(text).toMatch(/autonomy: \{done: full\}/);
    expect(text).toContain('transitions: {done: hold}');
    // the project's own checker agrees
    const out = execFileSync(tandemBinary(), ['check', join(stack.library, 'e2e_patrol.yaml')], { encoding: 'utf8' });
    expect(out).not.toMatch(/error/);
    await expect.poll(() => page.getByTestId('doc-title').textContent()).not.toContain('unsaved');
  });

  it('starts it with a parameter value and an autonomy level', async () => {
    await page.getByTestId('tab-runtime').click();
    await page.getByTestId('start-behavior').selectOption('e2e_patrol.yaml');
    await commit('start-param-pause', '0.3');
    await page.getByTestId('start-autonomy').selectOption('high');
    await screenshot(page, '04-runtime-start');
    await page.getByTestId('start').click();
    await expect.poll(() => page.getByTestId('run-status').textContent()).toContain('running');
    await expect.poll(() => page.getByTestId('autonomy').getAttribute('data-level')).toBe('high');
  });

  it('shows the outcome request and confirms it with one click', async () => {
    const request = page.getByTestId('request');
    await request.waitFor({ timeout: 15_000 });
    expect(await request.textContent()).toContain('/hold wants to take done');
    await expect.poll(() => page.getByTestId('state-hold').getAttribute('class')).toContain('requesting');
    await screenshot(page, '05-runtime-request');
    await page.getByTestId('confirm-/hold').click();
    await page.getByTestId('active-/stuck').waitFor();
    await expect.poll(() => page.getByTestId('request').count()).toBe(0);
    await expect.poll(() => page.getByTestId('state-stuck').getAttribute('data-active')).toBe('true');
  });

  it('forces another outcome, asking first because it needs full autonomy', async () => {
    await page.getByTestId('force-/stuck-done').click();
    await page.getByTestId('confirm-dialog').waitFor();
    expect(await page.getByTestId('confirm-dialog').textContent()).toContain('needs full autonomy');
    await screenshot(page, '06-runtime-force-confirmation');
    await page.getByTestId('confirm-ok').click();
    await page.getByTestId('active-/work').waitFor();
  });

  it('changes the autonomy level in one click', async () => {
    await page.getByTestId('autonomy-low').click();
    await expect.poll(() => page.getByTestId('autonomy').getAttribute('data-level')).toBe('low');
  });

  it('an observer sees the running behavior and can command nothing', async () => {
    const olga = await client(browser, stack, 'observer');
    try {
      const p = olga.page;
      await p.getByTestId('tab-runtime').click();
      await p.getByTestId('active-/work').waitFor();
      await expect.poll(() => p.getByTestId('state-work').getAttribute('data-active')).toBe('true');
      for (const id of ['pause', 'preempt', 'repeat', 'force-/work-done', 'lock-/work', 'edit-running']) {
        expect(await p.getByTestId(id).isDisabled(), id).toBe(true);
      }
      expect(await p.getByTestId('autonomy-high').isDisabled()).toBe(true);
      expect(await p.getByTestId('save').isDisabled()).toBe(true);
      // what the buttons would send is refused by the station itself
      const feedback = await p.evaluate(() => (window as any).tandem.link.send({ type: 'pause' })); // eslint-disable-line @typescript-eslint/no-explicit-any
      expect(feedback.accepted).toBe(false);
      expect(feedback.reason).toMatch(/operator role/);
      const start = await stack.api('POST', '/api/start', 'observer', { file: 'e2e_patrol.yaml' });
      expect(start.status).toBe(403);
      const write = await stack.api('PUT', '/api/library/x.yaml', 'observer', { text: 'format: 1' });
      expect(write.status).toBe(403);
      await screenshot(p, '07-observer');
      // the robot did not pause
      await expect.poll(() => page.getByTestId('run-status').textContent()).not.toContain('paused');
    } finally {
      await olga.context.close();
    }
  });

  it('locks the running state', async () => {
    await page.getByTestId('lock-/work').click();
    await page.getByTestId('unlock-/work').waitFor();
    await expect.poll(() => page.getByTestId('state-work').getAttribute('class')).toContain('locked');
  });

  it('edits the running behavior: a new state after the locked one', async () => {
    await page.getByTestId('edit-running').click();
    await page.getByTestId('runtime-edit-banner').waitFor();
    await expect.poll(() => page.getByTestId('state-name').inputValue()).toBe('work'); // the locked state is selected
    expect(await page.getByTestId('state-name').isDisabled()).toBe(true); // its name must stay
    await page.getByTestId('add-Wait').click();
    await commit('state-name', 'report');
    await commit('param-seconds', '2');
    await page.getByTestId('target-done').selectOption('finished');
    await selectState('work');
    await page.getByTestId('target-done').selectOption('report');
    await expect.poll(() => page.getByTestId('error-count').textContent(), { timeout: 10_000 }).toBe('0 errors');
    await screenshot(page, '08-runtime-modification');
  });

  it('the switch shows the verdict and the diff before sending, then that it happened', async () => {
    await page.getByTestId('switch-button').click();
    const dialog = page.getByTestId('switch-dialog');
    await page.getByTestId('switch-verdict').waitFor();
    expect(await page.getByTestId('switch-verdict').textContent()).toContain('accepts the new version');
    const diff = await page.getByTestId('switch-diff').textContent();
    expect(diff).toContain('+ state /report (Wait): done → finished');
    expect(diff).toContain("~ /work: transition 'done': finished → report");
    await screenshot(page, '09-switch-review');
    await page.getByTestId('switch-send').click();
    // switched: back at the running behavior, which says so
    await page.getByTestId('switch-result').waitFor({ timeout: 30_000 });
    expect(await page.getByTestId('switch-result').textContent()).toMatch(/^switched/);
    await dialog.waitFor({ state: 'detached' });
    await page.getByTestId('runtime').waitFor();
    await screenshot(page, '10-switch-done');
  });

  it('the locked state still runs in B\'; its outcome is held until unlocked, then the new state runs', async () => {
    await page.getByTestId('active-/work').waitFor();
    await page.getByTestId('state-report').waitFor(); // the graph is B' now
    await page.getByTestId('force-/work-done').click();
    const held = page.getByTestId('held');
    await held.waitFor();
    expect(await held.textContent()).toContain('/work finished with done');
    await screenshot(page, '11-runtime-held');
    await held.getByRole('button').click();
    await expect.poll(() => page.getByTestId('state-report').getAttribute('data-active'), { timeout: 10_000 }).toBe('true');
    await screenshot(page, '12-runtime-new-state');
    await expect.poll(() => page.getByTestId('run-status').textContent(), { timeout: 15_000 }).toContain('finished: finished');
    const log = await page.getByTestId('log').textContent();
    expect(log).toContain("switched");
    await screenshot(page, '13-runtime-finished');
    expect(sue.errors).toEqual([]);
  });
});

export { waitFor };
