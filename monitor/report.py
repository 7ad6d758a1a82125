"""The run report: one self-contained HTML page per run (images inline), from the monitor's
event log and the frames and mental maps it saw."""

from __future__ import annotations

import base64
import html
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from vigil.io import write_bytes_atomic

STYLE = """body{font-family:sans-serif;margin:2em;max-width:70em}table{border-collapse:collapse}
td,th{border:1px solid #ccc;padding:.2em .5em;vertical-align:top;font-size:90%}
.ok{color:#070}.bad{color:#b00}.fault{background:#fee}img{margin:2px;border:1px solid #999}
code{font-size:90%}"""


def _png(image: np.ndarray, width: int) -> str:
    """An <img> of `image` (RGB or grey), `width` pixels wide, as a data URI."""
    scale = width / image.shape[1]
    small = cv2.resize(image, (width, max(1, int(image.shape[0] * scale))), interpolation=cv2.INTER_AREA)
    if small.ndim == 3:
        small = cv2.cvtColor(small, cv2.COLOR_RGB2BGR)
    ok, data = cv2.imencode(".png", small)
    return f'<img src="data:image/png;base64,{base64.b64encode(data.tobytes()).decode()}">' if ok else ""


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
        elif kind in ("fault", "failure", "skill_error", "give_up"):
            text = {k: v for k, v in e.items() if k not in ("t", "event", "perceived")}
            rows.append(f'<tr class="fault"><td>{kind}</td>'
                        f'<td colspan="2">{html.escape(str(text))}</td></tr>')
        elif kind in ("search", "subgoal_reached", "done"):
            text = {k: v for k, v in e.items() if k not in ("t", "event")}
            rows.append(f"<tr><td>{kind}</td><td colspan='2'>{html.escape(str(text))}</td></tr>")
    return rows


def _snapshots(snapshots: list[dict[str, Any]], limit: int) -> list[str]:
    parts = []
    for snap in snapshots[:limit]:
        if snap["kind"] == "view":
            caption = (f"looking at {', '.join(snap['attend']) or 'ahead'}; "
                       f"saw {', '.join(snap['objects']) or '-'}")
            if snap["forgotten"]:
                caption += f"; no longer there: {', '.join(snap['forgotten'])}"
            parts.append(f"<div>{_png(snap['rgb'], 240)}<br><small>{html.escape(caption)}</small></div>")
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


def write_report(path: Path, record, max_images: int = 60) -> Path:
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
    page = f"""<!doctype html><html><head><meta charset="utf-8"><title>{title}</title>
<style>{STYLE}</style></head><body>
<h1>{html.escape(task.kind.replace('_', ' '))} {html.escape(task.item)}</h1>
<p>Seed {record.seed}; {record.duration_s:.1f} s; the monitor believes the task {outcome}.</p>
<h2>Sub-goals</h2><ol>{goals}</ol>
<h2>Failures and recoveries</h2>
<table><tr><th>action</th><th>phase</th><th>object</th><th>expected</th><th>recovered</th></tr>
{failures or no_failures}</table>
<h2>Execution</h2><table><tr><th>what</th><th>step</th><th>atoms</th></tr>{''.join(_event_rows(record.log.events))}</table>
<h2>What the robot saw</h2>{''.join(_snapshots(record.snapshots, max_images))}
</body></html>"""
    write_bytes_atomic(path, page.encode())
    return path
