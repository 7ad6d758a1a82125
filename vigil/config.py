"""Typed configuration: YAML files become frozen dataclasses, and errors name the field."""

from __future__ import annotations

import dataclasses
import re
import types
import typing
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any, Literal, TypeVar, get_args, get_origin, get_type_hints

import yaml

T = TypeVar("T")


class ConfigError(ValueError):
    """A configuration value is missing, unknown or invalid; the message names the field."""


def load_yaml(path: str | Path) -> dict[str, Any]:
    """Read a YAML mapping from `path`, with a clear error when it is missing or malformed."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"config file not found: {path}")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{path}, line {mark.line + 1}, column {mark.column + 1}" if mark else str(path)
        problem = getattr(exc, "problem", None) or str(exc)
        context = getattr(exc, "context", None)
        context = f" ({context})" if context else ""
        raise ConfigError(f"{where}: not valid YAML: {problem}{context}") from None
    if data is None:
        raise ConfigError(f"{path}: the file is empty; write the settings to change "
                          "(or '{}' for the defaults)")
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping at the top level, got {type(data).__name__}")
    return data


def load_config(cls: type[T], path: Path, where: str = "") -> T:
    """Dataclass `cls` from the YAML file `path`; an invalid value's error names the file and
    the line of its key."""
    data = load_yaml(path)
    try:
        return from_dict(cls, data, where)
    except ConfigError as exc:
        line = _line_of(path, str(exc), where)
        raise ConfigError(f"{path}, line {line}: {exc}" if line else f"{path}: {exc}") from None


def _line_of(path: Path, message: str, where: str) -> int | None:
    """The line of the YAML key an error `message` starts with (an unknown key's own line)."""
    match = re.match(r"([A-Za-z_][\w.\[\]]*): ", message)
    if not match:
        return None
    keys = [k for k in re.split(r"[.\[\]]+", match[1].removeprefix(where).lstrip(".")) if k]
    unknown = re.search(r"unknown key\(s\) '([^']+)'", message)
    keys += [unknown[1]] if unknown else []
    node, line = yaml.compose(path.read_text()), None
    for key in keys:
        if isinstance(node, yaml.MappingNode):
            found = next(((k, v) for k, v in node.value if k.value == key), None)
        elif isinstance(node, yaml.SequenceNode) and key.isdigit() and int(key) < len(node.value):
            found = (node.value[int(key)], node.value[int(key)])
        else:
            found = None
        if found is None:
            break
        line, node = found[0].start_mark.line + 1, found[1]
    return line


def builtin_config_path(name: str) -> Path:
    """Path of a config shipped with vigil, e.g. ``backend/sim`` -> ``configs/backend/sim.yaml``."""
    path = Path(str(resources.files("vigil.configs").joinpath(f"{name}.yaml")))
    if not path.is_file():
        root = Path(str(resources.files("vigil.configs")))
        known = sorted(str(p.relative_to(root).with_suffix("")) for p in root.rglob("*.yaml"))
        raise ConfigError(f"no built-in config named '{name}'; known: {', '.join(known)}")
    return path


def resolve_config_path(name_or_path: str | Path) -> Path:
    """A file path when it exists, otherwise the name of a built-in config."""
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") or path.is_file():
        if not path.is_file():
            raise ConfigError(f"config file not found: {path}")
        return path
    return builtin_config_path(str(name_or_path))


def from_dict(cls: type[T], data: Mapping[str, Any] | None, where: str = "") -> T:
    """Build dataclass `cls` from a mapping, checking keys and types recursively."""
    data = {} if data is None else data
    label = where or cls.__name__
    if not isinstance(data, Mapping):
        raise ConfigError(f"{label}: expected a mapping, got {type(data).__name__}")
    hints = get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        raise ConfigError(
            f"{label}: unknown key(s) {', '.join(map(repr, unknown))}; "
            f"valid keys: {', '.join(fields)}"
        )
    kwargs = {}
    for name, field in fields.items():
        key = f"{where}.{name}" if where else name
        if name in data:
            kwargs[name] = _coerce(hints[name], data[name], key)
        elif field.default is dataclasses.MISSING and field.default_factory is dataclasses.MISSING:
            raise ConfigError(f"{key}: required value is missing")
    try:
        return cls(**kwargs)
    except ConfigError as exc:
        raise ConfigError(f"{label}: {exc}") from None


def replace(config: T, overrides: Mapping[str, Any]) -> T:
    """Copy of a config dataclass with dotted-key overrides such as ``{"camera.width": 84}``."""
    nested: dict[str, Any] = {}
    for dotted, value in overrides.items():
        node = nested
        *parents, leaf = dotted.split(".")
        for part in parents:
            node = node.setdefault(part, {})
        node[leaf] = value
    return from_dict(type(config), _merge(to_dict(config), nested))


def to_dict(config: Any) -> Any:
    """Plain YAML/JSON-ready data from a config dataclass."""
    if dataclasses.is_dataclass(config):
        return {f.name: to_dict(getattr(config, f.name)) for f in dataclasses.fields(config)}
    if isinstance(config, tuple | list):
        return [to_dict(v) for v in config]
    if isinstance(config, Mapping):
        return {k: to_dict(v) for k, v in config.items()}
    return config


def _merge(base: dict[str, Any], extra: Mapping[str, Any]) -> dict[str, Any]:
    merged = dict(base)
    for key, value in extra.items():
        if isinstance(value, Mapping) and isinstance(merged.get(key), Mapping):
            merged[key] = _merge(dict(merged[key]), value)
        else:
            merged[key] = value
    return merged


def _coerce(hint: Any, value: Any, key: str) -> Any:
    origin = get_origin(hint)
    if hint is Any:
        return value
    if origin in (typing.Union, types.UnionType):
        options = get_args(hint)
        if value is None and type(None) in options:
            return None
        errors = []
        for option in (o for o in options if o is not type(None)):
            try:
                return _coerce(option, value, key)
            except ConfigError as exc:
                errors.append(str(exc))
        raise ConfigError(errors[0] if len(errors) == 1 else f"{key}: {value!r} fits no option")
    if origin is Literal:
        choices = get_args(hint)
        if value not in choices:
            raise ConfigError(f"{key}: {value!r} is not one of {', '.join(map(repr, choices))}")
        return value
    if dataclasses.is_dataclass(hint):
        return from_dict(hint, value, key)
    if origin is tuple:
        return _coerce_tuple(get_args(hint), value, key)
    if origin is list:
        return [_coerce(get_args(hint)[0], v, f"{key}[{i}]") for i, v in enumerate(_seq(value, key))]
    if origin in (dict, Mapping):
        if not isinstance(value, Mapping):
            raise ConfigError(f"{key}: expected a mapping, got {value!r}")
        _, value_hint = get_args(hint)
        return {str(k): _coerce(value_hint, v, f"{key}.{k}") for k, v in value.items()}
    return _coerce_scalar(hint, value, key)


def _seq(value: Any, key: str) -> list[Any]:
    if not isinstance(value, list | tuple):
        raise ConfigError(f"{key}: expected a list, got {value!r}")
    return list(value)


def _coerce_tuple(args: tuple[Any, ...], value: Any, key: str) -> tuple[Any, ...]:
    items = _seq(value, key)
    if len(args) == 2 and args[1] is Ellipsis:
        return tuple(_coerce(args[0], v, f"{key}[{i}]") for i, v in enumerate(items))
    if len(items) != len(args):
        raise ConfigError(f"{key}: expected {len(args)} values, got {len(items)}")
    return tuple(_coerce(a, v, f"{key}[{i}]") for i, (a, v) in enumerate(zip(args, items, strict=True)))


def _coerce_scalar(hint: Any, value: Any, key: str) -> Any:
    if hint is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{key}: expected true or false, got {value!r}")
        return value
    if hint in (int, float):
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(f"{key}: expected a number, got {value!r}")
        if hint is int and not float(value).is_integer():
            raise ConfigError(f"{key}: expected an integer, got {value!r}")
        return hint(value)
    if hint is str:
        if not isinstance(value, str):
            raise ConfigError(f"{key}: expected a string, got {value!r}")
        return value
    if hint is Path:
        return Path(value)
    raise ConfigError(f"{key}: unsupported config type {hint!r}")


def check(condition: bool, message: str) -> None:
    """Raise ConfigError(message) unless `condition`; for dataclass ``__post_init__`` checks."""
    if not condition:
        raise ConfigError(message)
