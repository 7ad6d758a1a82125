"""The run report: one self-contained HTML page per run (images inline), from the monitor's
event log and the frames and mental maps it saw."""

from __future__ import annotations

import base64
import html
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from vigil.io import write_bytes_atomic

from .events import describe

RGB = tuple[int, int, int]
FAULTS = ("fault", "failure", "skill_error", "give_up")  # rows shaded as faults


@dataclass(frozen=True)
class ReportConfig:
    """How the report draws: frame width, the detections over frames, the top-down map."""

    max_images: int = 60  # views and searches shown
    frame_width: int = 240  # px, each view as shown
    box_colour: RGB = (255, 0, 255)  # detection outline and label
    box_thickness: int = 2
    mask_alpha: float = 0.35  # tint of a detection's mask over the frame
    map_size: int = 360  # px, the top-down map's longer side
    map_margin_m: float = 0.3  # around the path and the extents
    estimated_colour: RGB = (0, 90, 220)
    true_colour: RGB = (220, 60, 0)
    memory_colour: RGB = (150, 150, 150)

STYLE = """body{font-family:sans-serif;margin:2em;max-width:70em}table{border-collapse:collapse}
td,th{border:1px solid #ccc;padding:.2em .5em;vertical-align:top;font-size:90%}
.ok{color:#070}.bad{color:#b00}.fault{background:#fee}img{margin:2px;border:1px solid #999}
code{font-size:90%}"""


def _resized(image: np.ndarray, width: int) -> np.ndarray:
    """`image` scaled to `width` pixels wide."""
    height = max(1, round(image.shape[0] * width / image.shape[1]))
    return cv2.resize(image, (width, height), interpolation=cv2.INTER_AREA)


def _png(image: np.ndarray, width: int) -> str:
    """An <img> of `image` (RGB or grey), `width` pixels wide, as a data URI."""
    small = _resized(image, width) if image.shape[1] != width else image
    if small.ndim == 3:
        small = cv2.cvtColor(small, cv2.COLOR_RGB2BGR)
    ok, data = cv2.imencode(".png", small)
    return f'<img src="data:image/png;base64,{base64.b64encode(data.tobytes()).decode()}">' if ok else ""


def _overlay(rgb: np.ndarray, detections: list[dict[str, Any]], config: ReportConfig) -> np.ndarray:
    """The frame at the report's width with each detection's mask tinted and its box outlined
    and labelled "name class score"."""
    scale = config.frame_width / rgb.shape[1]
    out = _resized(rgb, config.frame_width).astype(np.float32)
    colour = np.array(config.box_colour, np.float32)
    for d in detections:
        mask = np.unpackbits(d["mask"], count=rgb.shape[0] * rgb.shape[1]).reshape(rgb.shape[:2])
        small = cv2.resize(mask, out.shape[1::-1], interpolation=cv2.INTER_NEAREST).astype(bool)
        out[small] = (1 - config.mask_alpha) * out[small] + config.mask_alpha * colour
    out = np.ascontiguousarray(out.round().astype(np.uint8))
    for d in detections:
        x0, y0, x1, y1 = (round(v * scale) for v in d["box"])
        cv2.rectangle(out, (x0, y0), (x1, y1), config.box_colour, config.box_thickness)
        cv2.putText(out, f"{d['name']} {d['label']} {d['score']:.2f}", (x0 + 2, max(y0 - 3, 9)),
                    cv2.FONT_HERSHEY_SIMPLEX, 0.3, config.box_colour, 1, cv2.LINE_AA)
    return out


def _path_map(views: list[dict[str, Any]], config: ReportConfig) -> np.ndarray | None:
    """A top-down RGB map (x right, y up) of the base's estimated and true path over the views,
    with the remembered objects' extents of the last view; None without a view."""
    if not views:
        return None
    estimated = np.array([v["estimated"] for v in views], float)
    true = np.array([v["true"] for v in views if v["true"] is not None], float).reshape(-1, 2)
    memory = views[-1]["memory"]
    corners = np.concatenate([estimated, true, *(np.array(e) for e in memory.values())])
    low, high = corners.min(axis=0) - config.map_margin_m, corners.max(axis=0) + config.map_margin_m
    extent = np.maximum(high - low, (high - low).max() / 2)  # no side under half the other (legend)
    low = (low + high - extent) / 2
    scale = config.map_size / extent.max()
    width, height = (np.ceil(extent * scale).astype(int) + 1).tolist()
    entries = [("estimated path", config.estimated_colour)]
    entries += [("true path", config.true_colour)] if len(true) else []
    entries += [("remembered objects", config.memory_colour)] if memory else []
    image = np.full((height + 12 * len(entries) + 6, width, 3), 255, np.uint8)

    def px(points: np.ndarray) -> np.ndarray:
        p = (np.asarray(points, float).reshape(-1, 2) - low) * scale
        return np.stack([p[:, 0], height - 1 - p[:, 1]], axis=1).round().astype(np.int32)

    for name, (lo, hi) in memory.items():
        (x0, y1), (x1, y0) = px(np.array([lo, hi]))
        cv2.rectangle(image, (x0, y0), (x1, y1), config.memory_colour, 1)
        cv2.putText(image, name, (x0 + 2, y0 + 10), cv2.FONT_HERSHEY_SIMPLEX, 0.3,
                    config.memory_colour, 1, cv2.LINE_AA)
    # the true path wider, under the estimate: where the two agree it edges the estimate
    for points, colour, thickness in ((true, config.true_colour, 6), (estimated, config.estimated_colour, 2)):
        if len(points):
            cv2.polylines(image, [px(points)], False, colour, thickness, cv2.LINE_AA)
            cv2.circle(image, tuple(px(points)[-1].tolist()), thickness + 2, colour, -1)
    for row, (text, colour) in enumerate(entries):
        y = height + 10 + 12 * row
        cv2.line(image, (6, y), (26, y), colour, 2)
        cv2.putText(image, text, (32, y + 4), cv2.FONT_HERSHEY_SIMPLEX, 0.35, (0, 0, 0), 1, cv2.LINE_AA)
    return image


