"""docs/results.md and docs/results/*.png from a finished :class:`Reproduction`."""

from __future__ import annotations

import math
import os
import platform
import time
from collections.abc import Sequence
from pathlib import Path

from fodiff_experiments.claims import decreasing, rank
from fodiff_experiments.experiments import (
    ALL,
    BETA,
    CHOICES,
    GAMMA,
    GAMMA_STRONG,
    HIR,
    TABLES,
    Experiment,
)
from fodiff_experiments.figures import amount_figure, save
from fodiff_experiments.paper import (
    BEST_BETA,
    BEST_GAMMA,
    CHOSEN_HIR,
    STABLE_FROM,
)
from fodiff_experiments.paper import TABLES as PAPER_TABLES
from fodiff_experiments.paper_figures import comparison_figure, convergence_figure, cvt_figure
from fodiff_experiments.reproduce import CAPACITY, GAINS, ORDERS, POPULATION, Reproduction, Tuned
from fodiff_experiments.runner import PointDocument

FIGURES = "results"
NUMBERED = {  # figure number -> (experiment, title)
    2: ("beta-static", "Fig. 2: amount for beta 0.1-1.0, static source"),
    4: ("hir-static", "Fig. 4: amount for h_ir 0-35, static source"),
    5: ("gamma-static", "Fig. 5: amount for gamma 0.1-1.0, static source"),
    7: ("beta-moving", "Fig. 7: amount for beta 0.1-1.0, moving source"),
    8: ("hir-moving", "Fig. 8: amount for h_ir 0-30, moving source"),
    9: ("gamma-moving", "Fig. 9: amount for gamma 0.1-1.0, moving source"),
}


def _f(value: float | None, digits: int = 2) -> str:
    return "-" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"


def _sample(document: PointDocument, t: float, metric: str) -> float:
    for sample in document["samples"]:
        if abs(sample["t"] - t) < 1e-9:
            return float(sample[metric])  # type: ignore[literal-required]
    raise KeyError(f"no sample at t = {t}")


def _number(value: object) -> float:
    if not isinstance(value, (int, float)):
        raise TypeError(f"{value!r} is not a number")
    return float(value)


def _measure(items: Sequence[tuple[object, PointDocument]], name: str) -> dict[float, float]:
    return {
        _number(value): _number(doc["summary"][name])  # type: ignore[literal-required]
        for value, doc in items
    }


def _experiment(name: str) -> Experiment:
    return next(experiment for experiment in ALL if experiment.name == name)


def _figures(reproduction: Reproduction, folder: Path) -> dict[int, str]:
    """Write Figs. 1-10 and the free-choice figures; return figure number -> file name."""
    names: dict[int, str] = {}
    for number, (name, title) in NUMBERED.items():
        key = _experiment(name).key
        curves = [(f"{key} = {value}", doc) for value, doc in reproduction.sweeps[name]]
        names[number] = save(amount_figure(curves, title=title),
                             folder / f"fig{number:02d}.png").name
    for number, name in ((6, "static"), (10, "moving")):
        on, off = (doc for _, doc in reproduction.sweeps[f"table-{name}"])
        figure = comparison_figure(on, off, PAPER_TABLES[name],
                                   f"Fig. {number}: {name} source, FO-PI against no control")
        names[number] = save(figure, folder / f"fig{number:02d}.png").name
    start, generators, polygons = reproduction.cvt
    run = reproduction.paths
    names[1] = save(cvt_figure(start, generators, polygons, run.positions, run.final_cells),
                    folder / "fig01.png").name
    names[3] = save(convergence_figure(run.t, run.positions, run.centroids),
                    folder / "fig03.png").name
    for choice in CHOICES:
        items = reproduction.sweeps[choice.name]
        curves = [(f"{choice.key} = {value}", doc) for value, doc in items]
        save(amount_figure(curves, title=choice.title), folder / f"{choice.name}.png")
    return names


