"""Running a case from a file: load, solve, write atomically. Shared by ``run`` and ``sweep``."""

from __future__ import annotations

from pathlib import Path

from .atomic import atomic_dir
from .build import solve
from .case import Case
from .loader import load_case
from .results import write_run
from .summary import PointSummary


def default_folder(case: Case) -> Path:
    return Path("results") / (case.name or "case")


def run_case(path: Path, overrides: list[str], out: Path | None = None,
             overwrite: bool = False) -> tuple[Case, list[PointSummary], Path]:
    case = load_case(path, overrides)
    folder = Path(out) if out is not None else default_folder(case)
    with atomic_dir(folder, overwrite) as tmp:
        r = solve(case)
        rows = write_run(tmp, case, r)
    return case, rows, folder
