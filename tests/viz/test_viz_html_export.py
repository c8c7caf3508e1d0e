"""The static HTML export: self-contained, written atomically, its path checked."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import viz_cases as cases  # tests/viz/viz_cases.py

import synergy_kin as sk
from synergy_kin import viz
from synergy_kin.errors import OutputError


@pytest.fixture(scope="module")
def hands() -> tuple[sk.Hand, sk.Hand]:
    return cases.hands()


@pytest.fixture(scope="module")
def traj() -> sk.Trajectory:
    return cases.trajectory()


@pytest.fixture(scope="module")
def html_file(tmp_path_factory, traj, hands) -> Path:
    human, robot = hands
    return viz.export_html(traj, human, robot, tmp_path_factory.mktemp("html") / "scene.html")


def test_export_html_is_self_contained(html_file, tmp_path_factory):
    text = html_file.read_text(encoding="utf-8")
    assert text.lstrip().lower().startswith("<!doctype html>")
    assert "<title>synergy_kin: paradigmatic -&gt; allegro_right (ellipsoid)</title>" in text
    # No external script, stylesheet, image or fetch: everything is inline or a data: URL.
    assert not re.search(r"<script[^>]*\bsrc\s*=", text, re.I)
    assert not re.search(r"<link\b", text, re.I)
    assert not re.search(r"""\b(?:src|href)\s*=\s*["']?\s*(?:https?:)?//""", text, re.I)
    assert not re.search(r"""url\(\s*["']?\s*(?:https?:)?//""", text, re.I)
    assert not re.search(r"""fetch\(\s*["'](?!data:)""", text)
    # The only absolute http(s) URLs are XML namespace names in the bundled viewer code.
    urls = set(re.findall(r"https?://[^\s\"'()<>]+", text))
    assert urls <= {"http://www.w3.org/1999/xhtml"}, urls
    assert text.count('fetch("data:application/octet-binary;base64,') > 100
    # Written atomically: only the file itself in its directory.
    assert [p.name for p in html_file.parent.iterdir()] == ["scene.html"]


def test_export_html_replaces_and_checks_its_path(traj, hands, tmp_path):
    human, robot = hands
    out = tmp_path / "view.html"
    out.write_text(cases.EARLIER_VIEW)
    viz.export_html(traj, human, robot, out, max_frames=10)  # an earlier view: replaced
    assert out.read_text(encoding="utf-8") != cases.EARLIER_VIEW
    assert f'<meta name="generator" content="synergy_kin {sk.__version__}">' in out.read_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["view.html"]
    mine = tmp_path / "mine.html"
    mine.write_text("<html>the user's page</html>")
    with pytest.raises(OutputError, match="not one synergy_kin wrote"):
        viz.export_html(traj, human, robot, mine, max_frames=10)
    assert mine.read_text() == "<html>the user's page</html>"
    viz.export_html(traj, human, robot, mine, max_frames=10, force=True)
    assert viz.html_export.HTML_VIEW.recognise(mine)
    mine.unlink()
    viz.export_html(traj, human, robot, tmp_path / "new" / "view.html", max_frames=10)
    assert (tmp_path / "new" / "view.html").is_file()  # missing parents are created
    (tmp_path / "plain").write_text("a file, not a directory")
    with pytest.raises(OutputError, match="plain' is a file"):
        viz.export_html(traj, human, robot, tmp_path / "plain" / "view.html")
    with pytest.raises(OutputError, match="is a directory"):
        viz.export_html(traj, human, robot, tmp_path)
