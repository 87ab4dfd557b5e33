"""Run in a fresh Python process by test_fmi_importers.py: restore a serialized FMU state into
a new instance and continue.

    continue_from_state.py FMU STATE_FILE K0 N OUT_NPY OUT_STATE [--no-init]

Instantiates FMU, (unless --no-init) runs setupExperiment/enter/exitInitializationMode,
deserializes STATE_FILE, sets it, runs steps K0 .. K0+N-1 with the shared synthetic inputs,
saves the Real outputs to OUT_NPY and the serialized end state to OUT_STATE.
"""

import pathlib
import sys

import numpy as np
from fmi_harness import Instance, LoadedFmu


def main() -> int:
    fmu_path, state_file, k0, n, out_npy, out_state = sys.argv[1:7]
    init = "--no-init" not in sys.argv[7:]
    fmu = LoadedFmu.open(pathlib.Path(fmu_path))
    inst = Instance(fmu, "fresh-process")
    if init:
        inst.initialize()
    state = inst.slave.deSerializeFMUstate(pathlib.Path(state_file).read_bytes())
    inst.slave.setFMUstate(state)
    y = inst.run(int(k0), int(n))
    np.save(out_npy, y)
    end = inst.slave.getFMUstate()
    pathlib.Path(out_state).write_bytes(inst.slave.serializeFMUstate(end))
    inst.slave.freeFMUstate(end)
    inst.slave.freeFMUstate(state)
    inst.slave.terminate()
    inst.free()
    errors = [m for m in inst.log.messages if m[0] >= 3]
    if errors:
        print(inst.log.text(), file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
