"""MAVLink 2 dialect modules: pymavlink's `common` and the project's arm dialect.

The arm dialect's Python module is generated from `vigil_arm.xml` with pymavlink's mavgen the
first time it is needed in a process (about 30 ms), so the XML is the only source kept in the
repository and the module always matches it.
"""

from __future__ import annotations

import contextlib
import importlib.util
import io
import shutil
import sys
import tempfile
from functools import cache
from importlib import resources
from pathlib import Path
from types import ModuleType

ARM_DIALECT = "vigil_arm"


@cache
def common() -> ModuleType:
    """pymavlink's MAVLink 2 `common` dialect (base and gimbal messages)."""
    from pymavlink.dialects.v20 import common as module

    return module


def xml_path() -> Path:
    return Path(str(resources.files("vigil.hal.serial.dialect").joinpath(f"{ARM_DIALECT}.xml")))


def generate(xml: Path, out_dir: Path) -> Path:
    """Generate the Python module of dialect `xml` into `out_dir`; returns its path."""
    import pymavlink
    from pymavlink.generator import mavgen

    includes = Path(pymavlink.__file__).parent / "dialects" / "v20"
    shutil.copy(xml, out_dir / xml.name)
    shutil.copy(includes / "minimal.xml", out_dir / "minimal.xml")
    target = out_dir / xml.stem
    opts = mavgen.Opts(str(target), wire_protocol="2.0", language="Python3", validate=False)
    with contextlib.redirect_stdout(io.StringIO()):
        ok = mavgen.mavgen(opts, [str(out_dir / xml.name)])
    if not ok:
        raise RuntimeError(f"mavgen failed on {xml.name}")
    return target.with_suffix(".py")


@cache
def arm() -> ModuleType:
    """The project's arm dialect (minimal.xml + joint and gripper messages)."""
    name = f"vigil.hal.serial.dialect.{ARM_DIALECT}"
    with tempfile.TemporaryDirectory() as tmp:
        source = generate(xml_path(), Path(tmp))
        spec = importlib.util.spec_from_file_location(name, source)
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
    return module
