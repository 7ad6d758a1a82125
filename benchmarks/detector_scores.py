"""The learned detector's scores beside the simulated detector's, on the search's own frames
(320x240, random search actions in seeded layouts): per class and distance band, how often each
reports an object in view (4 pixels or more) at a glimpse's score (>= 0.1) and at the decision
threshold (>= 0.5). Two simulated columns: the parametric model without its random misses,
confusions, noise and reporting floor, and the score model calibrated to the learned detector
(`vigil calibrate-detector`, fitted on other layouts), sampled. Run alone:
`vigil bench detector-scores`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from vigil.bench import RESULTS_DIR, write_result
from vigil.io import write_bytes_atomic

BANDS_M = (0.0, 1.5, 3.0, 4.5, np.inf)  # distance bands, metres
GLIMPSE, DECISION = 0.1, 0.5  # the search's reward floor and its success threshold
FIRST_SEED = 4_000_000  # even: the training side of the seeds; no benchmark episode uses them


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", type=Path, default=RESULTS_DIR, help="results folder")
    parser.add_argument("--layouts", type=int, default=150, help="seeded layouts")
    parser.add_argument("--views", type=int, default=10, help="frames per layout, one random action apart")
    parser.add_argument("--calibration", type=Path, default=None,
                        help="score calibration to compare (default: the shipped one)")


Row = tuple[str, float, float, float, float]


def measure(layouts: int, views: int, calibration: Path | None) -> list[Row]:
    """(class, distance m, parametric score, calibrated score, learned score) per object in view;
    0 where not reported."""
    from vigil.envs.detector_sightings import record_sightings
    from vigil.perception.score_calibration import DEFAULT_CALIBRATION, ScoreCalibration

    log = record_sightings(FIRST_SEED, layouts, views, GLIMPSE)
    calibrated = ScoreCalibration.load(calibration or DEFAULT_CALIBRATION)
    rng = np.random.default_rng(0)
    sampled = [calibrated.score(s.label, s.pixels, s.distance, s.truncated, rng.normal(size=2))
               for s in log.sightings]  # fresh latents: the model's rates, not its persistence
    return [(s.label, s.distance, model, score, s.score)
            for s, model, score in zip(log.sightings, log.model_scores, sampled, strict=True)]


def summarise(rows: list[Row]) -> dict:
    """Per class and band: objects in view, and each detector's glimpse and decision rates."""
    table: dict[str, dict[str, dict]] = {}
    for label in sorted({r[0] for r in rows}):
        table[label] = {}
        for low, high in zip(BANDS_M[:-1], BANDS_M[1:], strict=True):
            band = [r for r in rows if r[0] == label and low <= r[1] < high]
            if not band:
                continue
            row = {"objects": len(band)}
            for column, name in ((2, "sim"), (3, "calibrated"), (4, "learned")):
                scores = np.array([r[column] for r in band])
                row |= {f"{name}_glimpse": float((scores >= GLIMPSE).mean()),
                        f"{name}_decision": float((scores >= DECISION).mean()),
                        f"{name}_mean_score": float(scores.mean())}
            table[label][f"{low:g}-{high:g}"] = row
    return table


def markdown(table: dict) -> str:
    names = ("sim", "calibrated", "learned")
    lines = ["| class | distance (m) | objects | " + " | ".join(f"glimpse {n}" for n in names) + " | "
             + " | ".join(f">= 0.5 {n}" for n in names) + " |", "|---|---|---:" + "|---:" * 6 + "|"]
    for label, bands in table.items():
        for band, row in bands.items():
            cells = [f"{100 * row[f'{n}_{kind}']:.0f}%" for kind in ("glimpse", "decision") for n in names]
            lines.append(f"| {label} | {band} | {row['objects']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    table = summarise(measure(args.layouts, args.views, args.calibration))
    text = markdown(table)
    write_result("detector_scores", {"by_class": table, "layouts": args.layouts, "views": args.views,
                                     "first_seed": FIRST_SEED, "bands_m": [b for b in BANDS_M if b < np.inf],
                                     "calibration": str(args.calibration or "shipped")},
                 args.out)
    write_bytes_atomic(args.out / "detector_scores.md", (text + "\n").encode())
    print(text)
    return 0
