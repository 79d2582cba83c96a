"""One side of the cross-process FMU-state test, run as its own process.

    python state_worker.py save ID STATE_FILE   run 300 steps, serialize the
        state to STATE_FILE, then print the next 200 of the first two Real
        outputs (F, P_elec; the car's v_piston, travel) as hex floats
    python state_worker.py load ID STATE_FILE   fresh instance (never
        initialised), deserialize + set the state, print the next 200
A fourth argument 3 uses the model's FMI 3.0 archive (default 2).
"""
import json
import sys

from support import Sim, sinusoid

H = 1e-3
V, _, _ = sinusoid(0.01, 2.0)


def steps(sim, k0, n):
    io = sim.io
    out = []
    for k in range(k0, k0 + n):
        sim.slave.setReal([sim.vr[io.drive]], [io.drive_scale * V(k * H)])
        sim.slave.doStep(k * H, H)
        out.append([x.hex() for x in sim.get(*io.outputs[:2])])
    return out


def main(mode, identifier, state_file, fmi="2"):
    Sim.fmi = int(fmi)
    if mode == "save":
        sim = Sim(identifier)
        steps(sim, 0, 300)
        state = sim.slave.getFMUstate()
        with open(state_file, "wb") as f:
            f.write(sim.slave.serializeFMUstate(state))
        sim.slave.freeFMUstate(state)
    else:
        sim = Sim(identifier, initialize=False)
        with open(state_file, "rb") as f:
            state = sim.slave.deSerializeFMUstate(f.read())
        sim.slave.setFMUstate(state)
        sim.slave.freeFMUstate(state)
    print(json.dumps({"outputs": steps(sim, 300, 200), "messages": [m[2] for m in sim.messages]}))


if __name__ == "__main__":
    main(*sys.argv[1:])