def _tables(reproduction: Reproduction) -> list[str]:
    lines = []
    for number, experiment in zip((1, 2), TABLES, strict=True):
        on, off = (doc for _, doc in reproduction.sweeps[experiment.name])
        lines += [
            f"### Table {number}: {experiment.scenario} source",
            "",
            f"Made by `{experiment.command()}` (each cell: fodiff / paper).",
            "",
            "| t (s) | FO-PI amount | FO-PI norm | no control amount | no control norm |",
            "|---|---|---|---|---|",
        ]
        for row in PAPER_TABLES[experiment.scenario]:
            cells = [
                (_sample(on, row.t, "amount"), row.amount),
                (_sample(on, row.t, "l2_norm_nodal"), row.norm),
                (_sample(off, row.t, "amount"), row.amount_uncontrolled),
                (_sample(off, row.t, "l2_norm_nodal"), row.norm_uncontrolled),
            ]
            lines.append(f"| {row.t:.0f} | " + " | ".join(
                f"{_f(ours)} / {paper:.2f}" for ours, paper in cells) + " |")
        lines.append("")
    return lines


def _ranking_line(items: Sequence[tuple[object, PointDocument]], measure: str) -> str:
    ranking = rank(_measure(items, measure))
    values = ", ".join(f"{v:g}: {_f(m, 3)}" for v, m in zip(ranking.values, ranking.measures,
                                                            strict=True))
    return f"best {ranking.best:g} ({values})"


def _order_claim(reproduction: Reproduction, experiments: Sequence[Experiment],
                 claimed: dict[str, float], figures: str, symbol: str) -> list[str]:
    """The best order over the paper's range (beta 0.4-0.9, gamma 0.4-1.0)."""
    top = 0.9 if symbol == "beta" else 1.0
    lines = [f"### The best {symbol} (Figs. {figures})", ""]
    for experiment in experiments:
        items = reproduction.sweeps[experiment.name]
        paper_range = [
            (v, d) for v, d in items if STABLE_FROM - 1e-9 <= _number(v) <= top + 1e-9
        ]
        integrals = _measure(paper_range, "amount_integral")
        best = rank(integrals).best
        best3 = rank(_measure(paper_range, "amount_3s")).best
        spread = 100 * (max(integrals.values()) - min(integrals.values())) / min(
            integrals.values())
        holds = math.isclose(best, claimed[experiment.scenario])
        lines += [
            f"- **{experiment.scenario}**: the paper says {claimed[experiment.scenario]:g}. "
            f"Over the paper's range, the integral of the amount from t_on to T is lowest at "
            f"{symbol} = {best:g}, the amount at 3 s at {best3:g}: "
            f"**{'holds' if holds else 'does not hold'}**; the integral varies by "
            f"{spread:.1f}% over that range.",
            f"  - integral, every value: {_ranking_line(items, 'amount_integral')}",
            f"  - amount at 3 s: {_ranking_line(items, 'amount_3s')}",
            f"  - command: `{experiment.command()}`",
        ]
    return [*lines, ""]


def _strong_gamma(reproduction: Reproduction) -> list[str]:
    lines = [
        "### Does the best gamma depend on the free choices?",
        "",
        "The size of the spray law's input is a free choice (the paper does not say in which "
        "unit phibar enters eq. 26). With the spray gains three times the paper's, our "
        "Table 1 comes near the paper's (see the design notes); the same gamma sweep then:",
        "",
    ]
    for experiment in GAMMA_STRONG:
        items = reproduction.sweeps[experiment.name]
        lines += [
            f"- **{experiment.scenario}**, {', '.join(experiment.fixed)}: integral "
            f"{_ranking_line(items, 'amount_integral')}; amount at 3 s "
            f"{_ranking_line(items, 'amount_3s')}. Command: `{experiment.command()}`",
        ]
    return [*lines, ""]


