#!/usr/bin/env node
// The installed `evogait` command: compiles the TypeScript sources on load with tsx.
import { register } from 'tsx/esm/api';

register();
await import('../src/cli/main.ts');
