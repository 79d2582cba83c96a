"""Parameter sweep absorber × road class × speed × load on Dask.

    python examples/sweep.py                        # local cluster, 2 workers on 127.0.0.1
    python examples/sweep.py --scheduler tcp://HOST:8786   # any running cluster

Each task is one quarter-car run (examples/quarter_car.py). The FMUs travel
as bytes (scattered once to every worker) and are instantiated inside the
workers, so a remote cluster needs no shared file system, only the Python
packages (fmpy, numpy, scipy). Results: a CSV (or Parquet with pyarrow) and
a heat map PNG of the harvested power (best load per cell). The pneumatic
receiver starts at ambient and needs tens of seconds to charge: short
sweeps show its start-up, not its steady harvest (use --duration 60).
"""
from __future__ import annotations

import argparse
import hashlib
import itertools
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import numpy as np
import pandas as pd

import cosim
import road

#: Modules a worker imports (uploaded to the cluster in dependency order).
MODULES = ("cosim.py", "road.py", "vehicles.py", "quarter_car.py")
_FMU_CACHE: dict[str, str] = {}


def _fmu_on_worker(identifier: str, blob: bytes) -> str:
    """Write the FMU bytes once per worker process; returns the local path."""
    key = hashlib.sha256(blob).hexdigest()[:16]
    if key not in _FMU_CACHE:
        d = Path(tempfile.mkdtemp(prefix=f"ehsa_{key}_"))
        (d / f"{identifier}.fmu").write_bytes(blob)
        _FMU_CACHE[key] = str(d / f"{identifier}.fmu")
    return _FMU_CACHE[key]


def task(identifier: str, blob: bytes, road_class: str, speed: float, r_load: float,
         duration: float, h: float, seed: int, preset: str) -> dict:
    """One quarter-car run inside a worker; failures become a row with the error."""
    import quarter_car
    row = dict(absorber=identifier, road_class=road_class, speed_kmh=speed, R_load_ohm=r_load,
               preset=preset, duration_s=duration)
    t0 = time.perf_counter()
    try:
        res = quarter_car.run(_fmu_on_worker(identifier, blob), preset, road_class, speed, r_load,
                              duration, h, seed, settle=min(1.0, duration / 4))
        row.update(res.summary(), error="")
    except Exception as e:   # one bad point must not end the sweep
        row["error"] = f"{type(e).__name__}: {e}"
    row["wall_s"] = time.perf_counter() - t0
    return row


def connect(scheduler: str | None, workers: int):
    from dask.distributed import Client, LocalCluster
    if scheduler:
        return Client(scheduler), None
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           host="127.0.0.1", dashboard_address=None)
    return Client(cluster), cluster


