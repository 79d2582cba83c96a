"""Regenerate the variable tables of docs/variables.md from the model tables
(`build-fmu --variables-md`); a build-fmu test fails while they are stale."""
import subprocess
from pathlib import Path

root = Path(__file__).resolve().parents[1]
tables = subprocess.run(["cargo", "run", "-q", "--release", "-p", "build-fmu", "--", "--variables-md"],
                        cwd=root, check=True, capture_output=True, text=True).stdout
page = root / "docs" / "variables.md"
text = page.read_text()
start = text.index("#### ")
end = text.index("Each FMU's `documentation/index.html`")
page.write_text(text[:start] + tables.rstrip() + "\n\n" + text[end:])
