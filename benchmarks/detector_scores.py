"""The learned detector's scores beside the simulated detector's, on the search's own frames
(320x240, random search actions in seeded layouts): per class and distance band, how often each
reports an object in view (4 pixels or more) at a glimpse's score (>= 0.1) and at the decision
threshold (>= 0.5). The simulated detector is scored without its random misses, confusions,
noise and reporting floor, so its columns are its score model; a learned detection counts for an
object when its class is the object's and its box overlaps the object's visible box at IoU >= 0.3
(a learned box may reach over the hidden part). This is the measurement to calibrate that model
to the learned detector with. Run alone: `vigil bench detector-scores`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from tqdm import tqdm

from vigil.bench import RESULTS_DIR, write_result
from vigil.io import write_bytes_atomic

BANDS_M = (0.0, 1.5, 3.0, 4.5, np.inf)  # distance bands, metres
GLIMPSE, DECISION = 0.1, 0.5  # the search's reward floor and its success threshold
FIRST_SEED = 4_000_000  # even: the training side of the seeds; no benchmark episode uses them


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", type=Path, default=RESULTS_DIR, help="results folder")
    parser.add_argument("--layouts", type=int, default=150, help="seeded layouts")
    parser.add_argument("--views", type=int, default=10, help="frames per layout, one random action apart")


def matched_score(seen, detections) -> float:
    """The best score of a detection of `seen`'s class whose box overlaps its box at IoU >= 0.3."""
    from vigil.perception.temporal import box_iou

    return max((d.score for d in detections if d.label == seen.label and box_iou(d.box, seen.box) >= 0.3),
               default=0.0)


def measure(layouts: int, views: int) -> list[tuple[str, float, float, float]]:
    """(class, distance m, simulated score, learned score) per object in view; 0 where not reported."""
    from vigil.config import replace
    from vigil.envs.actions import SearchAction
    from vigil.envs.config import SearchEnvConfig
    from vigil.envs.factory import make_search_env
    from vigil.perception.sim_detector import SimDetector, mask_distance

    config = replace(SearchEnvConfig(), {"detector.backend": "learned", "detector.score_threshold": GLIMPSE})
    env = make_search_env(config, seed=0)
    quiet = {"miss_rate": 0.0, "confusion_rate": 0.0, "score_noise": 0.0, "false_positives_per_frame": 0.0,
             "min_score": 0.0}
    model = SimDetector(replace(config.detector.sim, quiet))
    rng = np.random.default_rng(0)
    rows = []
    try:
        for k in tqdm(range(layouts), desc="detector-scores", unit="layout"):
            env.reset(env.reset_input(FIRST_SEED + 2 * k))
            for _ in range(views):
                env.apply(SearchAction(int(rng.integers(len(SearchAction)))))
                frame = env.robot.camera.read()
                learned = env.detector.detect(frame)
                for seen in model.detect(frame):
                    rows.append((seen.label, mask_distance(frame, seen.mask), seen.score,
                                 matched_score(seen, learned)))
    finally:
        env.robot.close()
    return rows


def summarise(rows: list[tuple[str, float, float, float]]) -> dict:
    """Per class and band: objects in view, and each detector's glimpse and decision rates."""
    table: dict[str, dict[str, dict]] = {}
    for label in sorted({r[0] for r in rows}):
        table[label] = {}
        for low, high in zip(BANDS_M[:-1], BANDS_M[1:], strict=True):
            band = [r for r in rows if r[0] == label and low <= r[1] < high]
            if not band:
                continue
            sim, learned = np.array([r[2] for r in band]), np.array([r[3] for r in band])
            table[label][f"{low:g}-{high:g}"] = {
                "objects": len(band),
                "sim_glimpse": float((sim >= GLIMPSE).mean()),
                "learned_glimpse": float((learned >= GLIMPSE).mean()),
                "sim_decision": float((sim >= DECISION).mean()),
                "learned_decision": float((learned >= DECISION).mean()),
                "sim_mean_score": float(sim.mean()), "learned_mean_score": float(learned.mean()),
            }
    return table


def markdown(table: dict) -> str:
    lines = ["| class | distance (m) | objects | glimpse sim | glimpse learned | >= 0.5 sim | "
             ">= 0.5 learned |", "|---|---|---:|---:|---:|---:|---:|"]
    for label, bands in table.items():
        for band, row in bands.items():
            lines.append(f"| {label} | {band} | {row['objects']} | {100 * row['sim_glimpse']:.0f}% | "
                         f"{100 * row['learned_glimpse']:.0f}% | {100 * row['sim_decision']:.0f}% | "
                         f"{100 * row['learned_decision']:.0f}% |")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    table = summarise(measure(args.layouts, args.views))
    text = markdown(table)
    write_result("detector_scores", {"by_class": table, "layouts": args.layouts, "views": args.views,
                                     "first_seed": FIRST_SEED, "bands_m": [b for b in BANDS_M if b < np.inf]},
                 args.out)
    write_bytes_atomic(args.out / "detector_scores.md", (text + "\n").encode())
    print(text)
    return 0
