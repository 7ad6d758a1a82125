"""Items dropped on the floor, as a slip from the hand leaves them, seen from 0.5 to 3 m: per
class and distance, the share of views in which the learned detector reports the item by its
class at the search's decision threshold (>= 0.5) and at a glimpse (>= 0.1), for the shipped
weights and a candidate's side by side on the same views, and how steeply below the camera's
horizon the item lies (the nearest views look down on it). Run alone:
`vigil bench floor-items --weights CANDIDATE.pt`.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np
from tqdm import tqdm

from vigil.bench import PROJECT_ROOT, RESULTS_DIR, write_result
from vigil.io import write_bytes_atomic

DISTANCES_M = (0.5, 0.65, 0.8, 1.2, 1.6, 2.2, 3.0)  # base to item, each within 0.05 m
GLIMPSE, DECISION = 0.1, 0.5  # the search's reward floor and its success threshold
FIRST_SEED = 60_000  # layouts no training, tuning or benchmark uses
MIN_PIXELS = 30  # an item with fewer pixels in view is not counted


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", type=Path, default=RESULTS_DIR, help="results folder")
    parser.add_argument("--layouts", type=int, default=30,
                        help="seeded layouts, every movable dropped in each")
    parser.add_argument("--weights", type=Path, default=None,
                        help="candidate detector weights, measured beside the shipped ones")


def measure(weights: dict[str, Path], layouts: int, progress: bool = True) -> list[dict]:
    """One row per view: class, distance, the item's pixels, its angle below the camera's horizon
    and each detector's best score for the item's class."""
    from vigil.hal import load_robot_config, make_robot
    from vigil.perception.detector_config import make_detector
    from vigil.perception.localisation import below_horizon_deg
    from vigil.perception.pipeline import load_perception_config
    from vigil.perception.sim_detector import object_masks
    from vigil.perception.sim_views import ViewConfig, place_floor_view, target_point

    operating = load_perception_config("perception/learned").detector
    detectors = {name: make_detector(dataclasses.replace(operating, weights=str(path)))
                 for name, path in weights.items()}
    robot = make_robot(load_robot_config("backend/sim", {"sim.seed": FIRST_SEED})).connect()
    rows = []
    try:
        for seed in tqdm(range(FIRST_SEED, FIRST_SEED + layouts), desc="layouts", disable=not progress):
            rng = np.random.default_rng(seed)
            for placement in robot.world.reset(seed).movables:
                for distance in DISTANCES_M:
                    view = ViewConfig(floor_distance=(distance - 0.05, distance + 0.05))
                    if not place_floor_view(robot.world, placement.name, rng, view):
                        continue
                    frame = robot.camera.read()
                    masks = object_masks(frame)
                    pixels = int(masks[placement.name][1].sum()) if placement.name in masks else 0
                    if pixels < MIN_PIXELS:
                        continue
                    scores = {name: _best_score(detector, frame, placement.label)
                              for name, detector in detectors.items()}
                    below = below_horizon_deg(frame, target_point(robot.world, placement.name))
                    rows.append({"class": placement.label, "distance_m": distance, "pixels": pixels,
                                 "depression_deg": below, **scores})
    finally:
        robot.close()
    return rows


def _best_score(detector, frame, label: str) -> float:
    """The highest score the detector gives a box of `label` in `frame` (0 when none)."""
    return max((d.score for d in detector.detect(frame) if d.label == label), default=0.0)


def summarise(rows: list[dict], names: list[str]) -> dict:
    """Per class and distance, and over all: views, and each detector's decision and glimpse rates."""
    def rates(group: list[dict]) -> dict:
        out: dict = {"views": len(group),
                     "depression_deg": float(np.median([r["depression_deg"] for r in group]))}
        for name in names:
            scores = np.array([r[name] for r in group])
            out[name] = {"decision": float(np.mean(scores >= DECISION)),
                         "glimpse": float(np.mean(scores >= GLIMPSE))}
        return out

    by_class = {label: {str(d): rates(group) for d in DISTANCES_M
                        if (group := [r for r in rows if r["class"] == label and r["distance_m"] == d])}
                for label in sorted({r["class"] for r in rows})}
    by_distance = {str(d): rates(group) for d in DISTANCES_M
                   if (group := [r for r in rows if r["distance_m"] == d])}
    return {"by_class": by_class, "by_distance": by_distance, "all": rates(rows)}


def markdown(result: dict) -> str:
    names = result["detectors"]
    head = " | ".join(f"{n} >= {DECISION} | {n} >= {GLIMPSE}" for n in names)
    lines = ["# Items dropped on the floor: reported by the learned detector", "",
             f"| class | distance (m) | below the horizon (deg) | views | {head} |",
             "|---|---:|---:|---:|" + "---:|" * 2 * len(names)]
    for label, bands in [*result["by_class"].items(), ("all", result["by_distance"])]:
        for distance, row in bands.items():
            cells = " | ".join(f"{100 * row[n]['decision']:.0f}% | {100 * row[n]['glimpse']:.0f}%"
                               for n in names)
            lines.append(f"| {label} | {distance} | {row['depression_deg']:.0f} | {row['views']} | {cells} |")
    return "\n".join(lines) + "\n"


def chart(result: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axis = plt.subplots(figsize=(6, 3.5))
    for name in result["detectors"]:
        axis.plot([float(d) for d in result["by_distance"]],
                  [100 * row[name]["decision"] for row in result["by_distance"].values()],
                  marker="o", label=name)
    axis.set(xlabel="distance from the base (m)", ylabel=f"reported at >= {DECISION} (%)", ylim=(0, 100),
             title="Items dropped on the floor")
    axis.legend()
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)


def _shown(path: Path) -> str:
    """`path` as the project names it: relative to the project's root where it lies inside."""
    resolved = path.resolve()
    return str(resolved.relative_to(PROJECT_ROOT)) if resolved.is_relative_to(PROJECT_ROOT) else path.name


def run(args: argparse.Namespace) -> int:
    from vigil.perception.learned_detector import DEFAULT_WEIGHTS

    weights = {"shipped": Path(DEFAULT_WEIGHTS)}
    if args.weights is not None:
        if not args.weights.is_file():
            raise SystemExit(f"--weights: {args.weights} is not a file; give the weights "
                             "`vigil train-detector` exported")
        weights["candidate"] = args.weights
    rows = measure(weights, args.layouts)
    result = {"detectors": list(weights), "weights": {k: _shown(v) for k, v in weights.items()},
              "layouts": args.layouts, "first_seed": FIRST_SEED, "decision": DECISION, "glimpse": GLIMPSE,
              **summarise(rows, list(weights))}
    path = write_result("floor_items", result, args.out)
    write_bytes_atomic(path.with_suffix(".md"), markdown(result).encode())
    chart(result, path.with_suffix(".png"))
    print(markdown(result))
    return 0
