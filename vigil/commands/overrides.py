"""`--set key=value` command-line overrides, parsed as YAML values."""

from __future__ import annotations

import yaml

from vigil.config import ConfigError


def add_set_argument(parser) -> None:
    parser.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a config value, e.g. --set train.total_steps=5000 (repeatable)",
    )


def parse_overrides(items: list[str]) -> dict:
    overrides = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise ConfigError(f"--set {item!r}: expected KEY=VALUE, e.g. train.total_steps=5000")
        overrides[key.strip()] = yaml.safe_load(value)
    return overrides
