/**
 * A build step for pages with a strict Content-Security-Policy: MuJoCo's embind glue builds its
 * function wrappers with `new Function(…)`, which `script-src` refuses unless it allows
 * 'unsafe-eval' (`'wasm-unsafe-eval'` covers only the WebAssembly compile). This Vite plugin
 * replaces the two `new Function` sites of the pinned 3.9.0 glue with closures that do what the
 * generated code does (emscripten's own `DYNAMIC_EXECUTION=0` invoker, in the same order: check
 * the argument count, wire `this` and the arguments, call, run destructors, read the result).
 *
 * Only page builds need it (the widget, the app's main thread): a worker's CSP comes from its
 * own response, and Node runs the glue untouched. The build fails if the glue no longer has the
 * exact lines replaced, so a new MuJoCo version cannot slip through with `new Function` left.
 */
import type { Plugin } from 'vite';

const GLUE = /[\\/]@mujoco[\\/]mujoco[\\/]mujoco\.js$/;

/** [the glue's exact text, what replaces it]. */
const PATCHES: readonly [string, string][] = [
  [
    `let [args, invokerFnBody] = createJsInvoker(argTypes, isClassMethodFunc, returns, isAsync);
      var invokerFn = new Function(...args, invokerFnBody)(...closureArgs);`,
    `var invokerFn = (function (argTypes, isClassMethodFunc, returns, needsDestructorStack, humanName, invoker, fn, minArgs, maxArgs) {
        var argCount = argTypes.length - 2;
        return function (...args) {
          checkArgCount(args.length, minArgs, maxArgs, humanName, throwBindingError);
          var destructors = needsDestructorStack ? [] : null;
          var wired = [fn];
          var thisWired;
          if (isClassMethodFunc) { thisWired = argTypes[1]['toWireType'](destructors, this); wired.push(thisWired); }
          var first = wired.length;
          for (var i = 0; i < argCount; ++i) wired.push(argTypes[i + 2]['toWireType'](destructors, args[i]));
          var rv = invoker(...wired);
          if (needsDestructorStack) runDestructors(destructors);
          else for (var i = isClassMethodFunc ? 1 : 2; i < argTypes.length; ++i) {
            if (argTypes[i].destructorFunction !== null) argTypes[i].destructorFunction(i === 1 ? thisWired : wired[first + i - 2]);
          }
          if (returns) return argTypes[0]['fromWireType'](rv);
        };
      })(argTypes, isClassMethodFunc, returns, needsDestructorStack, humanName, cppInvokerFunc, cppTargetFunc, minArgs, expectedArgCount);`,
  ],
  [
    `var invokerFunction = new Function(...params, functionBody)(...args);`,
    `var invokerFunction = function (obj, func, destructorsRef, argsPtr) {
        var list = kind === /* FUNCTION */ 0 ? [obj] : [];
        var offset = 0;
        for (var i = 0; i < argCount; ++i) {
          list.push(types[i].readValueFromPointer(argsPtr + offset));
          offset += types[i].argPackAdvance;
        }
        var rv = kind === /* CONSTRUCTOR */ 1 ? new func(...list) : func.call(...list);
        if (!retType.isVoid) return emval_returnValue(retType, destructorsRef, rv);
      };`,
  ],
];

/** Patches the MuJoCo glue so that it runs without 'unsafe-eval'. */
export function mujocoWithoutEval(): Plugin {
  return {
    name: 'evogait:mujoco-without-eval',
    enforce: 'pre',
    transform(code, id) {
      if (!GLUE.test(id.split('?')[0])) return null;
      let out = code;
      for (const [from, to] of PATCHES) {
        const at = out.indexOf(from);
        if (at < 0 || out.indexOf(from, at + 1) >= 0) {
          this.error(`mujoco-without-eval: the MuJoCo glue (${id}) no longer has the expected embind line ${JSON.stringify(from.split('\n')[0])}; update wasm/vite-no-eval.ts for this version`);
        }
        out = out.slice(0, at) + to + out.slice(at + from.length);
      }
      if (/new Function\(/.test(out.replace(/\/\/.*$/gm, ''))) this.error('mujoco-without-eval: the MuJoCo glue still calls new Function after patching');
      return { code: out, map: null };
    },
  };
}
