import { defineConfig } from 'vitest/config';
import e2e from './vitest.e2e.config';

// The paper's Fig. 5 played through the browser against `tandem demo` (scripts/ui.sh fig5): the
// end-to-end settings with only the demo's files (mergeConfig would add them to the e2e files).
export default defineConfig({ ...e2e, test: { ...e2e.test, include: ['e2e/**/*.demo.ts'], testTimeout: 150_000 } });
