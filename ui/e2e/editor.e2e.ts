// The dashboard and the editor in a real browser against a real station: every action of the
// issue that mission.e2e.ts does not already take. Typed behavior parameters, the interface and
// default userdata; the state library's search and documentation; state machine, concurrency
// (with a condition) and priority containers, opened and left by the breadcrumb; an embedded
// behavior; key remapping and parameter references; diagnostics that select the state they name;
// copy, paste, delete, undo, redo; a note, the automatic layout, zoom to fit; open, new; and a
// save whose file changed on disk, resolved once by reloading and once by overwriting, neither
// version lost.

import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterAll, afterEach, beforeAll, describe, expect, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { client, connect, launchBrowser, screenshot, Stack, type Client } from './harness';

const SUB_TASK = `format: 1
name: Sub Task
description: A behavior to embed.
author: the e2e test
parameters:
  - {name: pause, type: number, default: 0.1}
interface:
  outcomes: [done]
root:
  container: state_machine
  initial: wait
  states:
    - name: wait
      implementation: Wait
      parameters: {seconds: !param pause}
      transitions: {done: done}
`;

let stack: Stack;
let browser: Browser;
let sue: Client;
let page: Page;

beforeAll(async () => {
  stack = await new Stack().start();
  stack.writeLibraryFile('sub_task.yaml', SUB_TASK);
  browser = await launchBrowser();
  sue = await client(browser, stack, 'supervisor');
  page = sue.page;
});