def _below_claim(reproduction: Reproduction) -> list[str]:
    lines = ["### Worse, or divergent, below 0.4 (Remarks 5, 6)", ""]
    for experiment in (*BETA, *GAMMA):
        items = reproduction.sweeps[experiment.name]
        measures = _measure(items, "amount_integral")
        low = {v: m for v, m in measures.items() if v < STABLE_FROM - 1e-9}
        rest = min(m for v, m in measures.items() if v >= STABLE_FROM - 1e-9)
        peaks = {_number(v): max(s["amount"] for s in d["samples"]) for v, d in items}
        finite = all(math.isfinite(p) for p in peaks.values())
        worse = all(m > rest for m in low.values())
        lines.append(
            f"- {experiment.scenario}, {experiment.key} below 0.4: integrals "
            + ", ".join(f"{v:g}: {m:.3f}" for v, m in sorted(low.items()))
            + f" against the best at or above 0.4, {rest:.3f}: "
            + f"**{'worse' if worse else 'not worse'}**; every run stays "
            + f"{'bounded' if finite else 'NOT bounded'} (largest amount "
            + f"{max(peaks.values()):.2f}), so nothing diverges in fodiff."
        )
    return [*lines, ""]


def _hir_claim(reproduction: Reproduction) -> list[str]:
    lines = ["### A larger h_ir is better (Figs. 4, 8)", ""]
    for experiment in HIR:
        items = reproduction.sweeps[experiment.name]
        measures = _measure(items, "amount_integral")
        ordered = [measures[v] for v in sorted(measures)]
        high = [m for v, m in measures.items() if v >= CHOSEN_HIR[experiment.scenario]]
        lines += [
            f"- **{experiment.scenario}**: integral by h_ir "
            + ", ".join(f"{v:g}: {measures[v]:.3f}" for v in sorted(measures))
            + f"; decreasing: **{'holds' if decreasing(ordered) else 'does not hold'}**. "
            f"From the paper's choice h_ir = {CHOSEN_HIR[experiment.scenario]:g} up, the "
            f"integral changes by {100 * (max(high) - min(high)) / max(high):.1f}% "
            f"(the paper: \"not distinct\"). Command: `{experiment.command()}`",
        ]
    return [*lines, ""]


def _choices(reproduction: Reproduction) -> list[str]:
    lines = [
        "## What the paper leaves free, swept",
        "",
        "Each row is one run of the preset with one free choice changed (default in bold); "
        "the amount at 2 and 3 s, the integral from t_on to T, neutraliser applied and "
        "wasted by clipping. Figures `results/<sweep>.png`.",
        "",
        "| sweep | value | amount 2 s | amount 3 s | integral | sprayed | wasted |",
        "|---|---|---|---|---|---|---|",
    ]
    for experiment in CHOICES:
        default = preset_value(experiment)
        for value, doc in reproduction.sweeps[experiment.name]:
            s = doc["summary"]
            shown = f"**{value}**" if value == default else f"{value}"
            lines.append(
                f"| {experiment.name} | {shown} | {_f(s['amount_2s'])} | {_f(s['amount_3s'])} "
                f"| {_f(s['amount_integral'], 3)} | {_f(s['sprayed'])} | {_f(s['wasted'])} |"
            )
    lines += ["", "Commands: " + "; ".join(f"`{e.command()}`" for e in CHOICES), ""]
    return lines


def preset_value(experiment: Experiment) -> object:
    """The preset's own value of the swept parameter."""
    from fodiff_core.scenario import preset  # noqa: PLC0415

    return preset(experiment.scenario).to_parameters()[experiment.key]


