"""Markdown tables for docs/speed.md from bench/results.json (timing,
floor, accuracy), bench/instructions.json (callgrind) and
bench/fmpy_results.json (fmpy host).

    python3 bench/table.py > tables.md
"""
import json
from pathlib import Path

HERE = Path(__file__).resolve().parent
PEERS = {"RackPinionPythonFMU": "RackPinionEHSA"}  # as PEERS in bench/src/main.rs


def load(name):
    path = HERE / name
    return json.loads(path.read_text()) if path.exists() else None


def fmt(x, digits=3):
    if x is None:
        return "–"
    return f"{x:,.0f}" if abs(x) >= 100 else f"{x:.{digits}g}"


def errors_cell(row, key):
    """A rel. RMS figure of the accuracy table, or why there is none."""
    if f"{key}_error" in row:
        return "failed"
    if f"{key}_rel_rms" not in row:
        return "–"
    if key == "integration" and row.get("integration_exact"):
        return "0 (exact)"
    return f"{row[f'{key}_rel_rms']:.2e}"


def max_cell(row, key):
    x = row.get(f"{key}_max_abs_n")
    return "0" if x == 0 else fmt(x)


def main():
    results, instr, fmpy = load("results.json"), load("instructions.json"), load("fmpy_results.json")
    ir = {}
    # Rows carry their "input"; a file from before the road column holds sine rows only.
    default_input = (instr or {}).get("input", "sine")
    for row in (instr or {}).get("rows", []):
        ir[(row["kind"], row["identifier"], row.get("input", default_input), float(row["h"]))] = row["instructions_per_step"]
    # A failed case carries "error" instead of figures: shown as "–".
    ns = {(f["identifier"], c["input"], c["h"]): c.get("ns_per_step") for f in results["fmus"] for c in f["cases"]}
    floor_ns = {(f["identifier"], c["input"], c["h"]): c.get("ns_per_step") for f in results["floors"] for c in f["cases"]}
    twin_of = {ours: peer for peer, ours in PEERS.items()}

    print("| FMU | h [ms] | ns/step sine | ns/step ISO 8608 | steps/s sine "
          "| instructions/step sine | instructions/step ISO 8608 | floor instr./step sine | floor instr./step ISO 8608 "
          "| FMU / floor (sine) | PythonFMU / FMU (instr., sine) | PythonFMU / FMU (time, sine) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for f in results["fmus"]:
        ident = f["identifier"]
        for h in sorted({c["h"] for c in f["cases"]}):
            mine, fl = ir.get(("fmu", ident, "sine", h)), ir.get(("floor", ident, "sine", h))
            mine_road, fl_road = ir.get(("fmu", ident, "iso8608", h)), ir.get(("floor", ident, "iso8608", h))
            peer = twin_of.get(ident)
            peer_ir = ir.get(("fmu", peer, "sine", h)) if peer else None
            peer_ns = ns.get((peer, "sine", h)) if peer else None
            sine = ns.get((ident, "sine", h))
            print(f"| {ident} | {h * 1e3:g} | {fmt(sine)} | {fmt(ns.get((ident, 'iso8608', h)))} "
                  f"| {fmt(1e9 / sine if sine else None)} | {fmt(mine)} | {fmt(mine_road)} | {fmt(fl)} | {fmt(fl_road)} "
                  f"| {fmt(mine / fl if mine and fl else None)} | {fmt(peer_ir / mine if peer_ir and mine else None)} "
                  f"| {fmt(peer_ns / sine if peer_ns and sine else None)} |")
    print()
    # Four absorbers at h = 1 ms on the road: 4 x 1000 steps per simulated second.
    vehicle = []
    for f in results["fmus"]:
        ident = f["identifier"]
        step_ns, step_ir = ns.get((ident, "iso8608", 1e-3)), ir.get(("fmu", ident, "iso8608", 1e-3))
        cpu = f"{fmt(4 * 1000 * step_ns * 1e-6)} ms" if step_ns else "–"
        count = f"{fmt(4 * 1000 * step_ir * 1e-6)} M instructions" if step_ir else "– instructions"
        vehicle.append(f"{ident} {cpu} ({count})")
    print("CPU per simulated second for a four-absorber vehicle (h = 1 ms, ISO 8608 road; "
          "4 × ns/step × 1000 steps, and 4 × instructions/step × 1000 from callgrind): " + ", ".join(vehicle))
    print()
    print("Compute floor timed the same way (ns/step, sine / ISO 8608):", ", ".join(
        f"{i} h = {h * 1e3:g} ms: {fmt(floor_ns[(i, 'sine', h)])} / {fmt(floor_ns.get((i, 'iso8608', h)))}"
        for (i, inp, h) in floor_ns if inp == "sine"))
    print()
    ref = results.get("accuracy_reference", {})
    rtol, h_fine = ref.get("rtol", 1e-10), ref.get("h_fine_s", 1e-6)
    print(f"| FMU | input | h [ms] | integration error, rel. RMS (vs rtol {rtol:g}, same held inputs) "
          f"| co-simulation error, rel. RMS (vs h = {h_fine * 1e6:g} µs) | F error vs FMU at {h_fine * 1e6:g} µs, rel. RMS "
          "| max abs errors [N] (integration / co-sim. / FMU) | CPU per simulated second [ms] |")
    print("|---|---|---|---|---|---|---|---|")
    for row in results["accuracy"]:
        if "force_rel_rms_error" in row:  # a results.json from before the split
            row = dict(row, fmu_rel_rms=row["force_rel_rms_error"], fmu_max_abs_n=row["force_max_abs_error_n"])
        if "error" in row:
            row = dict(row, fmu_error=row["error"])
        step_ns = ns.get((row["identifier"], row["input"], row["h"]))
        cost = step_ns / row["h"] * 1e-6 if step_ns else float("nan")
        maxes = " / ".join(max_cell(row, k) for k in ("integration", "cosim", "fmu"))
        print(f"| {row['identifier']} | {row['input']} | {row['h'] * 1e3:g} | {errors_cell(row, 'integration')} "
              f"| {errors_cell(row, 'cosim')} | {errors_cell(row, 'fmu')} | {maxes} | {cost:.3g} |")
    if fmpy:
        print()
        print(f"| host: {fmpy['host']} | h [ms] | ns/step |")
        print("|---|---|---|")
        for row in fmpy["rows"]:
            print(f"| {row['identifier']} | {row['h'] * 1e3:g} | {fmt(row['ns_per_step'])} |")


if __name__ == "__main__":
    main()