afterEach(async ({ task }) => {
  if (task.result?.state === 'fail' && page) {
    await screenshot(page, `failed-editor-${task.name.replace(/[^a-z0-9]+/gi, '-')}`);
    console.error('page errors:', sue.errors, '\nstation:\n' + stack.logs.slice(-20).join('\n'));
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
  await page.mouse.click(box.x + box.width - 30, box.y + 15); // a corner with no controls and no minimap
  await page.getByTestId('state-name').waitFor({ state: 'detached' });
}

/** Adds a state of the library (or a container) to the open container and names it. */
async function add(testId: string, name: string) {
  await page.getByTestId(testId).click();
  await commit('state-name', name);
  await page.getByTestId(`state-${name}`).waitFor();
}

/** The document in the editor, as the page holds it. */
const documentNow = () => page.evaluate(() => (window as any).tandem.document); // eslint-disable-line @typescript-eslint/no-explicit-any
const rootStates = async () => ((await documentNow()).root.states as { name: string; position?: number[] }[]);
const crumbs = () => page.getByTestId('breadcrumb').locator('button').allTextContents();

describe('the dashboard and the editor', () => {
  it('dashboard: overview, a parameter of each type, the interface and default userdata', async () => {
    await page.getByTestId('tab-dashboard').click();
    await commit('behavior-name', 'Editor Tour');
    await commit('behavior-date', '2026-12-13');
    await commit('behavior-tags', 'e2e, tour');
    const addParameter = async (name: string, type?: string) => {
      await page.getByTestId('new-parameter-name').fill(name);
      await page.getByTestId('add-parameter').click();
      if (type) await page.getByTestId(`parameter-${name}-type`).selectOption(type);
    };
    // a number with limits: a default outside them is refused in place
    await addParameter('speed');
    await commit('parameter-speed-min', '0');
    await commit('parameter-speed-max', '2');
    await commit('parameter-speed-default', '5');
    await expect.poll(() => page.getByTestId('parameter-speed-default').getAttribute('class')).toContain('invalid');
    await commit('parameter-speed-default', '1.5');
    await addParameter('mode', 'enum');
    await commit('parameter-mode-options', 'fast, careful');
    await page.getByTestId('parameter-mode-default').selectOption('careful');
    await addParameter('verbose', 'bool');
    await page.getByTestId('parameter-verbose-default').selectOption('true');
    await addParameter('greeting', 'text');
    await commit('parameter-greeting-default', 'Hello from the tour');
    await addParameter('waypoints', 'yaml');
    await page.getByTestId('parameter-waypoints-default').fill('[1, 2, 3]');
    await page.getByTestId('new-parameter-name').click(); // a multi-line field commits when it loses focus
    // the interface and the default userdata
    await page.getByTestId('add-interface-outcome').fill('aborted');
    await page.getByTestId('add-interface-outcome').locator('xpath=following-sibling::button').click();
    await commit('interface-input-keys', 'start');
    await commit('interface-output-keys', 'result');
    await page.getByTestId('userdata-key').fill('counter');
    await page.getByTestId('userdata-key').locator('xpath=following-sibling::button').click();
    await commit('userdata-counter', '3');
    const doc = await documentNow();
    expect(doc).toMatchObject({ name: 'Editor Tour', date: '2026-12-13', tags: ['e2e', 'tour'], userdata: { counter: 3 } });
    expect(doc.interface).toMatchObject({ outcomes: ['finished', 'failed', 'aborted'], input_keys: ['start'], output_keys: ['result'] });
    expect(doc.parameters).toEqual([
      { name: 'speed', type: 'number', default: 1.5, min: 0, max: 2 },
      { name: 'mode', type: 'enum', default: 'careful', options: ['fast', 'careful'] },
      { name: 'verbose', type: 'bool', default: true },
      { name: 'greeting', type: 'text', default: 'Hello from the tour' },
      { name: 'waypoints', type: 'yaml', default: [1, 2, 3] },
    ]);
    await screenshot(page, 'editor-01-dashboard');
  });

  it('state library: search by outcome, and a state\'s documentation', async () => {
    await page.getByTestId('tab-editor').click();
    await page.getByTestId('library-search').fill('received');
    await expect.poll(() => page.getByTestId('state-library').locator('.item').allTextContents()).toEqual([expect.stringContaining('Input')]);
    await page.getByTestId('library-Input').locator('.name span').first().click();
    const docs = await page.getByTestId('library-Input').textContent();
    expect(docs).toContain('received, aborted');
    expect(docs).toContain('point2d');
    expect(docs).toContain('the question shown to the operator');
    await screenshot(page, 'editor-02-library-documentation');
    await page.getByTestId('library-search').fill('');
  });

  it('a state machine: added, opened, a state inside, back by the breadcrumb', async () => {
    await add('add-state-machine', 'inner');
    await page.getByTestId('open-container').click();
    await expect.poll(crumbs).toEqual(['Editor Tour', 'inner']);
    await add('add-Log', 'say'); // its required text left empty: an error
    await connect(page, 'say', 'done', 'outcome-finished');
    await screenshot(page, 'editor-03-inside-a-container');
    await page.getByTestId('crumb-0').click();
    await expect.poll(crumbs).toEqual(['Editor Tour']);
  });

  it('a concurrency container: its children and a condition made by dragging', async () => {
    await selectState('inner');
    await add('add-concurrency', 'both');
    await page.getByTestId('open-container').click();
    await add('add-Wait', 'left');
    await commit('param-seconds', '1');
    await deselect();
    await add('add-Wait', 'right');
    await commit('param-seconds', '2');
    // dragging a child's outcome onto a container outcome makes a condition
    await connect(page, 'left', 'done', 'outcome-finished');
    await deselect();
    const conditions = page.getByTestId('conditions');
    await expect.poll(() => conditions.textContent()).toContain('left finished with');
    // a second child joins the condition from the inspector
    await conditions.locator('select').filter({ hasText: '+ a child…' }).selectOption('right');
    await expect.poll(async () => (await documentNow()).root.states.find((s: { name: string }) => s.name === 'both').conditions).toEqual([
      { outcome: 'finished', when: { left: 'done', right: 'done' } },
    ]);
    await screenshot(page, 'editor-04-concurrency');
    await page.getByTestId('crumb-0').click();
  });

  it('a priority container, an embedded behavior, remapping and a parameter reference', async () => {
    await selectState('both');
    await add('add-priority', 'urgent');
    await selectState('urgent');
    await page.getByTestId('library-behavior-sub_task.yaml').getByRole('button', { name: 'Add' }).click();
    await commit('state-name', 'sub');
    expect(await page.getByTestId('embedded-behavior').inputValue()).toBe('Sub Task');
    await add('add-LogKey', 'show');
    await commit('remap-data', 'counter');
    await page.getByTestId('param-text-ref').selectOption('greeting');
    const show = (await rootStates()).find((s) => s.name === 'show') as Record<string, unknown>;
    expect(show).toMatchObject({ implementation: 'LogKey', remapping: { data: 'counter' }, parameters: { text: { $param: 'greeting' } } });
    const urgent = (await rootStates()).find((s) => s.name === 'urgent') as Record<string, unknown>;
    expect(urgent).toMatchObject({ container: 'priority', transitions: { finished: 'sub' } });
  });

  it('diagnostics: a list and markers; clicking one opens its container and selects the state', async () => {
    const diagnostic = page.locator('[data-testid=diagnostic][data-path="/inner/say"]');
    await diagnostic.first().waitFor({ timeout: 10_000 });
    expect(await diagnostic.first().textContent()).toContain('text');
    await screenshot(page, 'editor-05-diagnostics');
    await diagnostic.first().click();
    await expect.poll(crumbs).toEqual(['Editor Tour', 'inner']);
    await expect.poll(() => page.getByTestId('state-name').inputValue()).toBe('say');
    await page.getByTestId('marker-error-say').waitFor();
    await commit('param-text', 'inner says hello');
    await expect.poll(() => diagnostic.count(), { timeout: 10_000 }).toBe(0);
    await page.getByTestId('crumb-0').click();
  });

  it('copy, paste, delete, undo and redo', async () => {
    await selectState('show');
    await page.keyboard.press('Control+c');
    await page.keyboard.press('Control+v');
    await page.getByTestId('state-show_2').waitFor();
    await page.getByTestId('delete').click(); // the pasted copy is selected
    await page.getByTestId('state-show_2').waitFor({ state: 'detached' });
    await page.getByTestId('undo').click();
    await page.getByTestId('state-show_2').waitFor();
    await page.getByTestId('redo').click();
    await page.getByTestId('state-show_2').waitFor({ state: 'detached' });
    await page.keyboard.press('Control+z');
    await page.getByTestId('state-show_2').waitFor();
    await selectState('show_2');
    await page.keyboard.press('Delete');
    await page.getByTestId('state-show_2').waitFor({ state: 'detached' });
    expect((await rootStates()).map((s) => s.name)).toEqual(['inner', 'both', 'urgent', 'sub', 'show']);
  });

  it('a note on the canvas, the automatic layout, zoom to fit', async () => {
    await page.getByTestId('add-note').click();
    await page.getByTestId('note-0').click(); // selected, the inspector edits its text
    await page.getByTestId('note-text').fill('check the gauge before lifting');
    await deselect();
    await expect.poll(async () => (await documentNow()).root.layout?.notes?.[0]?.text).toBe('check the gauge before lifting');
    const before = JSON.stringify((await rootStates()).map((s) => s.position));
    await page.getByTestId('auto-layout').click();
    await expect.poll(async () => JSON.stringify((await rootStates()).map((s) => s.position))).not.toBe(before);
    await page.getByTestId('fit').click();
    await page.waitForTimeout(400);
    const canvas = (await page.getByTestId('editor-canvas').boundingBox())!;
    for (const name of ['inner', 'both', 'urgent', 'sub', 'show']) {
      const b = (await page.getByTestId(`state-${name}`).boundingBox())!;
      expect(b.x >= canvas.x && b.y >= canvas.y && b.x + b.width <= canvas.x + canvas.width && b.y + b.height <= canvas.y + canvas.height, name).toBe(true);
    }
    await screenshot(page, 'editor-06-layout-and-note');
  });

  it('save as writes the file through the station', async () => {
    await page.getByTestId('saveas').click();
    await page.getByTestId('saveas-file').fill('editor_tour');
    await page.getByTestId('saveas-ok').click();
    await page.getByTestId('toast').filter({ hasText: 'saved editor_tour.yaml' }).waitFor();
    const text = stack.readLibraryFile('editor_tour.yaml');
    expect(text).toContain('name: Editor Tour');
    expect(text).toContain('behavior: Sub Task');
    expect(text).toContain('container: concurrency');
  });

  it('the file changed on disk: saving says so and offers reload; reloading keeps my version beside it', async () => {
    const theirs = stack.readLibraryFile('editor_tour.yaml').replace(/^description: .*$/m, 'description: Changed by hand on the robot\'s laptop.');
    stack.writeLibraryFile('editor_tour.yaml', theirs.includes('description:') ? theirs : theirs.replace('author:', 'description: Changed by hand on the robot\'s laptop.\nauthor:'));
    const onDisk = stack.readLibraryFile('editor_tour.yaml');
    await page.getByTestId('tab-dashboard').click();
    await page.getByTestId('behavior-description').fill('Changed in the editor.');
    await page.getByTestId('behavior-author').click();
    await page.getByTestId('save').click();
    const dialog = page.getByTestId('conflict-dialog');
    await dialog.waitFor();
    expect(await dialog.textContent()).toContain('editor_tour.yaml changed on disk');
    expect(await dialog.textContent()).toMatch(/Your version is safe: the station kept it as editor_tour\.yaml\.conflict-/);
    expect(await page.getByTestId('conflict-diff').textContent()).toContain('description');
    await page.getByTestId('conflict-reload').waitFor();
    await page.getByTestId('conflict-overwrite').waitFor();
    await screenshot(page, 'editor-07-save-conflict');
    const mine = readdirSync(stack.library).filter((f) => f.startsWith('editor_tour.yaml.conflict-'));
    expect(mine.length).toBe(1);
    expect(readFileSync(join(stack.library, mine[0]), 'utf8')).toContain('Changed in the editor.');
    await page.getByTestId('conflict-reload').click();
    await dialog.waitFor({ state: 'detached' });
    await expect.poll(() => page.getByTestId('behavior-description').inputValue()).toBe("Changed by hand on the robot's laptop.");
    expect(stack.readLibraryFile('editor_tour.yaml')).toBe(onDisk);
    await expect.poll(() => page.getByTestId('doc-title').textContent()).not.toContain('unsaved');
  });

  it('again: overwriting with mine keeps theirs beside the file', async () => {
    const theirs = stack.readLibraryFile('editor_tour.yaml').replace('author: the e2e test', 'author: someone else');
    stack.writeLibraryFile('editor_tour.yaml', theirs.includes('someone else') ? theirs : theirs.replace(/^author: .*$/m, 'author: someone else'));
    const before = new Set(readdirSync(stack.library));
    await commit('behavior-author', 'the tour');
    await page.getByTestId('save').click();
    await page.getByTestId('conflict-overwrite').click();
    await page.getByTestId('conflict-dialog').waitFor({ state: 'detached' });
    await expect.poll(() => stack.readLibraryFile('editor_tour.yaml')).toContain('author: the tour');
    const kept = readdirSync(stack.library).filter((f) => !before.has(f) && f.startsWith('editor_tour.yaml.conflict-'));
    expect(kept.some((f) => readFileSync(join(stack.library, f), 'utf8').includes('author: someone else')), kept.join(', ')).toBe(true);
  });

  it('new, then open from the library', async () => {
    await page.getByTestId('new').click();
    await expect.poll(() => page.getByTestId('behavior-name').inputValue()).toBe('New Behavior');
    await page.getByTestId('open').click();
    await page.getByTestId('open-dialog').waitFor();
    await page.getByTestId('open-editor_tour.yaml').waitFor();
    expect(existsSync(join(stack.library, 'sub_task.yaml'))).toBe(true);
    await screenshot(page, 'editor-08-open');
    await page.getByTestId('open-editor_tour.yaml').click();
    await page.getByTestId('open-dialog').waitFor({ state: 'detached' });
    await expect.poll(() => page.getByTestId('doc-title').textContent()).toContain('Editor Tour');
    expect(await page.getByTestId('behavior-author').inputValue()).toBe('the tour');
    expect(sue.errors).toEqual([]);
  });
});
