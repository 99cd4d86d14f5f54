// Behaviors without positions in the editor, in a real browser against a real station. One of 30
// states: drawn at once (the quick layout), then with elkjs's layout, no two states on each other,
// and with elkjs's layout at once when opened again. One of 500 states: laid out when it opens
// (the quick layout), shown from its top at a readable zoom with only the states in view drawn; a
// click selects a state, a rename leaves it where it is drawn, Fit shows the whole container and
// draws the states then in view. How fast: bench/render.mjs.

import { afterAll, afterEach, beforeAll, describe, expect, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { client, launchBrowser, screenshot, Stack, type Client } from './harness';
import { generateDocument } from '../src/model/generate';

let stack: Stack;
let browser: Browser;
let sue: Client;
let page: Page;
const warnings: string[] = [];

beforeAll(async () => {
  stack = await new Stack().start();
  // JSON is YAML: the generated document as it is
  stack.writeLibraryFile('generated_500.yaml', JSON.stringify(generateDocument(500), null, 1));
  stack.writeLibraryFile('generated_30.yaml', JSON.stringify(generateDocument(30), null, 1));
  browser = await launchBrowser();
  sue = await client(browser, stack, 'supervisor');
  page = sue.page;
  // React Flow reports edges it cannot draw (a handle it does not know) as warnings
  page.on('console', (m) => {
    if (m.type() === 'warning' && m.text().includes('React Flow')) warnings.push(m.text());
  });
});

afterEach(async ({ task }) => {
  if (task.result?.state === 'fail' && page) {
    await screenshot(page, `failed-large-${task.name.replace(/[^a-z0-9]+/gi, '-')}`);
    console.error('page errors:', sue.errors, warnings, '\nstation:\n' + stack.logs.slice(-20).join('\n'));
  }
});

afterAll(async () => {
  await browser?.close();
  await stack?.stop();
});

const box = async (testId: string) => (await page.getByTestId(testId).boundingBox())!;
const drawn = () => page.locator('[data-testid="editor-canvas"] .react-flow__node').count();
const laidOut = () => page.getByTestId('editor-canvas').getAttribute('data-laid-out');

/** Where the canvas draws its nodes, in the flow's coordinates (whatever the viewport). */
const flowPositions = () =>
  page.locator('[data-testid="editor-canvas"] .react-flow__node').evaluateAll((ns) => Object.fromEntries(ns.map((n) => [n.getAttribute('data-id'), (n as HTMLElement).style.transform])));

async function open(file: string) {
  await page.getByTestId('open').click();
  await page.getByTestId(`open-${file}`).click();
  await page.getByTestId('open-dialog').waitFor({ state: 'detached' });
  await page.getByTestId('tab-editor').click();
}

describe('a behavior of 30 states', () => {
  it('is drawn with elkjs\'s layout, no two nodes on each other, each state below the one before', async () => {
    await open('generated_30.yaml');
    await page.getByTestId('state-s0').waitFor();
    await expect.poll(laidOut, { timeout: 30_000 }).toBe('yes');
    await page.waitForTimeout(300);
    const boxes = await page.locator('[data-testid="editor-canvas"] .react-flow__node').evaluateAll((ns) =>
      ns.map((n) => {
        const r = n.getBoundingClientRect();
        return { id: n.getAttribute('data-id'), x: r.x, y: r.y, w: r.width, h: r.height };
      }),
    );
    expect(boxes.length).toBe(32); // 30 states, the outcome, the initial marker
    const overlapping = [];
    for (let i = 0; i < boxes.length; i++)
      for (let j = i + 1; j < boxes.length; j++) {
        const [a, b] = [boxes[i], boxes[j]];
        if (a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h) overlapping.push(`${a.id} ${b.id}`);
      }
    expect(overlapping).toEqual([]);
    const top = (name: string) => boxes.find((b) => b.id === `s:${name}`)!.y;
    for (let i = 1; i < 30; i++) expect(top(`s${i}`), `s${i}`).toBeGreaterThan(top(`s${i - 1}`));
    await screenshot(page, 'large-00-thirty');
  });

  it('opened again, is drawn with elkjs\'s layout at once', async () => {
    const before = await flowPositions();
    await open('generated_500.yaml');
    await page.getByTestId('state-s0').waitFor();
    await open('generated_30.yaml');
    // the 30 states drawn (not the 500 states' first ones, of the same names)
    await expect.poll(async () => Object.keys(await flowPositions()).sort(), { timeout: 30_000 }).toEqual(Object.keys(before).sort());
    // the layout kept from the first time: never the quick one, and where it was
    expect(await laidOut()).toBe('yes');
    expect(await flowPositions()).toEqual(before);
    expect(sue.errors).toEqual([]);
  });
});

describe('a behavior of 500 states', () => {
  it('opens at its top, readable, with only the states in view drawn', async () => {
    await open('generated_500.yaml');
    await page.getByTestId('state-s0').waitFor();
    await page.waitForTimeout(300);
    const canvas = await box('editor-canvas');
    for (const name of ['s0', 's1', 's2']) {
      const b = await box(`state-${name}`);
      expect(b.x >= canvas.x && b.y >= canvas.y && b.x + b.width <= canvas.x + canvas.width && b.y + b.height <= canvas.y + canvas.height, name).toBe(true);
      expect(b.width, `${name} readable`).toBeGreaterThan(110);
    }
    // one below the other along the chain, the transition between them drawn
    expect((await box('state-s1')).y).toBeGreaterThan((await box('state-s0')).y);
    await page.getByTestId('rf__edge-t:s0:done').waitFor();
    expect(await drawn()).toBeLessThan(60);
    await page.getByTestId('state-s499').waitFor({ state: 'detached' });
    await screenshot(page, 'large-01-open');
  });

  it('a click selects a state; renamed, it stays where it is drawn', async () => {
    const before = await box('state-s1');
    await page.getByTestId('state-s1').locator('.title').click();
    await expect.poll(() => page.getByTestId('state-name').inputValue()).toBe('s1');
    await page.getByTestId('state-name').fill('second');
    await page.getByTestId('state-name').press('Enter');
    await page.getByTestId('state-second').waitFor();
    await page.waitForTimeout(300);
    const after = await box('state-second');
    expect(Math.abs(after.x - before.x)).toBeLessThan(3);
    expect(Math.abs(after.y - before.y)).toBeLessThan(3);
    await page.getByTestId('rf__edge-t:second:done').waitFor();
  });

  it('Fit shows the whole container and draws the states then in view', async () => {
    await page.getByTestId('fit').click();
    await expect.poll(drawn, { timeout: 10_000 }).toBeGreaterThan(60);
    const canvas = await box('editor-canvas');
    const middle = await box('state-s250');
    expect(middle.y > canvas.y && middle.y < canvas.y + canvas.height).toBe(true);
    await screenshot(page, 'large-02-fit');
    expect(sue.errors).toEqual([]);
    expect(warnings).toEqual([]);
  });
});