def _atoms(atoms: list) -> str:
    return ", ".join(f"<code>{html.escape('(' + ' '.join(map(str, a)) + ')')}</code>" for a in atoms) or "-"


def _event_rows(events: list[dict[str, Any]]) -> list[str]:
    rows = []
    for e in events:
        kind = e["event"]
        if kind == "plan":
            steps = "<br>".join(html.escape(" ".join(a)) for a in e["actions"])
            rows.append(f"<tr><td>plan</td><td>sub-goal {e['subgoal']}, attempt {e['attempt']}: "
                        f"template <b>{e['template']}</b>, {e['planning_ms']} ms</td><td>{steps}</td></tr>")
        elif kind in ("precondition_check", "postcondition_check"):
            good = not e["missing"] and not e["lingering"]
            verdict = '<span class="ok">verified</span>' if good else '<span class="bad">mismatch</span>'
            detail = _atoms(e["expected"])
            if not good:
                detail += f"<br>missing: {_atoms(e['missing'])}<br>still holding: {_atoms(e['lingering'])}"
            rows.append(f"<tr><td>{kind.split('_')[0]}</td><td>{html.escape(' '.join(e['action']))} "
                        f"{verdict}</td><td>{detail}</td></tr>")
        elif kind in FAULTS + ("search", "subgoal_reached", "done"):
            style = ' class="fault"' if kind in FAULTS else ""
            rows.append(f'<tr{style}><td>{kind}</td><td colspan="2">{html.escape(describe(e))}</td></tr>')
    return rows


def _snapshots(snapshots: list[dict[str, Any]], config: ReportConfig) -> list[str]:
    parts, limit = [], config.max_images
    for snap in snapshots[:limit]:
        if snap["kind"] == "view":
            caption = (f"looking at {', '.join(snap['attend']) or 'ahead'}; "
                       f"saw {', '.join(snap['objects']) or '-'}")
            if snap["forgotten"]:
                caption += f"; no longer there: {', '.join(snap['forgotten'])}"
            frame = _overlay(snap["rgb"], snap["detections"], config)
            parts.append(f"<div>{_png(frame, config.frame_width)}<br>"
                         f"<small>{html.escape(caption)}</small></div>")
        else:
            stack = snap["mental_map"]
            frames = [stack[i] for i in range(max(0, stack.shape[0] - 5), stack.shape[0])]
            strip = "".join(_png(np.ascontiguousarray(f), 84) for f in frames)
            status = "found" if snap["found"] else "not found"
            parts.append(f"<div><b>search for {html.escape(snap['object'])}</b>: {status} in "
                         f"{snap['steps']} steps; last mental maps:<br>{strip}</div>")
    if len(snapshots) > limit:
        parts.append(f"<p>{len(snapshots) - limit} more views not shown.</p>")
    return parts


def write_report(path: Path, record, config: ReportConfig = ReportConfig()) -> Path:
    """Write the HTML report of one run (a `RunRecord`)."""
    task, result = record.task, record.result
    outcome = ('<span class="ok">succeeded</span>' if result.success
               else f'<span class="bad">failed</span>: {html.escape(result.reason)}')
    if record.truth is not None:
        verdict = ('<span class="ok">succeeded</span>' if record.truth.success
                   else '<span class="bad">failed</span>')
        outcome += (f"; by the simulator's ground truth it {verdict} ({html.escape(task.item)} "
                    f"{html.escape(record.truth.where)})")
    goals = "".join(f"<li>{_atoms(sorted(g))}</li>" for g in task.subgoals)
    failures = "".join(
        f"<tr><td>{html.escape(' '.join(f.action))}</td><td>{f.phase}</td><td>{f.item or '-'}</td>"
        f"<td>{_atoms(sorted(f.expected))}</td><td>{'yes' if f.recovered else 'no'}</td></tr>"
        for f in result.failures
    )
    title = f"vigil run: {html.escape(task.kind)} {task.item}"
    no_failures = "<tr><td colspan=5>none</td></tr>"
    drawn = _path_map([snap for snap in record.snapshots if snap["kind"] == "view"], config)
    path_map = ("<p>No view was perceived.</p>" if drawn is None else
                f"{_png(drawn, drawn.shape[1])}<br><small>Seen from above, x to the right, y up; "
                f"a dot where each path ends.</small>")
    page = f"""<!doctype html><html><head><meta charset="utf-8"><title>{title}</title>
<style>{STYLE}</style></head><body>
<h1>{html.escape(task.kind.replace('_', ' '))} {html.escape(task.item)}</h1>
<p>Seed {record.seed}; {record.duration_s:.1f} s; the monitor believes the task {outcome}.</p>
<h2>Sub-goals</h2><ol>{goals}</ol>
<h2>Failures and recoveries</h2>
<table><tr><th>action</th><th>phase</th><th>object</th><th>expected</th><th>recovered</th></tr>
{failures or no_failures}</table>
<h2>Execution</h2><table><tr><th>what</th><th>step</th><th>atoms</th></tr>{''.join(_event_rows(record.log.events))}</table>
<h2>Where the robot went</h2>{path_map}
<h2>What the robot saw</h2>{''.join(_snapshots(record.snapshots, config))}
</body></html>"""
    write_bytes_atomic(path, page.encode())
    return path
