"""Visual-search results: the paper's table beside ours, JSON, and PNG charts."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .evaluate import SearcherResult

# Table "Visual Search test results" of the paper (100k steps per policy).
PAPER = {
    "random": {
        "successful": 59,
        "unsuccessful": 1950,
        "episodes": 1562,
        "success_rate": 0.0297,
        "mean_success_steps": 41,
    },
    "trained": {
        "successful": 3919,
        "unsuccessful": 510,
        "episodes": 4429,
        "success_rate": 0.8847,
        "mean_success_steps": 19,
    },
}
ROWS = (
    ("successful", "Successful episodes"),
    ("unsuccessful", "Unsuccessful episodes"),
    ("episodes", "Total episodes"),
    ("success_rate", "Success rate"),
    ("mean_success_steps", "Average steps of successes"),
    ("spl", "SPL"),
)


def _cell(key: str, value) -> str:
    if value is None:
        return "-"
    if key in ("success_rate", "spl"):
        return f"{100 * value:.2f}%" if key == "success_rate" else f"{value:.3f}"
    return f"{value:.1f}" if isinstance(value, float) else str(value)


def table(summaries: dict[str, dict]) -> str:
    """Markdown table: paper's random and trained, then ours per searcher."""
    columns = [("paper random", PAPER["random"]), ("paper trained", PAPER["trained"])]
    columns += [(f"ours {name}", summary) for name, summary in summaries.items()]
    lines = ["| | " + " | ".join(name for name, _ in columns) + " |", "|---|" + "---|" * len(columns)]
    for key, title in ROWS:
        lines.append(f"| {title} | " + " | ".join(_cell(key, col.get(key)) for _, col in columns) + " |")
    return "\n".join(lines)


def target_table(summaries: dict[str, dict]) -> str:
    """Markdown table: success rate per target class (episodes in brackets), per searcher."""
    names = list(summaries)
    targets = sorted({t for summary in summaries.values() for t in summary["by_target"]})
    lines = ["| target | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
    for target in targets:
        cells = []
        for name in names:
            row = summaries[name]["by_target"].get(target)
            cells.append(f"{100 * row['success_rate']:.1f}% [{row['episodes']}]" if row else "-")
        lines.append(f"| {target} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def training_hours(history: list[dict]) -> float:
    """Wall time of a training run from its history: each batch's steps over its rate."""
    hours, previous = 0.0, 0
    for record in history:
        if record.get("steps_per_s"):
            hours += (record["step"] - previous) / record["steps_per_s"] / 3600.0
        previous = record["step"]
    return hours


def plot_success_curves(results: dict[str, SearcherResult], path: Path) -> Path:
    """Fraction of episodes solved within k steps, per searcher."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(6, 4))
    for name, result in results.items():
        steps = np.array([e.steps for e in result.episodes if e.success])
        ks = np.arange(1, 51)
        axes.plot(ks, [(steps <= k).sum() / max(1, len(result.episodes)) for k in ks], label=name)
    axes.set_xlabel("steps")
    axes.set_ylabel("episodes solved within k steps")
    axes.set_ylim(0, 1)
    axes.grid(alpha=0.3)
    axes.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path


def plot_learning_curve(history: list[dict], path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    points = [(h["step"], h["episode_success"]) for h in history if "episode_success" in h]
    figure, axes = plt.subplots(figsize=(6, 4))
    if points:
        steps, success = zip(*points, strict=True)
        axes.plot(steps, success, label="training episodes with the target found (epsilon-greedy)")
    axes.set_xlabel("environment steps")
    axes.set_ylabel("success (last 100 episodes)")
    axes.set_ylim(0, 1)
    axes.grid(alpha=0.3)
    axes.legend(loc="lower right")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path
