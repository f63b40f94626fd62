"""Every ```python block of docs/python.md runs, in order, in one namespace, from the
repository's top folder (the paths in the snippets are relative to it)."""

import os
import re

from conftest import SOURCE_DIR


def test_the_snippets_of_docs_python_md_run(capsys):
    text = (SOURCE_DIR / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert len(blocks) >= 6
    namespace = {}
    old = os.getcwd()
    os.chdir(SOURCE_DIR)
    try:
        for i, block in enumerate(blocks):
            exec(compile(block, f"docs/python.md block {i}", "exec"), namespace)
    finally:
        os.chdir(old)
    out = capsys.readouterr().out
    assert "BRL: a = -1 is outside the allowed range (0, inf)" in out
    assert "Brl(epsilon=30.0, a=0.5) {'epsilon': 30.0, 'a': 0.5}" in out
    assert namespace["run"].completed and namespace["sw"].completed
    assert namespace["tn"].feasible and namespace["tn"].result["metrics"]["tuned"]["u_max_abs"] <= 200
    assert abs(namespace["ctl"].state["u"]) == 0.0  # after reset()
