// A Node worker thread does not inherit its parent's TypeScript loader: register tsx, then load
// the TypeScript module named by workerData.module (the pattern of src/evaluate/node-worker-entry.mjs).
import { workerData } from 'node:worker_threads';
import { register } from 'tsx/esm/api';

register();
await import(workerData.module);
