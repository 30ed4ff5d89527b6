"""bulbfarm: render 3D fractal animations from JSON timelines, in Python (docs/python.md).

    import bulbfarm
    tl = bulbfarm.Timeline.load("timelines/still.json")
    frame = bulbfarm.render(tl, width=320, height=180)
    frame.rgba          # H x W x 4 float32, a view of the film
    frame.pixel_hash    # what `bulbfarm render` prints

Everything here runs the code the `bulbfarm` command runs; its errors are the CLI's, as exceptions.
"""
import json as _json
import os as _os

from ._bulbfarm import Frame, Job, Timeline, __version__, build, render, simd_targets, tools_dir
from ._errors import Error, Failure, FramesFailed, TimelineError

__all__ = ["Error", "Failure", "Frame", "FramesFailed", "Job", "Timeline", "TimelineError", "__version__",
           "build", "compare", "render", "report", "simd_targets"]


def compare(a, b, *, fail=1e-6, fail_percent=0.0, warn=1e-6, warn_percent=0.0, hard_fail=float("inf"),
            channels="R,G,B,A", diff_dir=None, threads=0, check=False):
    """Regression-compares two sides frame by frame, as `bulbfarm compare A B --json` does.

    Each side is a job directory, a golden hash file (`bulbfarm hashes`) or a directory of images. Frames
    whose pixel hashes match pass at once; the others are compared image to image with idiff's thresholds.
    Returns the JSON report as a dict: {"a", "b", "channels", "thresholds", "summary", "frames": [...]},
    one entry per frame with its "verdict" ("pass", "warn", "fail") and "tier". check=True raises
    FramesFailed when a frame fails, as the CLI exits 3.
    """
    from . import _reports  # loads OpenImageIO: only when asked for

    result = _json.loads(_reports.compare(a, b, fail, fail_percent, warn, warn_percent, hard_fail, channels,
                                          diff_dir, threads))
    if check and result["summary"]["fail"]:
        failed = [f["name"] for f in result["frames"] if f["verdict"] == "fail"]
        raise FramesFailed(f"{len(failed)} frame(s) fail: {', '.join(failed)}", code=3)
    return result


def report(job, *, out=None, verify=False, golden=None):
    """Writes a job's HTML page (DIR/report/index.html, or `out`), as `bulbfarm report` does.

    verify=True re-hashes every frame against its record; `golden` (a hash file) also checks them against
    it. Returns {"page", "frames", "done", "failed", "thumbnails_made", "problems"}.
    """
    from . import _reports

    return _reports.report(job.dir if isinstance(job, Job) else _os.fspath(job), out, verify, golden)


def _job_report(self, *, out=None, verify=False, golden=None):
    """Writes this job's HTML page, as `bulbfarm report DIR` does (see bulbfarm.report)."""
    return report(self, out=out, verify=verify, golden=golden)


Job.report = _job_report
