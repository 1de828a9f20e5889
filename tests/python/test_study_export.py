"""`goma study export` turns a study's database into the files of `goma eval`, which `goma plot`
draws with the ratings panel; the researcher's API gives the same summary; an OpenAI-compatible
model, when the design names one, translates what the templates do not understand."""

import csv
import io
import json
import os
import subprocess
from pathlib import Path
from typing import Dict, Iterator, List, Tuple

import pytest

from study_helpers import StudyServer, overcooked_part
from test_llm import ChatServer

GOMA = Path(os.environ.get("GOMA_BIN", "target/debug/goma"))

# Two participants, two trials each: participant 0 plays level 0 with `single` and level 1 with
# `goma`, participant 1 the other way round (the Latin square), so each level has a pair.
METHODS = ["single", "goma"]
RATINGS = {
    0: {"helpful": 2, "understands": 1, "useful": 1, "too_much": 4},
    1: {"helpful": 6, "understands": 5, "useful": 7, "too_much": 2},
}


def play_to_the_end(server: StudyServer, token: str, trial_ratings: Dict[int, Dict[str, int]]) -> List[str]:
    """Consent, then play every trial by standing still until the step limit, and rate it with
    the ratings of its position; the trials' methods in order."""
    info = server.participant_get(token)
    csrf = info["csrf"]
    assert server.participant_post(token, csrf, "/consent", {})[0] == 204
    methods = []
    for trial in info["trials"]:
        state = server.participant_get(token, f"/trial/{trial['id']}")
        while not state["done"]:
            status, state = server.participant_post(token, csrf, f"/trial/{trial['id']}/step",
                                                    {"t": state["t"], "action": "stay"})
            assert status == 200, state
        assert state["t"] == state["steps_limit"]
        status, body = server.participant_post(token, csrf, f"/trial/{trial['id']}/rating",
                                               trial_ratings[trial["position"]])
        assert status == 204, body
        methods.append(trial)
    return [t["id"] for t in methods]


