"""Run the reference drive through libcosim (run as its own process so that
FMI Library's log lines on stdout/stderr can be checked by the caller).

    python libcosim_run.py X.fmu STEPS   prints JSON [[F, P_elec], ...] as hex

The drive and outputs are the FMU's own (support.Interface): the car's
F_absorber, v_piston and travel.
"""
import json
import math
import sys
from pathlib import Path

from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimManipulator import CosimManipulator
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

from support import interface

H_NS = 1_000_000  # 1 ms


def main(path, steps):
    log_output_level(CosimLogLevel.INFO)  # so that warnings cannot hide
    ex = CosimExecution.from_step_size(step_size=H_NS)
    idx = ex.add_local_slave(CosimLocalSlave(fmu_path=path, instance_name="absorber"))
    vr = {v.name.decode(): v.reference for v in ex.slave_variables(idx)}
    io = interface(Path(path))
    man = CosimManipulator.create_override()
    ex.add_manipulator(man)
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    w = 2 * math.pi * 2.0
    out = []
    for k in range(int(steps)):
        man.slave_real_values(idx, [vr[io.drive]], [io.drive_scale * 0.01 * w * math.cos(w * k * 1e-3)])
        assert ex.step()
        out.append([x.hex() for x in obs.last_real_values(idx, [vr[n] for n in io.outputs[:2]])])
    print("RESULT " + json.dumps(out))


if __name__ == "__main__":
    main(*sys.argv[1:])
