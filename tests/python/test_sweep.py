"""Sweeps (`goma.sweep`, `goma sweep`): the same records on threads, on a real local Ray and
from the CLI; a killed driver or Ray worker loses nothing and a rerun recomputes nothing done.

Ray is started once for the module with `ray.init(num_cpus=2)` (the issue's local cluster);
the driver-kill tests start their own in a child process. Every wait is bounded.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path
from typing import Any, Dict, Iterator, List, Set, Tuple

import pytest

import goma
from goma import _goma

os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")  # no report home from the tests' Ray

import ray  # noqa: E402

#: The issue's small grid: 2 conditions x 3 methods x 2 seeds (Overcooked's built-in recipes).
SMALL = {
    "conditions": ["overcooked:planner=eager", "overcooked:planner=prior"],
    "methods": ["no-comm", "heur-comm", "goma"],
    "runs": 2,
    "seeds": [0, 1],
}

#: Slower episodes to kill a sweep midway: household, 2 conditions x 2 methods x 2 seeds.
HOUSEHOLD = {
    "conditions": ["household:human_knows=0", "household:human_knows=0.5"],
    "methods": ["no-comm", "goma"],
    "runs": 1,
    "seeds": [0, 1],
}

SMALL_TOML = """\
conditions = ["overcooked:planner=eager", "overcooked:planner=prior"]
methods = ["no-comm", "heur-comm", "goma"]
runs = 2
seeds = [0, 1]
"""


@pytest.fixture(scope="module")
def local_ray() -> Iterator[Any]:
    ray.init(num_cpus=2, include_dashboard=False, _node_ip_address="127.0.0.1")
    try:
        yield ray
    finally:
        ray.shutdown()


def files(out: Path) -> Dict[str, bytes]:
    """Every cell's episodes.jsonl and summary.json, and grid.json, by relative path."""
    names = [p for p in sorted(out.rglob("*")) if p.name in ("episodes.jsonl", "summary.json", "grid.json", "grid.md")]
    return {str(p.relative_to(out)): p.read_bytes() for p in names}


def keys(path: Path) -> List[Tuple[str, str, int]]:
    return [(r["scenario"], r["method"], r["run"]) for r in map(json.loads, path.read_text().splitlines())]


def sweep_env() -> Dict[str, str]:
    return {**os.environ, "GOMA_PYTHON": sys.executable}


def test_ray_gives_the_records_of_local_threads_and_of_the_cli(
    local_ray: Any, tmp_path: Path, goma_bin: Path
) -> None:
    on_ray = goma.sweep(SMALL, out=tmp_path / "ray", backend="ray", shard_size=5, progress=False)
    local = goma.sweep(SMALL, out=tmp_path / "local", workers=2, shard_size=7, progress=False)
    grid = tmp_path / "small.toml"
    grid.write_text(SMALL_TOML)
    cli = subprocess.run(
        [str(goma_bin), "sweep", str(grid), "--out", str(tmp_path / "cli"), "--quiet"],
        env=sweep_env(), capture_output=True, text=True, timeout=300,
    )
    assert cli.returncode == 0, cli.stderr
    assert len(on_ray["cells"]) == 4 and on_ray["failures"] == []
    assert on_ray["episodes"] == local["episodes"] == 4 * 4 * 4 * 2, "4 recipes x (3 methods + single) x 2 runs"
    reference = files(tmp_path / "local")
    assert len([k for k in reference if k.endswith("episodes.jsonl")]) == 4
    assert files(tmp_path / "ray") == reference
    assert files(tmp_path / "cli") == reference
    assert cli.stdout == on_ray["table"] == local["table"]
    # Each cell's folder is the one `goma eval --out` writes for the same run, byte for byte.
    for cell in on_ray["cells"]:
        condition, seed = cell["label"].split(" seed=")
        planner = condition.split("planner=")[1]
        eval_out = tmp_path / "eval" / cell["name"]
        subprocess.run(
            [str(goma_bin), "eval", "overcooked", "--methods", "no-comm,heur-comm,goma", "--runs", "2",
             "--seed", seed, "--planner", planner, "--out", str(eval_out)],
            check=True, capture_output=True, timeout=300,
        )
        for name in ("episodes.jsonl", "summary.json"):
            assert (eval_out / name).read_bytes() == reference[f"{cell['name']}/{name}"], (cell["name"], name)
    plotted = subprocess.run([str(goma_bin), "plot", str(tmp_path / "ray")], capture_output=True, text=True, timeout=60)
    assert plotted.returncode == 0 and (tmp_path / "ray" / "grid.svg").stat().st_size > 1000, plotted.stderr
    grid_doc = json.loads((tmp_path / "ray" / "grid.json").read_text())
    assert [c["condition"] for c in grid_doc["conditions"]] == [c["label"] for c in on_ray["cells"]]