def test_the_export_is_read_by_goma_plot_with_its_ratings_and_matches_the_admin_summary(tmp_path: Path) -> None:
    with StudyServer.start(GOMA, tmp_path, [overcooked_part(METHODS)]) as server:
        tokens = [server.new_participant()["token"] for _ in range(2)]
        for token in tokens:
            play_to_the_end(server, token, RATINGS)
        admin_summary = server.admin_get("/api/admin/summary")
        status, svg = server.request("GET", "/api/admin/fig3.svg", headers=server.admin_headers())
        assert status == 200 and "Helpful" in svg and "Communicates too much" in svg
    out = tmp_path / "results"
    done = subprocess.run([str(GOMA), "study", "export", "--db", str(server.db), "--out", str(out),
                           "--config", str(tmp_path / "study.toml")], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    records = [json.loads(line) for line in (out / "episodes.jsonl").read_text().splitlines()]
    assert len(records) == 4 and {r["domain"] for r in records} == {"human"}
    assert sorted(r["method"] for r in records) == ["goma", "goma", "single", "single"]
    assert all(r["steps"] == 100 and not r["success"] for r in records)
    rows = list(csv.DictReader(io.StringIO((out / "ratings.csv").read_text())))
    assert len(rows) == 4 and {r["participant"] for r in rows} == {"0", "1"}
    summary = json.loads((out / "summary.json").read_text())
    assert summary == admin_summary
    human = summary["domains"]["human"]
    assert human["methods"]["goma"]["episodes"] == 2
    # Standing still fails both ways: the pairs match, and as in `goma eval` there is no speedup
    # over a `single` that failed every run.
    assert human["methods"]["goma"]["speedup_mean"] is None
    assert human["tests"]["goma_vs_single"]["pairs"] == 2
    goma_position = {0: 1, 1: 0}  # participant -> position of its goma trial
    expected = sum(RATINGS[goma_position[p]]["useful"] for p in (0, 1)) / 2
    assert human["ratings"]["goma"]["useful"]["mean"] == expected
    assert human["ratings"]["goma"]["n"] == 2
    plotted = subprocess.run([str(GOMA), "plot", str(out)], capture_output=True, text=True, timeout=120)
    assert plotted.returncode == 0, plotted.stderr
    figure = (out / "fig3.svg").read_text()
    for title in ("Helpful", "Understands my goal", "Communication useful", "Communicates too much"):
        assert title in figure


def test_export_of_a_missing_database_is_a_clear_error(tmp_path: Path) -> None:
    done = subprocess.run([str(GOMA), "study", "export", "--db", str(tmp_path / "none.sqlite"), "--out",
                           str(tmp_path / "out")], capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and "no such study database" in done.stderr
    assert not (tmp_path / "none.sqlite").exists()


def model_answer(asked: str) -> str:
    """An OpenAI-compatible model on loopback (no real model runs here): English to symbolic
    from a table (else `none`), symbolic to English as `MODEL SAYS …`."""
    table = {"Anything new over there": "ask_info tomato", "Tell me a joke": "tell_joke now"}
    return table.get(asked, f"MODEL SAYS {asked}" if "_" in asked else "none")


@pytest.fixture
def model() -> Iterator[ChatServer]:
    m = ChatServer([], answer=model_answer)
    yield m
    m.close()


def start_with_model(tmp_path: Path, model: ChatServer) -> Tuple[StudyServer, str, str, str]:
    server = StudyServer.start(GOMA, tmp_path, [overcooked_part(["goma"], ["burger"])],
                               translator={"base_url": model.url, "model": "local"})
    token = server.new_participant()["token"]
    info = server.participant_get(token)
    assert server.participant_post(token, info["csrf"], "/consent", {})[0] == 204
    return server, token, info["csrf"], info["current"]


def test_a_model_translates_what_the_templates_do_not_and_its_nonsense_is_refused(
        tmp_path: Path, model: ChatServer) -> None:
    server, token, csrf, trial = start_with_model(tmp_path, model)
    with server:
        path = f"/trial/{trial}/chat"
        status, body = server.participant_post(token, csrf, path, {"text": "How far is your lettuce?"})
        assert status == 200 and body["understood"] == ["ask_info lettuce"]
        assert model.requests == [], "the templates understood it: no model call"
        # Not the templates' (no item, no question, no stage): the model's.
        status, body = server.participant_post(token, csrf, path, {"text": "Anything new over there"})
        assert status == 200 and body["understood"] == ["ask_info tomato"], body
        status, body = server.participant_post(token, csrf, path, {"text": "Tell me a joke"})
        assert status == 422 and body["error"].startswith("I did not understand"), body
        status, state = server.participant_post(token, csrf, f"/trial/{trial}/step", {"t": 0, "action": "stay"})
        assert status == 200
        said = [m["text"] for m in state["chat"] if m["from"] == "assistant"]
        assert said and all(s.startswith("MODEL SAYS share_info ") for s in said), state["chat"]


@pytest.mark.parametrize("args, says", [
    (["--admin-token", "short"], "the admin token must be 12 to 256 visible ASCII characters"),
    (["--admin-token", ""], "the admin token must be 12 to 256 visible ASCII characters"),
    (["--config", "{dir}/bad.toml"], "unknown domain `kitchen`"),
    (["--config", "{dir}/oracle.toml"], "method oracle"),
])
def test_a_server_that_cannot_serve_says_why_before_it_starts(tmp_path: Path, args: List[str], says: str) -> None:
    (tmp_path / "bad.toml").write_text('[[part]]\ndomain = "kitchen"\nmethods = ["goma"]\n')
    (tmp_path / "oracle.toml").write_text('[[part]]\ndomain = "household"\nmethods = ["goma", "oracle"]\n')
    db = tmp_path / "study.sqlite"
    argv = [str(GOMA), "serve", "--db", str(db), "--addr", "127.0.0.1:0"] + [a.format(dir=tmp_path) for a in args]
    done = subprocess.run(argv, capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and says in done.stderr, done.stderr
    assert "listening" not in done.stdout
