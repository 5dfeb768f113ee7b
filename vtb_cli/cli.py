"""The ``vtb`` command line: a thin shell over the loader, the core and the writers.

Heavy modules (numpy/scipy core, pandas, matplotlib, dask) are imported inside the commands so
that ``vtb --help`` and ``vtb validate`` start fast.
"""

from __future__ import annotations

import contextlib
import logging
import sys
from pathlib import Path
from typing import Annotated

import typer

from . import __version__
from .errors import CaseError, VtbError

app = typer.Typer(
    name="vtb",
    help="Vehicle-track-bridge dynamics of railway bridges: solve a case, sweep a parameter.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)
logger = logging.getLogger("vtb_cli")
_state = {"debug": False}

CaseArg = Annotated[Path, typer.Argument(help="Case file (YAML).", show_default=False)]
SetOpt = Annotated[
    list[str] | None,
    typer.Option("--set", help="Override a case key: --set analysis.speed_kmh=80 (repeatable).",
                 show_default=False),
]


def _version(value: bool) -> None:
    if value:
        typer.echo(f"vtb {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    debug: Annotated[bool, typer.Option("--debug", help="Show tracebacks and debug logs.")] = False,
    version: Annotated[bool | None, typer.Option(
        "--version", callback=_version, is_eager=True, help="Print the version.")] = None,
) -> None:
    _state["debug"] = debug
    logging.basicConfig(level=logging.DEBUG if debug else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")


@contextlib.contextmanager
def _guard():
    """Turn the project's errors into one message and an exit status (2: bad input)."""
    if _state["debug"]:
        yield
        return
    try:
        yield
    except CaseError as e:
        typer.echo(f"error: {e}", err=True)
        raise typer.Exit(2) from None
    except VtbError as e:
        typer.echo(f"error: {e}", err=True)
        raise typer.Exit(1) from None
    except KeyboardInterrupt:
        typer.echo("interrupted; no partial results were kept", err=True)
        raise typer.Exit(130) from None
    except RuntimeError as e:
        from .core.newmark import IntegrationError

        if isinstance(e, IntegrationError):
            typer.echo(f"error: integration failed: {e}", err=True)
            raise typer.Exit(1) from None
        raise


@app.command()
def run(
    case: CaseArg,
    out: Annotated[Path | None, typer.Option(
        "--out", "-o", help="Results folder [default: results/<case name>].",
        show_default=False)] = None,
    set_: SetOpt = None,
    overwrite: Annotated[bool, typer.Option(
        "--overwrite", help="Replace an existing results folder.")] = False,
) -> None:
    """Solve one case and write history.csv, summary.csv, case.yaml and two plots.

    Example: vtb run configs/paper.yaml --set ballast.vertical_stiffness_kN_per_m2=1e4
    """
    with _guard():
        from .runner import run_case

        c, rows, folder = run_case(case, set_ or [], out, overwrite)
        from .results import describe

        typer.echo(describe(c, rows))
        typer.echo(f"results: {folder}")


@app.command()
def validate(case: CaseArg, set_: SetOpt = None) -> None:
    """Check a case file without computing anything (exit 0 if valid, 2 if not).

    Example: vtb validate configs/paper.yaml
    """
    with _guard():
        from .loader import load_case

        c = load_case(case, set_ or [])
        typer.echo(f"{case}: valid case '{c.name}'")


def main() -> None:
    app()


if __name__ == "__main__":  # pragma: no cover
    main()