CLUSTER = """\
import sys
from ray.cluster_utils import Cluster

cluster = Cluster(initialize_head=True, head_node_args={"num_cpus": 1})
cluster.add_node(num_cpus=1)
cluster.wait_for_nodes()
print(cluster.address, flush=True)
sys.stdin.read()  # until the test closes it
cluster.shutdown()
"""


def test_an_existing_two_node_cluster_by_address_gives_the_same_records(tmp_path: Path, goma_bin: Path) -> None:
    """A Ray cluster of two nodes (two raylets of one CPU each on this host, at its own address as
    a cluster's nodes would be: Ray does not take a loopback address for a cluster it joins),
    started apart from the sweep and joined by `goma sweep --ray ADDRESS`."""
    local = goma.sweep(SMALL, out=tmp_path / "local", progress=False)
    cluster = subprocess.Popen([sys.executable, "-c", CLUSTER], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                               stderr=subprocess.DEVNULL, text=True, env={**os.environ, "RAY_USAGE_STATS_ENABLED": "0"})
    try:
        assert cluster.stdout is not None and cluster.stdin is not None
        address = cluster.stdout.readline().strip()  # the head's GCS
        assert address.rsplit(":", 1)[-1].isdigit(), address
        grid = tmp_path / "small.toml"
        grid.write_text(SMALL_TOML)
        run = subprocess.run([str(goma_bin), "sweep", str(grid), "--out", str(tmp_path / "cluster"), "--ray", address,
                              "--quiet", "--shard-size", "4"], env=sweep_env(), capture_output=True, text=True, timeout=300)
        assert run.returncode == 0, run.stderr
        assert files(tmp_path / "cluster") == files(tmp_path / "local")
        assert run.stdout == local["table"]
    finally:
        if cluster.stdin is not None:
            cluster.stdin.close()
        try:
            cluster.wait(timeout=60)
        except subprocess.TimeoutExpired:
            cluster.kill()
            cluster.wait(timeout=30)
        if cluster.stdout is not None:
            cluster.stdout.close()


def shard_titles() -> Set[int]:
    """Ray workers running a shard now (Ray titles a busy worker `ray::<task>`)."""
    pids = set()
    for pid in os.listdir("/proc"):
        if pid.isdigit():
            try:
                cmdline = Path(f"/proc/{pid}/cmdline").read_bytes()
            except OSError:
                continue
            if cmdline.startswith(b"ray::_run_shard"):
                pids.add(int(pid))
    return pids


def kill_a_worker(killed: List[int], stop: threading.Event) -> None:
    """Kill the first Ray worker seen running a shard (within 60 s)."""
    deadline = time.monotonic() + 60
    while not stop.is_set() and time.monotonic() < deadline:
        for pid in sorted(shard_titles()):
            if pid in shard_titles():  # still on its shard: the window to miss it is tiny
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
                return
        time.sleep(0.01)


def sweep_while_killing(grid: Dict[str, Any], out: Path, retries: int) -> Tuple[Dict[str, Any] | BaseException, List[int]]:
    killed: List[int] = []
    stop = threading.Event()
    killer = threading.Thread(target=kill_a_worker, args=(killed, stop))
    killer.start()
    try:
        result: Dict[str, Any] | BaseException = goma.sweep(
            grid, out=out, backend="ray", shard_size=6, retries=retries, progress=False
        )
    except goma.SweepError as e:
        result = e
    finally:
        stop.set()
        killer.join(timeout=70)
    return result, killed


