"""The README's and the guide's code blocks run as written.

Each Markdown file (README.md, then every chapter of docs/guide/src/) is one session: its shell
and Python blocks run in order in one scratch folder, so a later block may use what an earlier
one defined or wrote. The folder looks like the repository's root — a copy of `docs/` (commands
may write pictures there), the rest linked, `../shared` beside it when it exists — with `goma`
on the PATH. A TOML block whose first line is `# NAME.toml` is written there as that file when
reached. Rust blocks are doc tests of goma-envs (`crates/goma-envs/src/lib.rs` includes every
file that has one); a test here checks that none is left out. A block that cannot run here (a
server, a Ray cluster, the test command itself) has `<!-- not run here: WHY -->` on the line
above it.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Optional

import pytest

ROOT = Path(__file__).resolve().parents[2]
GUIDE = ROOT / "docs" / "guide" / "src"
DOCS = [ROOT / "README.md", *sorted(p for p in GUIDE.glob("*.md") if p.name != "SUMMARY.md")]
LABELS = {"sh", "python", "rust", "toml", "text", "json"}
NOT_RUN = re.compile(r"^<!-- not run here: (.+?) -->$")
SHARED = Path(os.environ["GOMA_SHARED"]) if os.environ.get("GOMA_SHARED") else ROOT.parent / "shared"
# Linked into the scratch root (read as they are); docs/ is copied instead, commands write there.
LINKED = ["crates", "python", "tools", "tests", "target", "Cargo.toml", "Cargo.lock", "pyproject.toml"]


@dataclass
class Block:
    path: Path
    line: int  # of the opening fence, from 1
    label: str
    code: str
    not_run: Optional[str]  # why, when marked

    @property
    def where(self) -> str:
        return f"{self.path.relative_to(ROOT)}:{self.line}"


def blocks(path: Path) -> List[Block]:
    """Every fenced block of `path`, in order."""
    found: List[Block] = []
    lines = path.read_text().split("\n")
    i = 0
    while i < len(lines):
        m = re.match(r"^```(\S*)\s*$", lines[i])
        if not m:
            i += 1
            continue
        start, label = i, m.group(1)
        j = i + 1
        while j < len(lines) and lines[j] != "```":
            j += 1
        assert j < len(lines), f"{path.relative_to(ROOT)}:{start + 1}: a block that is never closed"
        above = lines[start - 1] if start > 0 else ""
        marked = NOT_RUN.match(above)
        found.append(Block(path, start + 1, label, "\n".join(lines[start + 1 : j]) + "\n", marked.group(1) if marked else None))
        i = j + 1
    return found


def test_every_block_says_its_language() -> None:
    # A bare fence would be compiled as Rust by the doc tests, and tells a reader nothing.
    bad = [b.where for p in DOCS for b in blocks(p) if b.label not in LABELS]
    assert not bad, f"blocks without a known language ({', '.join(sorted(LABELS))}): {bad}"


def test_the_guide_lists_every_chapter_and_only_chapters_that_exist() -> None:
    summary = (GUIDE / "SUMMARY.md").read_text()
    listed = re.findall(r"\]\(([^)#]+\.md)\)", summary)
    assert sorted(listed) == sorted(p.name for p in DOCS[1:]), "SUMMARY.md and the chapter files differ"


def test_every_file_with_rust_blocks_is_a_doc_test_of_goma_envs() -> None:
    lib = (ROOT / "crates" / "goma-envs" / "src" / "lib.rs").read_text()
    included = set(re.findall(r'include_str!\("\.\./\.\./\.\./([^"]+)"\)', lib))
    with_rust = {str(p.relative_to(ROOT)) for p in DOCS if any(b.label == "rust" for b in blocks(p))}
    assert with_rust, "the README and the guide have Rust blocks"
    assert with_rust <= included, f"not doc-tested: {sorted(with_rust - included)}"


def test_the_relative_links_of_the_guide_lead_to_files() -> None:
    broken = []
    for p in DOCS:
        for target in re.findall(r"\]\(([^)\s]+)\)", p.read_text()):
            if re.match(r"^[a-z]+:", target) or target.startswith("#"):
                continue
            if not (p.parent / target.split("#", 1)[0]).exists():
                broken.append(f"{p.relative_to(ROOT)}: {target}")
    assert not broken, broken


def sandbox(tmp: Path, goma: Path) -> Dict[str, str]:
    """A scratch root like the repository's, `goma` on its PATH; the environment to run in."""
    root = tmp / "main"
    root.mkdir()
    shutil.copytree(ROOT / "docs", root / "docs", ignore=shutil.ignore_patterns("book"))
    for name in LINKED:
        if (ROOT / name).exists():
            (root / name).symlink_to(ROOT / name)
    if SHARED.is_dir():
        (tmp / "shared").symlink_to(SHARED.resolve())
    bin_dir = tmp / "bin"
    bin_dir.mkdir()
    (bin_dir / "goma").symlink_to(goma.resolve())
    env = dict(os.environ)
    # `python` and `pip` are this test's (the venv's); `goma sweep` runs the package with it.
    env["PATH"] = os.pathsep.join([str(bin_dir), str(Path(sys.executable).parent), env.get("PATH", "")])
    env["GOMA_PYTHON"] = sys.executable
    return env


def runs_something(path: Path) -> bool:
    return any(b.label in ("sh", "python") and b.not_run is None for b in blocks(path))


RUN = [p for p in DOCS if runs_something(p)]


def test_most_files_with_blocks_run_some() -> None:
    # Every file with a shell or Python block runs at least one, but two: the study's (a server and
    # its file) and the embedding chapter's (its one shell block is the example the test command
    # runs itself; its Rust blocks are doc tests).
    idle = [p.name for p in DOCS if not runs_something(p) and any(b.label in ("sh", "python") for b in blocks(p))]
    assert idle == ["embedding.md", "study.md"], idle


@pytest.mark.parametrize("doc", RUN, ids=[str(p.relative_to(ROOT)) for p in RUN])
def test_the_blocks_run_as_written(
    doc: Path, tmp_path: Path, goma_bin: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    runnable = [b for b in blocks(doc) if b.label in ("sh", "python", "toml")]
    env = sandbox(tmp_path, goma_bin)
    root = tmp_path / "main"
    monkeypatch.chdir(root)
    session: Dict[str, Any] = {"__name__": "docs"}
    without_shared = []
    for b in runnable:
        if b.not_run is not None:
            continue
        if "../shared" in b.code and not SHARED.is_dir():
            without_shared.append(b.where)
            continue
        if b.label == "toml":
            name = re.match(r"^# (\S+\.toml)\s*$", b.code.split("\n", 1)[0])
            if name:
                (root / name.group(1)).write_text(b.code)
        elif b.label == "python":
            try:
                exec(compile(b.code, b.where, "exec"), session)
            except Exception as e:  # noqa: BLE001 - the failing block is named below
                pytest.fail(f"{b.where}: the Python block fails: {type(e).__name__}: {e}")
        else:
            done = subprocess.run(
                ["bash", "-euo", "pipefail", "-c", b.code], cwd=root, env=env, capture_output=True, text=True
            )
            if done.returncode != 0:
                pytest.fail(
                    f"{b.where}: the shell block exits {done.returncode}\n--- stdout\n{done.stdout[-3000:]}"
                    f"\n--- stderr\n{done.stderr[-3000:]}"
                )
    if without_shared:
        pytest.skip(f"no {SHARED}: blocks not run: {', '.join(without_shared)}")
