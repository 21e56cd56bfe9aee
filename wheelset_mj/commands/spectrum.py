"""``wheelset-mj spectrum RUN.csv|RUN.rrd [--entity E ...] [--column C ...] [--out PREFIX]``:
Welch power spectral densities of a run's series (``wheelset_mj.analysis.spectrum``), written as
PREFIX.csv and drawn as PREFIX.png (``wheelset_mj.output.spectrum``)."""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

from wheelset_mj.commands.common import add_force_argument, dump_json
from wheelset_mj.errors import ParameterError


def register(sub: Any, parent: argparse.ArgumentParser) -> None:
    """Add the ``spectrum`` sub-command."""
    p = sub.add_parser(
        "spectrum",
        parents=[parent],
        help="Welch PSD of a run's series (simulate --csv or a recording): a PNG and a CSV",
    )
    p.add_argument("run", metavar="RUN", help="the CSV of simulate --csv, or a recording (.rrd)")
    p.add_argument(
        "--entity",
        nargs="+",
        default=None,
        metavar="ENTITY",
        help="recordings: entity paths or prefixes, e.g. series/pose/lateral (every column "
        "under them, unless --column picks some)",
    )
    p.add_argument(
        "--column",
        nargs="+",
        default=None,
        metavar="NAME",
        help="columns by name, e.g. lateral yaw lateral_creep_force_right",
    )
    p.add_argument(
        "--segment",
        type=float,
        default=None,
        metavar="S",
        help="Welch segment length [s] (default 8 s, or the whole run if shorter)",
    )
    p.add_argument("--out", metavar="PREFIX", help="write PREFIX.csv and PREFIX.png")
    p.add_argument("--json", action="store_true", help="print a summary as JSON (SI units)")
    add_force_argument(p)
    p.set_defaults(handler=run)


def select_columns(names: list[str], columns: list[str] | None, from_entities: bool) -> list[str]:
    """The series to analyse: ``columns`` (each checked), else every series read (after
    ``--entity``), else a one-line error listing the choices."""
    series = [n for n in names if n != "time"]
    if columns:
        unknown = [c for c in columns if c not in series]
        if unknown:
            raise ParameterError(
                f"--column {', '.join(unknown)} not in the run; valid: {', '.join(series)}"
            )
        return list(columns)
    if from_entities:
        return series
    raise ParameterError(f"choose --column NAME (one or more of: {', '.join(series)})")


def out_paths(prefix: str) -> tuple[Path, Path]:
    base = Path(prefix)
    if base.suffix in (".csv", ".png"):
        base = base.with_suffix("")
    if not base.parent.is_dir():
        raise ParameterError(f"--out {prefix!r}: folder {str(base.parent)!r} does not exist")
    return base.with_suffix(".csv"), base.with_suffix(".png")


def _checked_out_paths(args: argparse.Namespace) -> tuple[Path, Path]:
    """``out_paths`` checked before computing: existing files need ``--force``, the run
    read is never one of them."""
    from wheelset_mj.atomic import check_target

    csv, png = out_paths(args.out)
    inputs = (args.run,)
    return (
        check_target(csv, "--out", args.force, inputs=inputs),
        check_target(png, "--out", args.force, inputs=inputs),
    )


def run(args: argparse.Namespace) -> int:
    """Compute the spectra; write and draw them with ``--out``; print a summary."""
    from wheelset_mj.analysis.spectrum import sample_rate, welch_spectrum
    from wheelset_mj.output.spectrum import read_run_table, spectrum_figure, write_spectrum_csv

    paths = _checked_out_paths(args) if args.out else None
    columns, units = read_run_table(args.run, args.entity)
    names = select_columns(list(columns), args.column, bool(args.entity))
    rate = sample_rate(columns["time"])
    spectra = [welch_spectrum(n, columns[n], rate, units.get(n, ""), args.segment) for n in names]
    if paths is not None:
        write_spectrum_csv(spectra, paths[0])
        spectrum_figure(spectra, paths[1], title=f"{Path(args.run).name}: Welch PSD")
    summary = [
        {
            "name": s.name,
            "unit": s.unit,
            "rms": math.sqrt(max(s.variance, 0.0)),
            "peak_frequency": s.peak()[0],
            "peak_psd": s.peak()[1],
        }
        for s in spectra
    ]
    if args.json:
        payload: dict[str, Any] = {
            "run": str(args.run),
            "rate": rate,
            "segment_samples": spectra[0].segment,
            "resolution": rate / spectra[0].segment,
            "convention": "one-sided PSD per Hz; variance = integral over 0..fs/2",
            "spectra": summary,
        }
        if paths is not None:
            payload["out"] = {"csv": str(paths[0]), "png": str(paths[1])}
        print(dump_json(payload))
        return 0
    print(f"spectrum of {args.run}: {rate:g} Hz, {spectra[0].segment} samples per segment")
    print(f"{'series':>34s}{'rms':>14s}{'peak [Hz]':>12s}  unit")
    for row in summary:
        print(f"{row['name']:>34s}{row['rms']:14.5g}{row['peak_frequency']:12.4g}  {row['unit']}")
    if paths is not None:
        print(f"wrote {paths[0]} and {paths[1]}")
    return 0