def test_a_killed_ray_worker_is_retried_or_rerun_and_nothing_is_duplicated(local_ray: Any, tmp_path: Path) -> None:
    reference = goma.sweep(HOUSEHOLD, out=tmp_path / "reference", progress=False)
    expected = files(tmp_path / "reference")
    # Ray retries the shard of a worker killed mid-task: the sweep ends whole.
    result, killed = sweep_while_killing(HOUSEHOLD, tmp_path / "retried", retries=3)
    assert killed, "a worker was running a shard"
    assert isinstance(result, dict) and result["failures"] == [], result
    assert files(tmp_path / "retried") == expected
    # Without retries the lost shard fails, the rest is kept, and a rerun runs only it.
    result, killed = sweep_while_killing(HOUSEHOLD, tmp_path / "lost", retries=0)
    assert killed and isinstance(result, goma.SweepError), result
    assert "1 of" in str(result) and "run the same sweep again" in str(result)
    journals = {p.parent.name: keys(p) for p in (tmp_path / "lost").glob("*/episodes.jsonl")}
    for cell, lines in journals.items():
        assert len(lines) == len(set(lines)), f"{cell}: a record twice"
    rerun = goma.sweep(HOUSEHOLD, out=tmp_path / "lost", backend="ray", shard_size=6, progress=False)
    assert rerun["ran"] == 1 and rerun["skipped"] == rerun["shards"] - 1, rerun
    assert rerun["resumed"] == reference["episodes"] - rerun["episodes"]
    assert 0 < rerun["episodes"] <= 6
    assert files(tmp_path / "lost") == expected


def finished_shards(out: Path, grid: Dict[str, Any], shard_size: int) -> Tuple[int, int]:
    """(shards whose episodes are all in the journals, episodes in the journals), read from the
    files a killed sweep left, each cell's episodes cut into shards as the sweep cuts them."""
    shards = episodes = 0
    cells = _goma.sweep_cells(grid)
    folder = _goma.SweepFolder(str(out), grid, cells)
    for i, cell in enumerate(cells):
        order = [tuple(e) for e in folder.open_cell(i)["episodes"]]
        path = out / cell["name"] / "episodes.jsonl"
        lines = keys(path) if path.exists() else []
        assert len(lines) == len(set(lines)), f"{cell['name']}: a record twice"
        summary = out / cell["name"] / "summary.json"
        complete = summary.exists() and json.loads(summary.read_text())["complete"]
        done = set(order) if complete else set(lines)  # a complete cell keeps its records only
        episodes += len(done)
        shards += sum(all(e in done for e in order[k : k + shard_size]) for k in range(0, len(order), shard_size))
    folder.close()
    return shards, episodes


def journal_lines(out: Path) -> int:
    return sum(len(p.read_bytes().splitlines()) for p in out.glob("*/episodes.jsonl"))


