"""Run in a fresh Python process by test_fmi_importers.py (so a crash in libcosim or in the
FMU cannot take pytest down): simulate one FMU in libcosim through libcosimpy.

    libcosim_run.py FMU STEP_NS STOP_NS OUT_JSON N_INSTANCES VR [VR ...]

Loads N_INSTANCES instances of FMU as CosimLocalSlaves into one
CosimExecution.from_step_size(STEP_NS) (libcosim counts time in integer nanoseconds; it steps
the slaves on its thread pool), attaches a last-value observer, simulate_until(STOP_NS) and
writes {"added": [indices], "ok": bool, "status": {...}, "last": [[values of VR] per
instance], "error": last libcosim error message} to OUT_JSON.
"""

import json
import sys

from libcosimpy._internal import get_last_error_message
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave


def main() -> int:
    fmu_path, step_ns, stop_ns, out_json, n_instances = sys.argv[1:6]
    vrs = [int(v) for v in sys.argv[6:]]
    log_output_level(CosimLogLevel.WARNING)
    result = {}
    execution = CosimExecution.from_step_size(step_size=int(step_ns))
    slaves = [CosimLocalSlave(fmu_path=fmu_path, instance_name=f"slave{i}") for i in range(int(n_instances))]
    indices = [execution.add_local_slave(local_slave=slave) for slave in slaves]
    result["added"] = indices
    if min(indices) < 0:
        result["error"] = get_last_error_message()
        with open(out_json, "w") as f:
            json.dump(result, f)
        return 2
    observer = CosimObserver.create_last_value()
    result["observer_added"] = execution.add_observer(observer=observer)
    result["ok"] = execution.simulate_until(target_time=int(stop_ns))
    status = execution.status()
    result["status"] = {
        "current_time": status.current_time,
        "state": int(status.state),
        "error_code": int(status.error_code),
    }
    result["error"] = get_last_error_message()
    result["last"] = [
        observer.last_real_values(slave_index=index, variable_references=vrs) if vrs else [] for index in indices
    ]
    with open(out_json, "w") as f:
        json.dump(result, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
