"""Pictures from Python: the same figures and episode GIFs as `goma plot` and `goma render`."""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path
from typing import Any, Dict, List, Tuple

import pytest

import goma

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
GOMA, NO_COMM, SINGLE = "#D55E00", "#56B4E9", "#F0E442"


@pytest.fixture(scope="module")
def result() -> Dict[str, Any]:
    """A tiny evaluation: the four recipes, one run, three methods."""
    return goma.evaluate("overcooked", ["single", "no-comm", "goma"], runs=1, jobs=1)


def bars(svg: str, fill: str) -> int:
    """Bars of one colour: plotters writes each as one `<rect ... fill=C` line."""
    return sum(1 for line in svg.splitlines() if line.startswith("<rect") and f'fill="{fill}"' in line)


def test_plot_of_an_evaluation_draws_one_bar_per_method_per_panel(result: Dict[str, Any], tmp_path: Path) -> None:
    svg_path = goma.plot(result, tmp_path / "fig3.svg")
    assert svg_path == tmp_path / "fig3.svg"
    svg = svg_path.read_text()
    # Overcooked: speedup (single's own speedup is not drawn), cost and coldness panels.
    assert (bars(svg, GOMA), bars(svg, NO_COMM), bars(svg, SINGLE)) == (3, 3, 2)
    for text in ("overcooked: speedup", "total cost (steps + utterances + coldness)", "p&lt;0.001"):
        assert text in svg
    # The summary itself draws the same picture.
    assert goma.plot(result["summary"], tmp_path / "same.svg").read_text() == svg
    png = goma.plot(result, tmp_path / "fig3.png").read_bytes()
    assert png.startswith(PNG_SIGNATURE)


def test_plot_of_a_folder_is_the_picture_goma_plot_draws(
    result: Dict[str, Any], goma_bin: Path, tmp_path: Path
) -> None:
    (tmp_path / "summary.json").write_text(json.dumps(result["summary"]))
    out = subprocess.run(
        [str(goma_bin), "plot", str(tmp_path), "--out", str(tmp_path / "cli.svg")], capture_output=True, text=True
    )
    assert out.returncode == 0, out.stderr
    written = goma.plot(str(tmp_path), tmp_path / "py.svg")
    assert written == tmp_path / "py.svg"
    assert written.read_text() == (tmp_path / "cli.svg").read_text()


def test_bad_pictures_raise_picture_error_naming_what_was_wrong(result: Dict[str, Any], tmp_path: Path) -> None:
    with pytest.raises(goma.PictureError, match="no summary.json"):
        goma.plot(tmp_path, tmp_path / "f.svg")
    with pytest.raises(goma.PictureError, match="no such folder"):
        goma.plot(tmp_path / "missing", tmp_path / "f.svg")
    with pytest.raises(goma.PictureError, match=r"f\.gif: unknown picture format \(give a \.svg or \.png file\)"):
        goma.plot(result, tmp_path / "f.gif")
    with pytest.raises(goma.PictureError, match="summary: malformed: missing field `domains`"):
        goma.plot({"records": []}, tmp_path / "f.svg")
    with pytest.raises(goma.PictureError, match=r"x\.jpg: unknown picture format \(give a \.gif or \.png file\)"):
        goma.render_episode("overcooked", out=tmp_path / "x.jpg")
    with pytest.raises(goma.PictureError, match=r"x\.gif: unknown picture format \(give a \.svg or \.png file\)"):
        goma.render_episode("household", out=tmp_path / "x.gif")
    with pytest.raises(goma.PictureError, match="no method to draw"):
        goma.render_episode("household", [], out=tmp_path / "x.png")
    with pytest.raises(goma.SettingsError, match="unknown overcooked method `shout`"):
        goma.render_episode("overcooked", "shout", out=tmp_path / "x.png")
    assert issubclass(goma.PictureError, goma.GomaError)
    assert list(tmp_path.iterdir()) == []


def gif_frames(data: bytes) -> Tuple[int, List[str]]:
    """The image frames and comments of a GIF, read by walking its blocks."""
    assert data[:6] == b"GIF89a"
    i = 13
    if data[10] & 0x80:
        i += 3 << ((data[10] & 7) + 1)

    def skip(i: int) -> int:
        while data[i]:
            i += 1 + data[i]
        return i + 1

    frames, comments = 0, []
    while data[i] != 0x3B:
        if data[i] == 0x21 and data[i + 1] == 0xFE:
            end = skip(i + 2)
            comments.append(data[i + 3 : end - 1].decode())
            i = end
        elif data[i] == 0x21:
            i = skip(i + 2)
        else:
            assert data[i] == 0x2C, f"unexpected block {data[i]:#x} at {i}"
            frames += 1
            i = skip(i + 11)
    return frames, comments


def test_render_episode_draws_the_episode_run_episode_plays(tmp_path: Path) -> None:
    args: Dict[str, Any] = {"scenario": "ramen", "run": 1, "seed": 3, "dawdle": 0.2}
    drawn = goma.render_episode("overcooked", "heur-comm", out=tmp_path / "ramen.gif", **args)
    record = goma.run_episode("overcooked", "heur-comm", **args)
    assert drawn["records"] == [record]
    assert drawn["path"] == tmp_path / "ramen.gif"
    frames, comments = gif_frames(drawn["path"].read_bytes())
    assert frames == drawn["frames"] == record["steps"] + 1
    assert comments[0] == "start" and len(comments) == frames
    assert any("assistant: share_info" in c for c in comments), comments
    png = goma.render_episode("overcooked", "heur-comm", out=tmp_path / "ramen.png", **args)
    assert png["frames"] == 1 and png["path"].read_bytes().startswith(PNG_SIGNATURE)


def test_household_render_draws_each_method_side_by_side(tmp_path: Path) -> None:
    scenario = goma.builtin_scenarios("household")[4]
    drawn = goma.render_episode("household", ["no-comm", "goma"], scenario=scenario, out=tmp_path / "plan.svg")
    records = [goma.run_episode("household", m, scenario=scenario) for m in ("no-comm", "goma")]
    assert drawn["records"] == records and drawn["frames"] == 1
    svg = drawn["path"].read_text()
    for r in records:
        assert f"{r['method']} — {r['steps']} steps" in svg
    for room in ("kitchen", "livingroom", "bedroom", "bathroom"):
        labels = len(re.findall(rf">\s*{room}\s*</text>", svg))
        assert labels >= 2 and labels % 2 == 0, room  # each room named on both plans
    png = goma.render_episode("household", "goma", scenario=scenario, out=tmp_path / "plan.png")
    assert png["path"].read_bytes().startswith(PNG_SIGNATURE)


def test_an_episode_without_geometry_is_an_episode_error_and_writes_nothing(tmp_path: Path) -> None:
    exported = json.loads((Path(__file__).parents[2] / "crates/goma-envs/tests/data/tiny_kitchen.json").read_text())
    for node in exported["init_graph"]["nodes"]:
        node.pop("bounding_box", None)
    episode = tmp_path / "flat.json"
    episode.write_text(json.dumps(exported))
    with pytest.raises(goma.EpisodeError, match="no geometry to draw a floor plan from"):
        goma.render_episode("household", path=episode, out=tmp_path / "flat.png")
    assert not (tmp_path / "flat.png").exists()