@pytest.mark.parametrize("backend", ["local", "ray"])
def test_a_killed_driver_resumes_without_recomputing_or_duplicates(
    backend: str, tmp_path: Path, goma_bin: Path
) -> None:
    reference = goma.sweep(HOUSEHOLD, out=tmp_path / "reference", progress=False)
    grid = tmp_path / "household.json"
    grid.write_text(json.dumps(HOUSEHOLD))
    out = tmp_path / "killed"
    if backend == "local":  # the CLI face, which runs the Python package
        command = [str(goma_bin), "sweep", str(grid), "--out", str(out), "--workers", "2", "--shard-size", "4"]
    else:
        command = [sys.executable, "-m", "goma", "sweep", str(grid), "--out", str(out), "--ray", "local",
                   "--workers", "2", "--shard-size", "4"]
    driver = subprocess.Popen(command, env=sweep_env(), start_new_session=True,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    total = reference["episodes"]
    deadline = time.monotonic() + 120
    while journal_lines(out) < total // 4 and driver.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    os.killpg(driver.pid, signal.SIGKILL)
    driver.wait(timeout=30)
    assert driver.returncode == -signal.SIGKILL, "killed midway, not finished"
    gone_by = time.monotonic() + 30  # the rest of its process group (the CLI's Python) too
    while time.monotonic() < gone_by:
        try:
            os.killpg(driver.pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.01)
    finished, kept = finished_shards(out, HOUSEHOLD, 4)
    assert 0 < kept < total, kept
    rerun = goma.sweep(grid, out=out, shard_size=4, progress=False)
    assert rerun["skipped"] == finished, "every finished shard skipped"
    assert rerun["ran"] == rerun["shards"] - finished
    assert (rerun["resumed"], rerun["episodes"]) == (kept, total - kept), "no finished episode run again"
    assert files(out) == files(tmp_path / "reference")
    again = goma.sweep(grid, out=out, shard_size=4, progress=False)
    assert (again["ran"], again["episodes"]) == (0, 0)


def test_ctrl_c_keeps_what_finished_and_the_rerun_goes_on(tmp_path: Path, goma_bin: Path) -> None:
    grid = tmp_path / "household.json"
    grid.write_text(json.dumps(HOUSEHOLD))
    out = tmp_path / "stopped"
    command = [str(goma_bin), "sweep", str(grid), "--out", str(out), "--workers", "2", "--shard-size", "4"]
    driver = subprocess.Popen(command, env=sweep_env(), start_new_session=True,
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while journal_lines(out) < 20 and driver.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    os.killpg(driver.pid, signal.SIGINT)  # what Ctrl-C sends: the CLI and its Python alike
    _, err = driver.communicate(timeout=60)
    assert driver.returncode == 130, err
    assert "finished shards are kept" in err and "run it again" in err
    kept = journal_lines(out)
    assert json.loads((out / "grid.json").read_text())["conditions"] == [], "the table of no finished cell"
    rerun = goma.sweep(grid, out=out, shard_size=4, progress=False)
    assert rerun["resumed"] == kept and rerun["episodes"] + kept == 4 * 25 * 3


def test_a_cell_is_refused_where_its_scenarios_differ(tmp_path: Path) -> None:
    cell = _goma.sweep_cells(SMALL)[0]
    episodes = [("burger", "no-comm", 0)]
    record = json.loads(_goma.run_shard(cell, episodes)[0])
    assert record == goma.run_episode("overcooked", "no-comm", scenario="burger", planner="eager")
    planned_elsewhere = {**cell, "hash": "fnv1a64:0000000000000000"}
    with pytest.raises(goma.SweepError, match="same files at the same path"):
        _goma.run_shard(planned_elsewhere, episodes)
    with pytest.raises(goma.SweepError, match="not one of its episodes"):
        _goma.run_shard(cell, [("burger", "coela", 0)])
    with pytest.raises(goma.SettingsError, match="unknown scenario"):
        _goma.run_shard(cell, [("lasagne", "goma", 0)])


@pytest.mark.parametrize(
    "text, suffix, says",
    [
        ('conditions = ["overcooked"]\nseed = 1\n', ".toml", "unknown field `seed`"),
        ('conditions = ["overcooked:planner=lazy"]\n', ".toml", "unknown planner `lazy`"),
        ('conditions = ["overcooked"]\n[settings]\nparticels = [5]\n', ".toml", "unknown setting `particels`"),
        ('conditions = ["overcooked"]\n[settings]\nhuman_knows = [0.5]\n', ".toml", "applies to none"),
        ('conditions = ["overcooked"]\nmethods = ["goma", "coela"]\n', ".toml", "unknown overcooked method `coela`"),
        ('conditions = ["overcooked"\n', ".toml", "not a valid grid file"),
        ("- overcooked\n", ".yaml", "a grid is a table"),
        ("{}", ".ini", "ends .toml, .yaml"),
        ("{}", ".json", "give `conditions`"),
    ],
)
def test_a_wrong_grid_file_is_named_before_anything_runs(text: str, suffix: str, says: str, tmp_path: Path) -> None:
    grid = tmp_path / f"grid{suffix}"
    grid.write_text(text)
    with pytest.raises(goma.SettingsError, match=says.replace("(", r"\(").replace(".", r"\.")):
        goma.sweep(grid, out=tmp_path / "out", progress=False)
    assert not (tmp_path / "out").exists(), "nothing written"


def test_yaml_grids_relative_scenarios_and_folders_of_other_runs(tmp_path: Path, goma_bin: Path) -> None:
    (tmp_path / "episodes").mkdir()
    shutil.copy(goma.EXAMPLE_EPISODE, tmp_path / "episodes" / "tiny.json")
    (tmp_path / "grid.yaml").write_text(
        textwrap.dedent(
            """\
            domains: [overcooked, household]
            methods: {overcooked: [no-comm], household: [no-comm, goma]}
            runs: 1
            settings:
              dawdle: [0, 0.3]     # Overcooked's: not crossed with the household
            scenarios:
              household: episodes  # beside the grid file
            """
        )
    )
    first = goma.sweep(tmp_path / "grid.yaml", out=tmp_path / "out", progress=False)
    names = [c["name"] for c in first["cells"]]
    assert names == ["overcooked-dawdle=0-seed=0", "overcooked-dawdle=0.3-seed=0", "household-seed=0"]
    slower = [c["summary"]["domains"]["overcooked"]["methods"]["no-comm"]["steps_mean"] for c in first["cells"][:2]]
    assert slower[1] > slower[0], "a dawdling human is slower"
    eval_out = tmp_path / "eval"
    subprocess.run(
        [str(goma_bin), "eval", "household", "--episodes", str(tmp_path / "episodes"), "--methods", "no-comm,goma",
         "--runs", "1", "--out", str(eval_out)],
        check=True, capture_output=True, timeout=300,
    )
    for name in ("episodes.jsonl", "summary.json"):
        assert (eval_out / name).read_bytes() == (tmp_path / "out" / "household-seed=0" / name).read_bytes()
    with pytest.raises(goma.SweepError, match="another grid"):
        goma.sweep({"domains": ["overcooked"], "methods": ["no-comm"], "runs": 2}, out=tmp_path / "out", progress=False)
    other = tmp_path / "other"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    with pytest.raises(goma.SweepError, match="holds no sweep.json"):
        goma.sweep(tmp_path / "grid.yaml", out=other, progress=False)
    forced = goma.sweep(tmp_path / "grid.yaml", out=other, force=True, progress=False)
    assert forced["episodes"] == first["episodes"] and (other / "notes.txt").read_text() == "mine"
    assert files(other) == files(tmp_path / "out")


def test_the_cli_says_what_it_needs(tmp_path: Path, goma_bin: Path) -> None:
    grid = tmp_path / "small.toml"
    grid.write_text(SMALL_TOML)
    bare = tmp_path / "bare"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(bare)], check=True, timeout=120)
    env = {**os.environ, "GOMA_PYTHON": str(bare / "bin" / "python")}
    env.pop("PYTHONPATH", None)
    no_package = subprocess.run([str(goma_bin), "sweep", str(grid), "--out", str(tmp_path / "o")],
                                env=env, capture_output=True, text=True, timeout=60)
    assert no_package.returncode == 2
    assert "cannot import" in no_package.stderr and 'pip install "goma[ray]"' in no_package.stderr
    bad = subprocess.run([str(goma_bin), "sweep", str(grid), "--out", str(tmp_path / "o"), "--workers", "0"],
                         env=sweep_env(), capture_output=True, text=True, timeout=60)
    assert bad.returncode == 1 and "workers: a whole number of at least 1" in bad.stderr, bad.stderr
    assert not (tmp_path / "o").exists()


