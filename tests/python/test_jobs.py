"""bulbfarm.Job and bulbfarm.compare: the farm driven from Python ends where the CLI's ends."""
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

import bulbfarm
from conftest import cli


@pytest.fixture(scope="module")
def small(root):
    return root / "tests/data/farm/small.json"


@pytest.fixture(scope="module")
def cli_job(exe, small, tmp_path_factory):
    """The same timeline run by the CLI: the hashes every Python run must end with."""
    job = tmp_path_factory.mktemp("cli") / "job"
    cli(exe, "run", small, "--job", job, "--workers", 2, "--no-video", "--no-report")
    lines = cli(exe, "hashes", job).stdout.split("\n")
    return job, dict(line.split() for line in lines if line)


def test_a_job_killed_and_resumed_from_python_ends_with_the_clis_hashes(small, cli_job, tmp_path):
    job = tmp_path / "job"
    # The run in a Python process of its own, frame 3 held long enough to kill it mid-job.
    env = dict(os.environ, BULBFARM_FAULT="slow-frame=3:seconds=60")
    script = (f"import bulbfarm; bulbfarm.Job({str(job)!r}).run({str(small)!r}, workers=1, video=False, "
              "report=False)")
    process = subprocess.Popen([sys.executable, "-c", script], env=env, stdout=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if (job / "job.json").exists() and len(bulbfarm.Job(job).status()["done"]) >= 3:
            break
        time.sleep(0.1)
    process.send_signal(signal.SIGKILL)
    process.wait()
    status = bulbfarm.Job(job).status()
    assert 3 <= len(status["done"]) < 6 and status["running_pid"] is None, status
    # Resumed in this process: only what is not done is rendered, and the hashes are the CLI's.
    progress = []
    bulbfarm.Job(job).resume(workers=2, progress=lambda *p: progress.append(p))
    assert progress[0][0] > len(status["done"]) and progress[-1] == (6, 0, 6)
    assert bulbfarm.Job(job).hashes() == cli_job[1]
    status = bulbfarm.Job(job).status()
    assert status["done"] == list(range(6)) and status["not_done"] == [] and status["failed"] == []
    assert bulbfarm.Job(job).verify().startswith("verified: all 6 frames match their records")


def test_ctrl_c_stops_a_run_as_on_the_command_line(small, cli_job, tmp_path):
    job = bulbfarm.Job(tmp_path / "job")

    def interrupt_once_three_are_done():
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if (tmp_path / "job/job.json").exists() and len(job.status()["done"]) >= 3:
                break
            time.sleep(0.05)
        signal.pthread_kill(threading.main_thread().ident, signal.SIGINT)

    os.environ["BULBFARM_FAULT"] = "slow-frame=3:seconds=60"
    interrupter = threading.Thread(target=interrupt_once_three_are_done)
    try:
        interrupter.start()
        start = time.monotonic()
        with pytest.raises(KeyboardInterrupt):
            job.run(small, workers=1, video=False, report=False)
    finally:
        del os.environ["BULBFARM_FAULT"]
        interrupter.join()
    assert time.monotonic() - start < 30  # not the slow frame's 60 s
    # Python's own handler is back (a SIGINT raises here again), and the run resumes.
    with pytest.raises(KeyboardInterrupt):
        signal.raise_signal(signal.SIGINT)
        time.sleep(1)
    status = job.status()
    assert 3 <= len(status["done"]) < 6 and status["running_pid"] is None
    job.resume()
    assert job.hashes() == cli_job[1]


def test_a_failing_callback_stops_the_run_and_the_job_resumes(small, cli_job, tmp_path):
    job = bulbfarm.Job(tmp_path / "job")

    def stop_after_two(done, failed, total):
        if done >= 2:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        job.run(small, workers=1, video=False, report=False, progress=stop_after_two)
    status = job.status()
    assert 2 <= len(status["done"]) < 6 and status["running_pid"] is None
    assert not list((tmp_path / "job").rglob("*.tmp*"))  # the farm swept its temporary files
    job.resume()
    assert job.hashes() == cli_job[1]


def test_errors_of_jobs_are_the_clis(exe, small, tmp_path):
    job = bulbfarm.Job(tmp_path / "job")
    with pytest.raises(bulbfarm.TimelineError, match="frames"):
        job.run(small, frames="9-3")
    with pytest.raises(ValueError, match="workers"):
        job.run(small, workers=0)
    with pytest.raises(ValueError, match="backend"):
        job.run(small, backend="cloud")
    with pytest.raises(ValueError, match="unknown Slurm option 'queue'"):
        job.run(small, backend="slurm", slurm={"queue": "x"})
    with pytest.raises(ValueError, match="stall_timeout"):
        job.run(small, stall_timeout=-1)
    # A job keeps its timeline's file: a Timeline from a dict is not one (nor one whose file changed).
    with pytest.raises(bulbfarm.TimelineError, match="not what a file holds"):
        job.run(bulbfarm.Timeline.from_dict(bulbfarm.Timeline.load(small).to_dict()))
    # A frame that fails every attempt: FramesFailed (exit 3), the other frames done.
    os.environ["BULBFARM_FAULT"] = "fail-frame=2"
    try:
        with pytest.raises(bulbfarm.FramesFailed) as caught:
            job.run(small, workers=2, retries=0, video=False, report=False)
    finally:
        del os.environ["BULBFARM_FAULT"]
    assert caught.value.code == 3 and "resume" in caught.value.hint
    status = job.status()
    assert [f["frame"] for f in status["failed"]] == [2] and len(status["done"]) == 5
    assert status["failed"][0]["last_log"].endswith(".log")
    with pytest.raises(bulbfarm.FramesFailed):
        job.hashes()  # a golden file of a partial job would lie
    p = cli(exe, "status", job.dir)
    assert "5 done, 1 failed, 0 not done" in p.stdout


def test_verify_compare_and_report(exe, small, cli_job, tmp_path):
    job = bulbfarm.Job(tmp_path / "job")
    job.run(bulbfarm.Timeline.load(small), video=False, report=False)  # a Timeline read from its file
    assert "match" in job.verify()
    result = bulbfarm.compare(job.dir, cli_job[0])
    assert result["summary"]["frames"] == 6 and result["summary"]["identical"] == 6
    assert {f["verdict"] for f in result["frames"]} == {"pass"}
    # A frame's EXR damaged: verify raises with the CLI's report, compare fails it.
    exr = sorted((tmp_path / "job/frames").glob("*.0004.exr"))[0]
    data = bytearray(exr.read_bytes())
    data[-100] ^= 0xFF
    exr.write_bytes(bytes(data))
    with pytest.raises(bulbfarm.FramesFailed) as caught:
        job.verify()
    assert "small.0004" in str(caught.value)
    with pytest.raises(bulbfarm.FramesFailed):
        bulbfarm.compare(job.dir, cli_job[0], check=True)
    summary = job.report()
    assert summary["page"].endswith("report/index.html") and os.path.exists(summary["page"])
    assert summary["frames"] == 6


@pytest.fixture(scope="module")
def slurm_cluster(root):
    """A private single-node Slurm cluster (scripts/slurm-cluster.sh, as test_slurm starts it), stopped with
    this process at the latest (--owner)."""
    if os.geteuid() != 0:
        pytest.fail("the Slurm cluster needs root (tests/slurm/README.md)")
    import tempfile

    cluster = tempfile.mkdtemp(prefix="bfpy-slurm-")
    script = str(root / "scripts/slurm-cluster.sh")
    p = subprocess.run([script, "start", cluster, "--owner", str(os.getpid())], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    conf = p.stdout.split("SLURM_CONF=")[1].split()[0].strip("'\"")
    os.environ["SLURM_CONF"] = conf
    yield cluster
    del os.environ["SLURM_CONF"]
    subprocess.run([script, "stop", cluster], capture_output=True)


def test_a_job_on_slurm_from_python_ends_with_the_clis_hashes(slurm_cluster, small, cli_job, tmp_path):
    job = bulbfarm.Job(tmp_path / "job")
    job.run(small, backend="slurm", slurm={"chunk": 2}, video=False)
    assert job.hashes() == cli_job[1]
    assert job.status()["done"] == list(range(6))
