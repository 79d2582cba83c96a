"""The counts of one cargo-mutants run (scripts/mutants.sh): generated,
caught, timed out (the mutant hangs a test: caught too), unviable (does
not build), equivalent (missed, and listed with a reason) and survived. A
missed mutant that the equivalence list does not name fails the run.

    python3 scripts/mutants_report.py MUTANTS_OUT EQUIVALENT FOLDER

The list's lines are `<file>: <mutant> @ <source line> | <reason>`: the
mutant as cargo-mutants names it, without its line and column (they move
with every edit), and the text of the line it mutates (which tells two
mutants of one function apart); `#` starts a comment.
"""
import re
import sys
from pathlib import Path

LOCATION = re.compile(r"^(?P<file>[^:]+):\d+:\d+: (?P<what>.+)$")


def lines(path: Path) -> list[str]:
    return [line for line in path.read_text().splitlines() if line.strip()] if path.exists() else []


def key(mutant: str) -> str:
    m = LOCATION.match(mutant)
    if not m:
        return mutant
    line = int(mutant.split(":")[1])
    source = Path(m["file"]).read_text().splitlines()[line - 1].strip()
    return f"{m['file']}: {m['what']} @ {source}"


def equivalents(path: Path) -> dict[str, str]:
    out = {}
    for line in lines(path):
        if line.lstrip().startswith("#"):
            continue
        mutant, _, reason = line.partition(" | ")
        if not reason.strip():
            raise SystemExit(f"{path}: no reason given for {mutant}")
        out[mutant.strip()] = reason.strip()
    return out


def main(out: Path, equivalent: Path, folder: str) -> int:
    kinds = {k: lines(out / f"{k}.txt") for k in ("caught", "previously_caught", "unviable", "missed", "timeout")}
    listed = {k: v for k, v in equivalents(equivalent).items() if k.startswith(folder)}
    survivors = kinds["missed"]
    explained = [m for m in survivors if key(m) in listed]
    unexplained = [m for m in survivors if key(m) not in listed]
    generated = sum(len(v) for v in kinds.values())
    caught = len(kinds["caught"]) + len(kinds["previously_caught"])
    print(f"{folder}: {generated} mutants: {caught} caught, {len(kinds['timeout'])} timed out, "
          f"{len(kinds['unviable'])} unviable, "
          f"{len(explained)} equivalent (listed), {len(unexplained)} survived unexplained")
    for m in unexplained:
        print(f"   survived: {m}")
    return 1 if unexplained else 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1]), Path(sys.argv[2]), sys.argv[3]))