def test_the_shipped_grid_is_goma_grids_default_with_two_seeds() -> None:
    doc, base = goma.sweeps.load_grid(Path(__file__).parents[2] / "docs" / "grids" / "information.toml")
    cells = _goma.sweep_cells(doc, base)
    paper = [f"household:human_knows={h},assistant_knows={a}" for h in ("0", "0.15", "0.5") for a in ("0.5", "0.85", "1")]
    paper += ["household:knowledge=complementary", "overcooked:planner=eager", "overcooked:planner=prior"]
    assert [c["condition"] for c in cells] == [c for c in paper for _ in (0, 1)]
    assert [c["seed"] for c in cells] == [0, 1] * 12


def test_the_guides_grid_is_a_grid(tmp_path: Path) -> None:
    guide = (Path(__file__).parents[2] / "docs" / "guide" / "src" / "sweeps.md").read_text()
    block = guide.split("```toml\n# grid.toml\n", 1)[1].split("```", 1)[0]
    (tmp_path / "grid.toml").write_text(block)
    doc, base = goma.sweeps.load_grid(tmp_path / "grid.toml")
    cells = _goma.sweep_cells(doc, base)
    assert [c["name"] for c in cells][:2] == [
        "household-knowledge=complementary-particles=10-seed=0",
        "household-knowledge=complementary-particles=10-seed=1",
    ]
    assert len(cells) == 2 * 2 * 2 and cells[-1]["methods"] == ["no-comm", "goma"]


def test_scenario_files_changed_between_sweeps_are_seen(tmp_path: Path) -> None:
    (tmp_path / "episodes").mkdir()
    episode = tmp_path / "episodes" / "tiny.json"
    shutil.copy(goma.EXAMPLE_EPISODE, episode)
    grid = {"domains": ["household"], "methods": ["no-comm"], "runs": 1, "scenarios": {"household": str(tmp_path / "episodes")}}
    before = goma.sweep(grid, out=tmp_path / "out", progress=False)
    episode.write_text(episode.read_text() + "\n")  # the same episode, other bytes
    with pytest.raises(goma.SweepError, match="its scenarios have changed since"):
        goma.sweep(grid, out=tmp_path / "out", progress=False)
    after = goma.sweep(grid, out=tmp_path / "again", progress=False)
    planned = [json.loads((tmp_path / d / "sweep.json").read_text())["cells"][0]["hash"] for d in ("out", "again")]
    assert planned[0] != planned[1], "this process read the files afresh"
    assert after["cells"][0]["summary"]["sources"] != before["cells"][0]["summary"]["sources"]
