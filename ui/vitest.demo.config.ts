import { defineConfig, mergeConfig } from 'vitest/config';
import e2e from './vitest.e2e.config';

// The paper's Fig. 5 played through the browser against `tandem demo` (scripts/ui.sh fig5).
export default mergeConfig(e2e, defineConfig({ test: { include: ['e2e/**/*.demo.ts'], testTimeout: 150_000 } }));