def _tuning(reproduction: Reproduction) -> list[str]:
    knobs = [*GAINS, *ORDERS]
    lines = [
        "## Fractional against integer order, tuned the same way",
        "",
        f"Objective: the integral of the amount from t_on = 1 s to T = 6 s (lower is better), "
        f"every robot carrying `spray.capacity = {CAPACITY}` of neutraliser, no speed or "
        f"acceleration limit (the presets'), both controllers alike. "
        f"`scipy.optimize.differential_evolution`, seed {reproduction.seed}, Latin hypercube "
        f"start with the paper's controller as one member, population {POPULATION}, "
        f"generations after the first: {reproduction.budget // POPULATION - 1} "
        f"(`--budget {reproduction.budget}` evaluations), no polishing; each generation is "
        f"evaluated on the Dask cluster (`workers=ClientMap(client)`). Bounds: "
        + ", ".join(f"{k.key} in [{k.low:g}, {k.high:g}]" for k in knobs)
        + "; the integer-order controller has beta = gamma = 1.",
        "",
        "| scenario | orders | hp | hi | hpr | hir | beta | gamma | objective | start "
        "(paper's gains) | evaluations | wall s |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for item in reproduction.tuned:
        p, r = item.result.parameters, item.result
        lines.append(
            f"| {item.scenario} | {item.orders} | "
            + " | ".join(_f(_number(p[k.key]), 3) for k in knobs)
            + f" | {r.objective:.4f} | {r.start_objective:.4f} | {r.evaluations} "
            f"| {r.wall_seconds:.0f} |"
        )
    lines += ["", *_robustness(reproduction.tuned), ""]
    return lines


def _robustness(tuned: Sequence[Tuned]) -> list[str]:
    lines = [
        "### Robustness: the tuned controllers on perturbed models",
        "",
        "Objective of each tuned controller with one model parameter changed, and its ratio "
        "to the controller's own nominal objective. The source rows move the static point, "
        "or the centre of the moving source's circle (eq. 29).",
    ]
    for name in ("static", "moving"):
        pair = [item for item in tuned if item.scenario == name]
        lines += [
            "",
            f"| {name}: perturbation | "
            + " | ".join(f"{item.orders} | ratio" for item in pair) + " |",
            "|---|" + "---|---|" * len(pair),
        ]
        for row, (perturbation, _) in enumerate(pair[0].robustness):
            cells = []
            for item in pair:
                value = item.robustness[row][1]
                cells.append(f"{value:.4f} | {value / item.result.objective:.3f}")
            lines.append(f"| {perturbation.label} | " + " | ".join(cells) + " |")
        worst = [max(v for _, v in item.robustness) for item in pair]
        lines.append(
            "| **worst** | " + " | ".join(
                f"**{w:.4f}** | **{w / item.result.objective:.3f}**"
                for w, item in zip(worst, pair, strict=True)) + " |"
        )
    return lines


def _verdict(reproduction: Reproduction) -> list[str]:
    lines = ["### Who wins", ""]
    for name in ("static", "moving"):
        pair = {t.orders: t for t in reproduction.tuned if t.scenario == name}
        io, fo = pair["integer"], pair["fractional"]
        gain = 100 * (io.result.objective - fo.result.objective) / io.result.objective
        wins = sum(
            f < i for (_, f), (_, i) in zip(fo.robustness, io.robustness, strict=True)
        )
        lines.append(
            f"- **{name}**: fractional {fo.result.objective:.4f} against integer "
            f"{io.result.objective:.4f}: the fractional optimum is "
            f"{abs(gain):.1f}% {'lower (better)' if gain > 0 else 'higher (worse)'}; on the "
            f"perturbed models it is better in {wins} of {len(fo.robustness)}; worst case "
            f"relative to nominal {max(v for _, v in fo.robustness) / fo.result.objective:.2f} "
            f"(fractional) and {max(v for _, v in io.robustness) / io.result.objective:.2f} "
            "(integer)."
        )
    lines += ["", *_why(reproduction)]
    return [*lines, ""]


def _why(reproduction: Reproduction) -> list[str]:
    """The mechanism behind the tuned orders, with the numbers that support it."""
    fractional = [t for t in reproduction.tuned if t.orders == "fractional"]
    integer = [t for t in reproduction.tuned if t.orders == "integer"]
    orders = {t.scenario: _number(t.result.parameters["spray.gamma"]) for t in fractional}
    early = ", ".join(
        f"{name} gamma = {g:.2f}: {0.5**g / math.gamma(1 + g):.2f}" for name, g in orders.items()
    )
    bounds = {knob.key: knob.high for knob in GAINS}
    top = ", ".join(
        f"{t.scenario} hpr {_number(t.result.parameters['spray.hpr']) / bounds['spray.hpr']:.0%}"
        f" and hir {_number(t.result.parameters['spray.hir']) / bounds['spray.hir']:.0%}"
        for t in integer
    )
    unlimited = ", ".join(
        f"{e.scenario} {rank(_measure(reproduction.sweeps[e.name], 'amount_integral')).best:g}"
        for e in GAMMA
    )
    gaps = [
        100 * abs(i.result.objective - f.result.objective) / i.result.objective
        for i, f in zip(integer, fractional, strict=True)
    ]
    wins = sum(f.result.objective < i.result.objective
               for i, f in zip(integer, fractional, strict=True))
    verdict = {
        len(fractional): "the fractional orders help a little under a budget",
        0: "the fractional orders do not help under a budget",
    }.get(wins, "neither order wins in both scenarios")
    return [
        "Why, as far as these numbers tell. Under a fixed neutraliser budget the question is "
        "when to spend it. The Riemann-Liouville integral of order gamma of a constant input "
        "c grows as c tau^gamma / Gamma(1 + gamma) after the control starts: for tau < 1 s "
        "a lower order gives the larger integral, so the robots spray hard right after t_on, "
        "when the pollutant is largest. Half a second after t_on the integral of a unit "
        f"input is 0.50 for gamma = 1 against {early} for the tuned fractional orders. The "
        "integer-order controller has only its gains for that (its tuned spray gains are at "
        f"{top} of their upper bounds). The difference between the two optima, "
        f"{', '.join(f'{g:.1f}%' for g in gaps)}, is of the size a longer search could "
        f"change (each tuning saw {reproduction.tuned[0].result.evaluations} evaluations), "
        f"so it says {verdict}, not by how much at the true optima. Without a budget (the "
        "sweeps of Figs. 5, 9, capacity unlimited) "
        f"the best gamma of the paper's gains is {unlimited}: there the order matters less "
        "than the gains and the free choices.",
    ]


def write_results(reproduction: Reproduction, docs: Path, *, argv: Sequence[str]) -> Path:
    """Write ``docs/results.md`` and ``docs/results/*.png``; return the Markdown file."""
    folder = docs / FIGURES
    names = _figures(reproduction, folder)
    command = " ".join(["python scripts/reproduce_paper.py", *argv])
    seconds = reproduction.stage_seconds
    figures = [f"- Fig. {n}: [{FIGURES}/{names[n]}]({FIGURES}/{names[n]})" for n in sorted(names)]
    text = [
        "# fodiff against the paper: tables, figures, claims, and FO against IO",
        "",
        f"Generated by `{command}` on {time.strftime('%Y-%m-%d %H:%M')} "
        f"({platform.python_implementation()} {platform.python_version()}, "
        f"{os.cpu_count()} CPUs, {reproduction.workers}); "
        f"{seconds['total']:.0f} s in all (sweeps {seconds['sweeps']:.0f} s, tuning "
        f"{seconds['tuning']:.0f} s, robustness {seconds['robustness']:.0f} s). Every number "
        "below comes from that command; each sweep names the `scripts/sweep.py` command "
        "that makes the same points alone. Do not edit by hand: run the command again.",
        "",
        "## Tables 1 and 2",
        "",
        *_tables(reproduction),
        "## Figures",
        "",
        "Figs. 2, 4, 5, 7, 8, 9 are the sweeps below; Fig. 1(a) is Lloyd's CVT of 20 "
        "uniformly random points (seed 20) for the density e^(-8(x-0.3)^2-8(y-0.3)^2) on "
        "the 29x29 sensors, Fig. 1(b) and Fig. 3 the static run's robots and centroids; "
        "Figs. 6 and 10 our runs with the paper's table values as markers.",
        "",
        *figures,
        "",
        "## The paper's claims, one by one",
        "",
        *_order_claim(reproduction, BETA, BEST_BETA, "2, 7", "beta"),
        *_hir_claim(reproduction),
        *_order_claim(reproduction, GAMMA, BEST_GAMMA, "5, 9", "gamma"),
        *_strong_gamma(reproduction),
        *_below_claim(reproduction),
        *_choices(reproduction),
        *_tuning(reproduction),
        *_verdict(reproduction),
    ]
    path = docs / "results.md"
    # Every section ends in a blank line; the file ends in a single newline.
    path.write_text("\n".join(text).rstrip("\n") + "\n", encoding="utf-8")
    return path
