"""The output convention of every scene: ``DIR/SCENE.json`` (``results`` keyed by shape label,
``config``, ``timing``) and ``DIR/SCENE.png``."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np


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


def finish(fig: Any, path: str | Path | None, dpi: int = 130) -> Any:
    """Lay out the figure; with a path, save it there and release it."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=dpi)
        plt.close(fig)
    return fig
