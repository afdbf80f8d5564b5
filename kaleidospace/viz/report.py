"""Rendering of the sweeps' results: the fibre-dimension table and the verification report.

The computations (:mod:`kaleidospace.analysis.tables`, :mod:`kaleidospace.analysis.verify`)
return values; this module writes them as CSV, JSON (the package's one serialiser,
:func:`kaleidospace.results.dumps`), Markdown and matplotlib figures.

Examples
--------
>>> from kaleidospace.analysis.tables import fibre_dimension_table
>>> t = fibre_dimension_table([5], c_grid=[0.0], orientations=["anti"], workers=1,
...                           progress=False, include_extremes=False, starts=2, samples=1)
>>> table_markdown(t).splitlines()[0]
'# Fibre-dimension table'
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

import matplotlib.pyplot as plt

from ..analysis.tables import DIMENSION_KINDS, FibreTable, TableRow
from ..analysis.verify import CLAIMS, TOLERANCES, VerdictCode, VerificationReport
from ..fileio import atomic_write, prepare_output_dir
from ..results import dumps, to_jsonable
from .render import save_figure

if TYPE_CHECKING:     # the certifier (python-flint) is imported only by `verify --certify`
    from ..certify.report import CertifiedReport

__all__ = ["TABLE_CSV_FIELDS", "write_table", "table_markdown", "plot_table",
           "write_verification_report", "verification_markdown", "verification_figures"]

#: the columns of table.csv
TABLE_CSV_FIELDS = ("n", "orientation", "c", "label", "expected_generic", "nonempty", "starts",
                    "reached", "best_residual", "generic_samples", "degenerate_samples",
                    "degenerate_strata", "zariski", "complex", "real", "zariski_status",
                    "complex_status", "real_status", "critical_interval")


def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, (list, tuple)):
        return "; ".join(str(x) for x in v)
    return str(v)


# ---------------------------------------------------------------------------- the table
def write_table(table: FibreTable, out_dir: str | Path, plot: bool = True) -> dict[str, str]:
    """Write table.csv, table.json, table.md (and dimension.png); return their paths."""
    out = prepare_output_dir(out_dir)
    paths = {"csv": out / "table.csv", "json": out / "table.json", "md": out / "table.md"}
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\r\n")
    w.writerow(TABLE_CSV_FIELDS)
    for r in table.rows:
        data = to_jsonable(r)
        w.writerow([_cell(data[k]) for k in TABLE_CSV_FIELDS])
    atomic_write(paths["csv"], buf.getvalue())
    atomic_write(paths["json"], dumps(table, indent=1))
    atomic_write(paths["md"], table_markdown(table))
    if plot:
        paths["png"] = out / "dimension.png"
        plot_table(table, paths["png"])
    return {k: str(v) for k, v in paths.items()}


def table_markdown(table: FibreTable) -> str:
    """The table as Markdown, with its parameters and the meaning of the three kinds."""
    lines = ["# Fibre-dimension table", "",
             f"Seed {table.seed}; backend {table.backend}; parameters "
             f"`{json.dumps(to_jsonable(table.params), sort_keys=True)}`.", "",
             "Dimensions are modulo O(3) (generic N-6). *zariski*: tangent dimension "
             "(unknowns - rank J - dim orbit); *complex*: local dimension of the complex "
             "fibre; *real*: local dimension of the real fibre. 'nonempty' is evidence "
             "from seeded starts (reached/starts, best residual max |F|), not a proof; "
             "degenerate points are listed separately and not counted in the dimensions.", ""]
    lines += [f"- {n}" for n in table.notes]
    if table.notes:
        lines.append("")
    marked = any(r.critical_interval is not None for r in table.rows)
    lines += ["| N | orient. | c | label | nonempty | reached/starts | best residual | "
              "zariski | complex | real | degenerate |"
              + (" critical interval |" if marked else ""),
              "|---|---|---|---|---|---|---|---|---|---|---|" + ("---|" if marked else "")]
    for r in table.rows:
        iv = r.critical_interval
        lines.append(
            f"| {r.n} | {r.orientation} | {r.c:.6g} | {r.label} | "
            f"{'yes' if r.nonempty else 'no point found'} | {r.reached}/{r.starts}"
            f" | {r.best_residual:.1e} | {_cell(r.zariski)} | {_cell(r.complex)} | "
            f"{_cell(r.real)} | {_cell(r.degenerate_strata) or '-'} |"
            + ((f" [{iv[0]:.6g}, {iv[1]:.6g}] |" if iv else " - |") if marked else ""))
    return "\n".join(lines) + "\n"


def _scatter(ax, rows: list[TableRow], kind: str, vmax: int):
    empty = [r for r in rows if not r.nonempty]
    ax.scatter([r.c for r in empty], [r.n for r in empty], c="0.85", s=12, marker="s",
               label="no point found")
    known = [r for r in rows if isinstance(r.cell(kind), int)]
    sc = ax.scatter([r.c for r in known], [r.n for r in known],
                    c=[r.cell(kind) for r in known], cmap="viridis", vmin=0, vmax=vmax, s=22,
                    marker="s")
    odd = [r for r in rows if r.nonempty and not isinstance(r.cell(kind), int)]
    ax.scatter([r.c for r in odd], [r.n for r in odd], c="red", s=18, marker="x",
               label="degenerate / mixed / not computed")
    return sc


def plot_table(table: FibreTable, path: str | Path) -> None:
    """Dimension over (N, c): one panel per (orientation, kind), empty fibres grey, one colour
    bar for all panels (they share the scale 0..max N - 5) and shared axes (each colour bar and
    tick set costs as much to draw as a panel: the plot took 2.3-2.8 s with one bar per panel,
    1.4 s like this)."""
    orients = sorted({r.orientation for r in table.rows})
    nk = len(DIMENSION_KINDS)
    fig, axes = plt.subplots(len(orients), nk, squeeze=False, sharex=True, sharey=True,
                             figsize=(4.2 * nk, 3.2 * len(orients)))
    vmax = max([r.n - 5 for r in table.rows] + [1])
    ns = sorted({r.n for r in table.rows})
    sc = None
    for i, o in enumerate(orients):
        rows = [r for r in table.rows if r.orientation == o]
        for j, kind in enumerate(DIMENSION_KINDS):
            ax = axes[i][j]
            sc = _scatter(ax, rows, kind, vmax)
            ax.set_title(f"{o}: {kind} dimension", fontsize=9)
            if i == len(orients) - 1:
                ax.set_xlabel("c = cos(nu)")
            if j == 0:
                ax.set_ylabel("N")
    axes[0][0].set_xlim(-1.05, 1.05)
    if len(ns) <= 16:
        axes[0][0].set_yticks(ns)
    axes[0][0].legend(fontsize=6, loc="lower left")
    # fixed margins instead of tight_layout: the layout pass drew the figure once more (a third
    # of the plot's time); the panels, labels and the colour bar fit these margins for 1-2 rows
    bottom, top = (0.09, 0.95) if len(orients) > 1 else (0.15, 0.9)
    fig.subplots_adjust(left=0.05, right=0.92, bottom=bottom, top=top, wspace=0.12,
                        hspace=0.3)
    cbar = fig.colorbar(sc, cax=fig.add_axes((0.935, bottom, 0.012, top - bottom)),
                        label="dimension")
    if vmax <= 16:
        cbar.set_ticks(range(vmax + 1))
    save_figure(fig, path, dpi=110)
    plt.close(fig)


# ---------------------------------------------------------------------------- the report
def _key_numbers(numbers: dict, limit: int = 6) -> str:
    parts = []
    for k, v in numbers.items():
        if isinstance(v, float):
            parts.append(f"{k}={v:.3g}")
        elif isinstance(v, (int, str, bool)) and len(str(v)) < 40:
            parts.append(f"{k}={v}")
        if len(parts) >= limit:
            break
    return ", ".join(parts)


def verification_markdown(report: VerificationReport,
                          certified: CertifiedReport | None = None) -> str:
    """The report as Markdown: tolerances, summary, one table per claim (with a "certified"
    column when ``certified`` is given: proved / proved locally / evidenced, and why)."""
    p = report.params
    ns = f"{min(report.ns)}..{max(report.ns)}" if report.ns else "-"
    lines = ["# Verification of the numerical claims of sec:final", "",
             f"kaleidospace {report.version}; N = {ns}; master seed {report.seed}; backend "
             f"{report.backend}; {report.elapsed:.1f} s ({p.get('items_computed', '?')} items "
             f"computed, {p.get('items_from_store', '?')} read from the store).", "",
             "Verdicts: *holds*, *fails*, *holds with qualification* (stated), *not computed* "
             "(reason stated). Every number is in report.json.", "", "## Tolerances", ""]
    lines += [f"- `{k}`: {v:g}" for k, v in TOLERANCES.items()]
    lines += ["", "## Summary", "", "| claim | holds | qualified | fails | not computed |",
              "|---|---|---|---|---|"]
    for claim, cnt in report.summary.items():
        lines.append(f"| {CLAIMS[claim][0]} | {cnt[VerdictCode.HOLDS]} | "
                     f"{cnt[VerdictCode.QUALIFIED]} | {cnt[VerdictCode.FAILS]} | "
                     f"{cnt[VerdictCode.NOT_COMPUTED]} |")
    for claim, (title, statement) in CLAIMS.items():
        vs = [v for v in report.verdicts if v.claim == claim]
        if not vs:
            continue
        cert_head = " certified |" if certified is not None else ""
        lines += ["", f"## {title}", "", f"Claim: {statement}.", "",
                  f"Method: {vs[0].method or '-'}", "",
                  f"| N | orient. | verdict | key numbers | qualification / notes |{cert_head}",
                  "|---|---|---|---|---|" + ("---|" if certified is not None else "")]
        for v in vs:
            notes = "; ".join([v.qualification] * bool(v.qualification) + v.notes)
            row = (f"| {'all' if v.n is None else v.n} | {v.orientation or '-'} | "
                   f"**{v.verdict.value}** | {_key_numbers(v.numbers)} | "
                   f"{notes.replace('|', '/')} |")
            if certified is not None:
                cell = certified.cell(v.claim, v.n, v.orientation)
                row += (" - |" if cell is None else
                        f" **{cell.level}**: {cell.reason.replace('|', '/')} |")
            lines.append(row)
    if certified is not None:
        lines += ["", "## Certification", "", f"{certified.message}; {certified.digits} digits, "
                  f"{certified.seconds:.1f} s. Method: {certified.method}. Global maximality of "
                  "c*_N is never proved (it rests on the seeded starts).",
                  "Every certificate is in certified.json."]
    return "\n".join(lines) + "\n"


def _report_margins(fig) -> None:
    """Fixed margins for the one-panel report figures instead of ``tight_layout`` (whose layout
    pass draws the figure once more: about 40% of the figure's time)."""
    fig.subplots_adjust(left=0.16, right=0.97, bottom=0.14, top=0.91)


def _n_arccos_figure(report: VerificationReport, path: Path) -> bool:
    try:
        v = report.verdict("n_arccos")
    except KeyError:
        return False
    if not v.numbers.get("ns"):
        return False
    fig, ax = plt.subplots(figsize=(5, 3.4))
    ax.plot(v.numbers["ns"], v.numbers["values"], "o-", ms=3)
    if v.numbers.get("limit") is not None:
        ax.axhline(v.numbers["limit"], color="0.5", ls="--", lw=0.8,
                   label=f"extrapolated {v.numbers['limit']:.6f}")
        ax.legend(fontsize=7)
    ax.set_xlabel("N")
    ax.set_ylabel("N arccos(c*_N)")
    ax.set_title("anti-oriented extreme value", fontsize=9)
    _report_margins(fig)
    save_figure(fig, path, dpi=110)
    plt.close(fig)
    return True


def _energy_figure(report: VerificationReport, path: Path) -> bool:
    ev = [v for v in report.verdicts if v.claim == "energies" and v.numbers.get("variation")]
    if not ev:
        return False
    fig, ax = plt.subplots(figsize=(5.5, 3.4))
    for name in sorted({k for v in ev for k in v.numbers["variation"]}):
        pts = [(v.n, v.numbers["variation"][name]) for v in ev if name in v.numbers["variation"]]
        ax.semilogy([p[0] for p in pts], [max(p[1], 1e-17) for p in pts], "o-", ms=3,
                    label=name)
    ax.axhline(TOLERANCES["energy_almost_constant"], color="0.5", ls="--", lw=0.8)
    ax.set_xlabel("N")
    ax.set_ylabel("(max - min) / |mean|")
    ax.set_title("energy variation along the extreme fibres", fontsize=9)
    ax.legend(fontsize=6)
    _report_margins(fig)
    save_figure(fig, path, dpi=110)
    plt.close(fig)
    return True


def verification_figures(report: VerificationReport, out: Path) -> dict[str, Path]:
    """n_arccos.png and energies.png (when there are numbers for them) into ``out``."""
    figs = {"fig_n_arccos": out / "n_arccos.png", "fig_energies": out / "energies.png"}
    made = {"fig_n_arccos": _n_arccos_figure(report, figs["fig_n_arccos"]),
            "fig_energies": _energy_figure(report, figs["fig_energies"])}
    return {k: p for k, p in figs.items() if made[k]}


def write_verification_report(report: VerificationReport, out_dir: str | Path,
                              certified: CertifiedReport | None = None) -> dict[str, str]:
    """report.md, report.json, the figures (and certified.json) into ``out_dir``; returns the
    paths."""
    out = prepare_output_dir(out_dir)
    paths: dict[str, Path] = {"md": out / "report.md", "json": out / "report.json"}
    atomic_write(paths["json"], dumps(report, indent=1))
    if certified is not None:
        paths["certified"] = out / "certified.json"
        atomic_write(paths["certified"], dumps(certified, indent=1, detail=True))
    paths.update(verification_figures(report, out))
    atomic_write(paths["md"], verification_markdown(report, certified) + "\n## Figures\n\n"
                 + "\n".join(f"![{k}]({Path(p).name})" for k, p in paths.items()
                              if k.startswith("fig")) + "\n")
    return {k: str(v) for k, v in paths.items()}
