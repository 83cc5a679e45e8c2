"""The output convention of every scene: ``DIR/SCENE.json`` (``results`` keyed by shape label,
``config``, ``timing``; the layout in ``scenes/_scene.py``) and ``DIR/SCENE.png``."""

from __future__ import annotations

import json
import math
import zipfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np


def fields_dict(config: Any) -> dict[str, Any]:
    """A config dataclass's fields by name, tuples (nested too) as lists: the ``config`` entry of
    a saved JSON."""
    from dataclasses import fields

    def jsonable(v: Any) -> Any:
        return [jsonable(x) for x in v] if isinstance(v, tuple) else v

    return {f.name: jsonable(getattr(config, f.name)) for f in fields(config)}


def _clean(x: Any) -> Any:
    if isinstance(x, dict):
        return {str(k): _clean(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_clean(v) for v in x]
    if isinstance(x, np.ndarray):
        return _clean(x.tolist())
    if isinstance(x, np.generic):
        return _clean(x.item())
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def write_json(
    path: Path,
    scene: str,
    results: dict[str, Any],
    config: dict[str, Any],
    timing: dict[str, Any],
    extra: dict[str, Any] | None = None,
) -> Path:
    doc = {"scene": scene, "results": results, "config": config, "timing": timing}
    if extra:
        doc.update(extra)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(_clean(doc), indent=2))
    return path


def read_json(path: Path) -> dict[str, Any]:
    return json.loads(Path(path).read_text())


def read_scene(path: str | Path, scene: str) -> dict[str, Any]:
    """A saved ``SCENE.json`` of ``scene``, checked: ``InvalidParameterError`` naming the path
    if it is missing, not JSON or another scene's output."""
    from .errors import InvalidParameterError

    p = Path(path)
    try:
        doc = read_json(p)
    except (OSError, ValueError) as e:
        raise InvalidParameterError(f"path = {str(p)!r}: not a readable scene JSON ({e})") from e
    if not isinstance(doc, dict) or doc.get("scene") != scene:
        got = doc.get("scene") if isinstance(doc, dict) else None
        raise InvalidParameterError(f"path = {str(p)!r}: holds scene {got!r}, expected {scene!r}")
    return doc


@contextmanager
def reading(path: str | Path) -> Iterator[None]:
    """Around reading a saved scene back: a file that lacks a key or holds a malformed value or
    fields file raises ``InvalidParameterError`` naming the path, not a ``KeyError``."""
    from .errors import InvalidParameterError

    try:
        yield
    except InvalidParameterError:
        raise
    except (KeyError, IndexError, TypeError, ValueError, OSError, zipfile.BadZipFile) as e:
        msg = f"path = {str(path)!r}: not a complete saved scene ({type(e).__name__}: {e})"
        raise InvalidParameterError(msg) from e


def load_npz(path: Path) -> dict[str, Any]:
    """The arrays of ``path`` if it exists (the file closed again), else none."""
    if not path.exists():
        return {}
    with np.load(path, allow_pickle=False) as z:
        return dict(z)


def num(x: Any) -> float:
    """A saved float: JSON null (a non-finite value, see ``_clean``) is NaN again."""
    return float("nan") if x is None else float(x)


def arr(x: Any, dtype: Any = np.float64) -> Any:
    """A saved array (nulls back to NaN for floats)."""
    return np.asarray(x, dtype=dtype)


def _pyplot() -> Any:
    """matplotlib.pyplot on the non-interactive Agg backend (scenes run headless)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def subplots(*args: Any, **kwargs: Any) -> tuple[Any, Any]:
    """matplotlib subplots on the Agg backend."""
    return _pyplot().subplots(*args, **kwargs)  # type: ignore[no-any-return]


def figure(**kwargs: Any) -> Any:
    """An empty matplotlib figure on the Agg backend (for grid-spec layouts)."""
    return _pyplot().figure(**kwargs)


def finish(
    fig: Any, path: str | Path | None, dpi: int = 130, notes: list[str] | None = None
) -> Any:
    """Lay out the figure, with ``notes`` (lines: which variant it shows, why a quantity is
    undefined) written under it; with a path, save it there and release it."""
    import matplotlib.pyplot as plt

    if notes:
        height = fig.get_figheight()
        bottom = min(0.4, (0.1 + 0.14 * len(notes)) / height)  # inches of text, as a fraction
        fig.tight_layout(rect=(0, bottom, 1, 1))
        fig.text(0.005, 0.005, "\n".join(notes), fontsize=7, va="bottom", ha="left", color="0.2")
    else:
        fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=dpi)
        plt.close(fig)
    return fig
