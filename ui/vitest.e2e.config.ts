import { defineConfig } from 'vitest/config';

// End-to-end tests: a real `tandem onboard` and `tandem ocs` (build/bin/tandem, or TANDEM_BIN), the
// built UI (dist/) served by the station, Debian's Chromium driven by playwright-core.
export default defineConfig({
  test: {
    include: ['e2e/**/*.e2e.ts'],
    environment: 'node',
    testTimeout: 120_000,
    hookTimeout: 90_000,
    fileParallelism: false,
    sequence: { concurrent: false },
    reporters: ['verbose'],
    // the steps of a scenario build on each other: the first failure is the one to read
    bail: 1,
  },
});
