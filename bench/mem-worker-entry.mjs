// A Node worker thread does not inherit its parent's TypeScript loader: register tsx, then
// load the real worker (the same pattern as src/evaluate/node-worker-entry.mjs).
import { register } from 'tsx/esm/api';

register();
await import('./mem-worker.ts');
