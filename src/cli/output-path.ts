/**
 * Where a command will write, checked before it does any work: a run of hours must not be lost
 * at its end to a missing folder, and a file the user keeps must not be replaced unasked. Files
 * are replaced by a rename (`writeReplacing`), which would put a regular file in the place of a
 * device such as /dev/null, so only regular files are written; through a symbolic link, the file
 * it points to is replaced.
 */
import { accessSync, constants, lstatSync, readlinkSync, realpathSync, renameSync, rmSync, statSync, writeFileSync, type Stats } from 'node:fs';
import { dirname, resolve } from 'node:path';

function statOf(path: string): Stats | undefined {
  try {
    return statSync(path);
  } catch {
    return undefined;
  }
}

/**
 * Why `flag`'s `path` cannot take the file the command writes, or undefined. An existing file
 * is replaced only where `replace` says so; otherwise the error is `exists`, which says what to do.
 */
export function outputProblem(flag: string, path: string, replace: boolean, exists = 'give another file'): string | undefined {
  const stat = statOf(path);
  if (stat?.isDirectory()) return `${flag} ${path} is a folder; give a file name`;
  if (stat && !stat.isFile()) return `${flag} ${path} is not a regular file; give a file name`;
  if (stat && !replace) return `${flag} ${path} exists; ${exists}`;
  const file = fileOf(path);
  const folder = dirname(resolve(file));
  const parent = statOf(folder);
  if (!parent) return `${flag} ${path}: there is no folder ${folder}`;
  if (!parent.isDirectory()) return `${flag} ${path}: ${folder} is not a folder`;
  try {
    accessSync(folder, constants.W_OK);
  } catch {
    return `${flag} ${path}: cannot write in ${folder}`;
  }
  // The folder may still refuse the file (a name too long, /proc, a read-only mount): make the
  // temporary file `writeReplacing` will write, and take it away, so that it is said now.
  const temporary = temporaryOf(file);
  const leftover = statOf(temporary);
  if (leftover && !leftover.isFile()) return `${flag} ${path}: ${temporary}, where it is written first, is not a regular file; remove it or give another file`;
  if (!leftover) {
    try {
      writeFileSync(temporary, '', { flag: 'wx' });
      rmSync(temporary);
    } catch (err) {
      const e = err as NodeJS.ErrnoException;
      return `${flag} ${path}: cannot write a file there: ${e.code ?? ''}${e.code ? ': ' : ''}${e.message.replace(/^\w+: /, '').replace(/, \w+ '.*'$/, '')}`;
    }
  }
  return undefined;
}

/** The file `writeReplacing` writes before its rename to `file` (`fileOf` the path given: beside the file a link points to). */
const temporaryOf = (file: string): string => `${file}.tmp`;

/**
 * The file that `path` names: a symbolic link's target, there or not yet (a rename over the
 * link would put a file in its place), else `path`.
 */
function fileOf(path: string): string {
  try {
    if (!lstatSync(path).isSymbolicLink()) return path;
  } catch {
    return path; // not there yet
  }
  try {
    return realpathSync(path);
  } catch {
    return resolve(dirname(path), readlinkSync(path)); // a link to a file not made yet
  }
}

/** Whether two paths name one file: the same path, or (both existing) the same inode. */
export function sameFile(a: string, b: string): boolean {
  if (resolve(a) === resolve(b)) return true;
  const [x, y] = [statOf(a), statOf(b)];
  return x !== undefined && y !== undefined && x.dev === y.dev && x.ino === y.ino;
}

/**
 * Writes `data` to `path` through a temporary file beside it and a rename, so that a write that
 * fails (a full disk, a file-size limit) leaves the file that was there, or none, and no piece
 * of the new one.
 */
export function writeReplacing(path: string, data: string | Uint8Array): void {
  const file = fileOf(path);
  const temporary = temporaryOf(file);
  try {
    writeFileSync(temporary, data);
    renameSync(temporary, file);
  } catch (err) {
    rmSync(temporary, { force: true });
    throw err;
  }
}
