// The file a Node worker thread starts from: plain JavaScript, because a worker thread does not
// inherit the TypeScript loader of its parent. It registers tsx, then loads the real worker.
import { register } from 'tsx/esm/api';

register();
await import('./node-worker.ts');