def sweep(absorbers, classes, speeds, loads, duration=2.5, h=None, seed=0, preset="002",
          scheduler=None, workers=2, show_progress=True) -> pd.DataFrame:
    """Run the full grid on a Dask cluster; returns one row per point. h:
    the communication step [s], by default each absorber's SSP package's
    (quarter_car.coupling_step: at 1 ms the cable's coupling diverges)."""
    from dask.distributed import progress
    import quarter_car
    raw = {a: cosim.fmu_file(a).read_bytes() for a in absorbers}
    steps = {a: quarter_car.coupling_step(a) if h is None else h for a in absorbers}
    client, cluster = connect(scheduler, workers)
    try:
        for m in MODULES:
            client.upload_file(str(HERE / m), load=False)   # load=True would re-import cosim here (the local scheduler shares this process)
        blobs = {a: client.scatter(b, broadcast=True) for a, b in raw.items()}
        futures = [client.submit(task, a, blobs[a], c, s, r, duration, steps[a], seed, preset, pure=False)
                   for a, c, s, r in itertools.product(absorbers, classes, speeds, loads)]
        if show_progress:
            progress(futures)
            print()
        return pd.DataFrame(client.gather(futures))
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def heatmap(df: pd.DataFrame, path: Path):
    """Per absorber: harvested power at the best load of each (class, speed)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    ok = df[df.error == ""]
    absorbers = list(dict.fromkeys(df.absorber))
    fig, axes = plt.subplots(1, len(absorbers), figsize=(4.6 * len(absorbers) + 1, 4), squeeze=False)
    best = ok.loc[ok.groupby(["absorber", "road_class", "speed_kmh"]).P_elec_W.idxmax()]
    vmin = max(best.P_elec_W.min(), 1e-3) if len(best) else 1e-3
    vmax = max(best.P_elec_W.max(), vmin * 10) if len(best) else 1.0
    for ax, a in zip(axes[0], absorbers):
        b = best[best.absorber == a]
        classes = sorted(df.road_class.unique())
        speeds = sorted(df.speed_kmh.unique())
        grid = np.full((len(classes), len(speeds)), np.nan)
        for _, r in b.iterrows():
            grid[classes.index(r.road_class), speeds.index(r.speed_kmh)] = r.P_elec_W
        im = ax.imshow(grid, origin="lower", aspect="auto", norm=LogNorm(vmin, vmax), cmap="viridis")
        for _, r in b.iterrows():
            i, j = classes.index(r.road_class), speeds.index(r.speed_kmh)
            ax.text(j, i, f"{r.P_elec_W:.3g} W\n{r.R_load_ohm:g} Ω", ha="center", va="center", fontsize=7,
                    color="w" if r.P_elec_W < np.sqrt(vmin * vmax) else "k")
        ax.set_xticks(range(len(speeds)), [f"{s:g}" for s in speeds])
        ax.set_yticks(range(len(classes)), classes)
        ax.set_xlabel("vehicle speed [km/h]")
        ax.set_ylabel("ISO 8608 road class")
        ax.set_title(a)
    fig.colorbar(im, ax=axes[0].tolist(), label="mean harvested power P_elec [W] (best load)")
    fig.suptitle(f"Quarter car ({df.preset.iloc[0]}): harvested power, best of R_load = "
                 f"{', '.join(f'{r:g}' for r in sorted(df.R_load_ohm.unique()))} Ω", y=1.03)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scheduler", default=None, help="address of a running Dask scheduler (default: local cluster)")
    ap.add_argument("--workers", type=int, default=2, help="local-cluster worker processes")
    ap.add_argument("--absorbers", nargs="+", default=cosim.available(), help="FMU identifiers (default: all in dist/)")
    ap.add_argument("--classes", nargs="+", default=["A", "B", "C", "D"], choices=list(road.CLASSES))
    ap.add_argument("--speeds", nargs="+", type=float, default=[40, 80, 120], help="[km/h]")
    ap.add_argument("--loads", nargs="+", type=float, default=[10, 100], help="R_load [Ohm]")
    ap.add_argument("--duration", type=float, default=2.5, help="simulated time per point [s]")
    ap.add_argument("--preset", default="002", choices=["002", "twizy", "focus"])
    ap.add_argument("--out", type=Path, default=cosim.ROOT / "out" / "sweep")
    ap.add_argument("--format", choices=["csv", "parquet"], default="csv")
    a = ap.parse_args(argv)
    if not a.absorbers:
        ap.error("no absorber FMU in dist/: run `cargo run --release -p build-fmu` first")
    n = len(a.absorbers) * len(a.classes) * len(a.speeds) * len(a.loads)
    print(f"sweep: {n} quarter-car runs of {a.duration:g} s on "
          f"{a.scheduler or f'a local cluster ({a.workers} workers, 127.0.0.1)'}")
    t0 = time.perf_counter()
    df = sweep(a.absorbers, a.classes, a.speeds, a.loads, a.duration, preset=a.preset,
               scheduler=a.scheduler, workers=a.workers)
    a.out.mkdir(parents=True, exist_ok=True)
    table = a.out / f"sweep.{a.format}"
    df.to_parquet(table) if a.format == "parquet" else df.to_csv(table, index=False)
    heatmap(df, a.out / "sweep_heatmap.png")
    failed = df[df.error != ""]
    print(f"{len(df) - len(failed)} of {len(df)} points ok in {time.perf_counter() - t0:.1f} s; "
          f"wrote {table} and {a.out / 'sweep_heatmap.png'}")
    for _, r in failed.iterrows():
        print("FAILED", r.absorber, r.road_class, r.speed_kmh, r.R_load_ohm, r.error)
    ok = df[df.error == ""]
    if len(ok):
        print(ok.groupby(["absorber", "R_load_ohm"]).P_elec_W.agg(["min", "max"]).round(2).to_string())
    return df


if __name__ == "__main__":
    main()
