"""A single small, crisp still: drawn large, then scaled down (area averaging).

`python -m sandbox.render.still` regenerates the README picture,
``assets/readme_still.png``: the default scenario at 2.6 s (mid-run, pushing the game
element, so the force arrows and the moving frames show), 1280 px wide.
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Iterable
from pathlib import Path

import cv2

from sandbox.render.export import write_png
from sandbox.render.layout import check_width, image_height
from sandbox.render.renderer import Renderer
from sandbox.trajectory import Trajectory


def write_still(
    trajectory: Trajectory,
    path: str | os.PathLike[str],
    *,
    t: float | None = None,
    width: int = 720,
    supersample: int = 2,
    layers: Iterable[str] | None = None,
) -> Path:
    """Write the frame at `t` seconds (default: the end) as a PNG `width` px wide (even).

    The frame is drawn `supersample` times larger and averaged down, which keeps thin
    lines and small text smoother than drawing at the small size directly.
    """
    if supersample < 1:
        raise ValueError(f"supersample must be at least 1, got {supersample}")
    width = check_width(width)
    renderer = Renderer(trajectory, layers=layers, width=width * int(supersample))
    frame = renderer.frame_at(renderer.end_time if t is None else float(t))
    # The still has the size a video frame `width` px wide has, not the big frame's size / n.
    small = cv2.resize(frame, (width, image_height(width)), interpolation=cv2.INTER_AREA)
    return write_png(path, small)


def main(argv: list[str] | None = None) -> int:
    from sandbox.assets import assets_dir
    from sandbox.render.bench import DEFAULT_SCENARIO, default_trajectory

    parser = argparse.ArgumentParser(prog="python -m sandbox.render.still",
                                     description=f"Write a frame of the {DEFAULT_SCENARIO} scenario as a PNG.")
    parser.add_argument("output", nargs="?", default=str(assets_dir() / "readme_still.png"))
    parser.add_argument("--width", type=int, default=1280)
    parser.add_argument("--time", type=float, default=2.6, help="seconds into the run (default 2.6)")
    args = parser.parse_args(argv)
    out = write_still(default_trajectory(), args.output, width=args.width, t=args.time)
    print(f"wrote {out} ({out.stat().st_size // 1024} KB)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
