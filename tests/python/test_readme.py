"""The README's Python snippets run as written, in order, in one session (a later block may use
what an earlier one defined), in a fresh folder (the files they write land there)."""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any, Dict, List, Tuple

import pytest

README = Path(__file__).parents[2] / "README.md"


def python_blocks(text: str) -> List[Tuple[int, str]]:
    """Every fenced ```python block of `text` with the line it starts on."""
    blocks = []
    for m in re.finditer(r"^```python\n(.*?)^```", text, flags=re.S | re.M):
        blocks.append((text.count("\n", 0, m.start()) + 2, m.group(1)))
    return blocks


def test_the_readme_has_python_snippets() -> None:
    assert len(python_blocks(README.read_text())) >= 4


def test_every_python_snippet_of_the_readme_runs_as_written(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    session: Dict[str, Any] = {"__name__": "readme"}
    for line, code in python_blocks(README.read_text()):
        try:
            exec(compile(code, f"README.md:{line}", "exec"), session)
        except Exception as e:  # noqa: BLE001 - the failing snippet is named below
            pytest.fail(f"README.md:{line}: the snippet fails: {type(e).__name__}: {e}")
    assert any(p.suffix in (".svg", ".gif", ".png") for p in Path(os.getcwd()).iterdir())
