import { defineConfig } from 'vitest/config';

// No framework plugin: Vite's own transformer compiles TSX with React's automatic JSX runtime.
export default defineConfig({
  base: './',
  build: {
    outDir: 'dist',
    chunkSizeWarningLimit: 2000,
    sourcemap: true,
    rollupOptions: {
      // bench.html: the editor's canvas on a generated behavior, for bench/render.mjs
      input: { main: 'index.html', bench: 'bench.html' },
      onwarn(warning, warn) {
        // @xyflow/react marks itself "use client" for React Server Components; irrelevant here
        if (warning.code === 'MODULE_LEVEL_DIRECTIVE') return;
        warn(warning);
      },
    },
  },
  server: {
    // `npm run dev` talks to a station on its default port (tandem ocs --port 7460).
    proxy: { '/api': 'http://127.0.0.1:7460' },
  },
  test: {
    include: ['test/**/*.test.ts'],
    environment: 'node',
  },
});
