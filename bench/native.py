"""Native MuJoCo stepping for `npm run bench`: the same MJCF models and control sequences as
the WebAssembly run, stepped by `mujoco.rollout` (MuJoCo's own C loop, one thread), so that
Python's per-step overhead is not counted. Prints one JSON object on stdout.

Usage: native.py MANIFEST.json

The manifest: {"reps": R, "warmup_seconds": s, "characters": [{"id", "model", "nu",
"sequences": [{"name", "file", "steps": [n, ...], "passes": P}]}]}. A sequence file holds
float64 controls, row after row, for each of its `steps` entries in turn; each entry is
stepped from the model's initial state (mj_resetData + mj_forward), `passes` times per
repetition.
"""

import json
import sys
import time

import numpy as np
import mujoco
from mujoco import rollout


def initial_state(model, data):
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    mujoco.mj_resetData(model, data)
    mujoco.mj_forward(model, data)
    state = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state, spec)
    return state


def main():
    with open(sys.argv[1], encoding="utf-8") as f:
        manifest = json.load(f)
    reps = int(manifest["reps"])
    warmup = float(manifest.get("warmup_seconds", 0.5))
    out = {"mujoco": mujoco.__version__, "numpy": np.__version__, "python": sys.version.split()[0], "characters": {}}
    for c in manifest["characters"]:
        model = mujoco.MjModel.from_xml_path(c["model"])
        data = mujoco.MjData(model)
        s0 = initial_state(model, data)
        nu = int(c["nu"])
        result = {"nq": model.nq, "nv": model.nv, "nu": model.nu, "sequences": {}}
        for seq in c["sequences"]:
            flat = np.fromfile(seq["file"], dtype="<f8")
            steps = [int(n) for n in seq["steps"]]
            passes = int(seq.get("passes", 1))
            jobs = []
            at = 0
            for n in steps:
                ctrl = flat[at * nu:(at + n) * nu].reshape(1, n, nu)
                at += n
                init = np.tile(s0, (passes, 1))
                state = np.empty((passes, n, s0.size))
                sensordata = np.empty((passes, n, model.nsensordata))
                jobs.append((n, ctrl, init, state, sensordata))

            def run_once():
                for n, ctrl, init, state, sensordata in jobs:
                    rollout.rollout(model, data, init, ctrl, nstep=n, state=state, sensordata=sensordata)

            end = time.perf_counter() + warmup
            while True:
                run_once()
                if time.perf_counter() >= end:
                    break
            rates = []
            total = passes * sum(steps)
            for _ in range(reps):
                t = time.perf_counter()
                run_once()
                rates.append(total / (time.perf_counter() - t))
            # Final qpos of the first entry (state layout: time, qpos, qvel, …).
            final_qpos = jobs[0][3][0, -1, 1:1 + model.nq].tolist() if jobs else []
            result["sequences"][seq["name"]] = {"steps_per_second": rates, "steps_per_rep": total, "final_qpos": final_qpos}
        out["characters"][c["id"]] = result
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
