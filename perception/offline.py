"""Ultralytics without the internet.

Ultralytics reaches out at import and run time: a DNS probe (``is_online``), a
PyPI update check, telemetry and crash reports when ``sync`` is on, a font
download (``Arial.ttf``) from every dataset check and plot, and a settings file
in the user's home. :func:`configure` turns all of that off *before* the first
``import ultralytics`` and must therefore be the only way this package imports
it: call :func:`yolo_class` (or :func:`configure` first, then import).

What it does:
- ``YOLO_OFFLINE=1`` (``is_online()`` is False, so no DNS probe, no update
  check, no telemetry), ``YOLO_AUTOINSTALL=0`` (no pip), ``HF_HUB_OFFLINE=1``
  and ``TRANSFORMERS_OFFLINE=1``;
- a project-local settings directory (``YOLO_CONFIG_DIR``) holding the
  settings file with ``sync=False`` and every logger integration off;
- the fonts ultralytics looks for in that directory, copied from matplotlib's
  bundled DejaVu Sans, so its font check finds them instead of downloading.
"""
from __future__ import annotations

import os
import shutil
import sys
import tempfile
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
# git-ignored; renders, runs and the ultralytics settings live here
DATA_DIR = PACKAGE_DIR / "data"

_ENV = {
    "YOLO_OFFLINE": "1",
    "YOLO_AUTOINSTALL": "0",
    "HF_HUB_OFFLINE": "1",
    "TRANSFORMERS_OFFLINE": "1",
}
_SETTINGS_OFF = dict(sync=False, clearml=False, comet=False, dvc=False, mlflow=False,
                     raytune=False, tensorboard=False, wandb=False, vscode_msg=False,
                     openvino_msg=False, api_key="")
_FONTS = ("Arial.ttf", "Arial.Unicode.ttf")
_done = False


def _writable(path: Path) -> Path:
    try:
        path.mkdir(parents=True, exist_ok=True)
        probe = path / ".write-probe"
        probe.touch()
        probe.unlink()
        return path
    except OSError:  # read-only install: fall back to a per-user temp dir
        alt = Path(tempfile.gettempdir()) / f"instruct2act-{os.getuid()}" / path.name
        alt.mkdir(parents=True, exist_ok=True)
        return alt


def config_dir() -> Path:
    """The ultralytics settings directory used by this project."""
    return _writable(DATA_DIR / "ultralytics")


def _install_fonts(directory: Path) -> None:
    import matplotlib

    src = Path(matplotlib.get_data_path()) / "fonts" / "ttf" / "DejaVuSans.ttf"
    for name in _FONTS:
        dst = directory / name
        if not dst.exists() and src.exists():
            shutil.copyfile(src, dst)


def configure() -> None:
    """Set the offline switches; idempotent; call before importing ultralytics."""
    global _done
    if _done:
        return
    if "ultralytics" in sys.modules and os.environ.get("YOLO_OFFLINE") != "1":
        # its ONLINE flag and settings path are fixed at import: too late to switch off here
        raise RuntimeError("ultralytics was imported before instruct2act.perception.offline.configure()")
    os.environ.update(_ENV)
    cfg = config_dir()
    os.environ["YOLO_CONFIG_DIR"] = str(cfg)
    _install_fonts(_writable(cfg / "Ultralytics"))  # ultralytics appends this sub-directory
    from ultralytics.utils import SETTINGS

    runs = _writable(DATA_DIR / "runs")
    want = dict(_SETTINGS_OFF, runs_dir=str(runs), weights_dir=str(runs / "weights"),
                datasets_dir=str(_writable(DATA_DIR)))
    # update() rewrites settings.json: parallel processes (bench tasks --jobs 2) each rewriting
    # it read one another's half-written file and warned that it was broken
    if any(SETTINGS.get(k) != v for k, v in want.items()):
        SETTINGS.update(**want)
    _done = True


def yolo_class():
    """``ultralytics.YOLO``, imported with the offline switches set."""
    configure()
    from ultralytics import YOLO

    return YOLO
