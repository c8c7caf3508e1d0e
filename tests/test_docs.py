"""The pages of ``docs/`` stay true: their examples run as written, every results table names the
command that regenerates it (a command that exists, with options it takes), and every relative
link of the README and of the pages reaches a file and, for ``#anchor``, a heading there.

A page's fenced blocks run in order in one folder, as a reader would type them: a ```toml block
is written to the file its first line names (``# NAME.toml``), a ```python block runs as a script,
the ``synergy-kin`` lines of a ```sh block run as commands (as the README's, through
``test_readme._run_commands``). A ```console block is a transcript for other machines (a
cluster's nodes), shown and not run: each of its lines starts with such a machine's prompt.
"""

from __future__ import annotations

import json
import re
import shlex
from pathlib import Path

import pytest
from conftest import ROOT, SHARED
from test_readme import README, _run_commands, command_lines, fenced_blocks

DOCS = ROOT / "docs"
PAGES = sorted(DOCS.glob("*.md"))
RUNNABLE = ("python", "sh", "toml")


def runnable_pages() -> list[Path]:
    return [p for p in PAGES if any(lang in RUNNABLE for lang, _ in fenced_blocks(p))]


def _pads(work: Path) -> None:
    robot = json.loads((work / "pads_run" / "mapping.json").read_text())["robot"]
    assert robot["name"] == "allegro_pads"
    assert robot["points"] == ["link_15.0_tip", "index_pad", "link_7.0_tip", "link_11.0_tip"]


def _grasp_box(work: Path) -> None:
    grasp = json.loads((work / "grasp_box" / "grasp.json").read_text())
    assert len(grasp["q"]) == 16 and grasp["contacts"]["n"] >= 1
    # as the page says: at the default pose the Allegro's thumb misses, so no force closure
    assert not grasp["touched"]["link_15.0_tip"] and not grasp["force_closure"]


#: What each page's examples leave in their folder, checked after they ran.
OUTPUTS = {
    "hands.md": _pads,
    "grasp.md": _grasp_box,
}


def test_every_page_is_in_the_index_and_the_readme_links_the_index():
    index = (DOCS / "README.md").read_text()
    for page in PAGES:
        if page.name != "README.md":
            assert f"]({page.name})" in index, page.name
    assert "](docs/README.md)" in README.read_text()


def test_pages_hold_only_blocks_the_tests_run_or_transcripts_of_other_machines():
    for page in [README, *PAGES]:
        for lang, text in fenced_blocks(page):
            assert lang in (*RUNNABLE, "console"), f"{page.name}: a ```{lang} block"
            if lang == "console":
                for line in text.splitlines():
                    assert re.match(r"(\w+\$ |\s)", line), f"{page.name}: {line}"
            if lang == "toml":
                assert re.match(r"# [\w.-]+\.toml\n", text), f"{page.name}: name the file"
            if lang == "python":
                assert "../shared" not in text, f"{page.name}: a user has no ../shared"


@pytest.mark.parametrize("page", runnable_pages(), ids=lambda p: p.name)
def test_page_examples_run(page, tmp_path, monkeypatch):
    """The page's blocks in order, in one folder; lines naming ../shared run where it is."""
    work = tmp_path / "work"
    work.mkdir()
    if SHARED.is_dir():
        (tmp_path / "shared").symlink_to(SHARED)  # ../shared from the work folder
    monkeypatch.chdir(work)
    for lang, text in fenced_blocks(page):
        if lang == "toml":
            name = text.split("\n", 1)[0].removeprefix("# ").strip()
            (work / name).write_text(text)
        elif lang == "python":
            exec(compile(text, page.name, "exec"), {"__name__": "__main__"})
        elif lang == "sh":
            lines = [ln for ln in command_lines(text) if SHARED.is_dir() or "../shared" not in ln]
            _run_commands("\n".join(lines), work)
    if any(lang == "sh" for lang, _ in fenced_blocks(page)):
        OUTPUTS[page.name](work)  # a page whose commands write files has them checked


def test_every_page_with_commands_has_its_outputs_checked():
    with_commands = {p.name for p in PAGES if any(lang == "sh" for lang, _ in fenced_blocks(p))}
    assert with_commands == set(OUTPUTS)


def _sections(text: str) -> list[str]:
    """The text under each heading (the heading included)."""
    return re.split(r"^(?=#{1,6} )", text, flags=re.M)


def _check_command(command: str) -> None:
    """A command a page says regenerates its results: a script that exists and takes each option
    named, or a ``synergy-kin`` command line its parser accepts."""
    from synergy_kin.cli import build_parser

    argv = shlex.split(command)
    if argv[0] == "python":
        script = ROOT / argv[1]
        assert script.is_file(), command
        source = script.read_text()
        for option in (a for a in argv[2:] if a.startswith("--")):
            assert f'"{option}"' in source, f"{command}: {option} is not an option of {argv[1]}"
    else:
        assert argv[0] == "synergy-kin", command
        try:
            build_parser().parse_args(argv[1:])
        except SystemExit as exc:
            raise AssertionError(f"{command}: the command line does not take it") from exc


def _regenerating_commands(section: str) -> list[str]:
    """The commands a section's "Regenerated by ..." sentences name."""
    flat = " ".join(section.split())
    said = re.findall(r"Regenerated by (.*?)\.(?:\s|$)", flat)  # each to its sentence's end
    return [c for s in said for c in re.findall(r"`((?:python|synergy-kin) [^`]+)`", s)]


def test_every_results_table_names_the_command_that_regenerates_it():
    tables = commands = 0
    for page in PAGES:
        for section in _sections(page.read_text()):
            named = _regenerating_commands(section)
            for command in named:
                _check_command(command)
            commands += len(named)
            if page.name == "hands.md" or not re.search(r"^\|---", section, flags=re.M):
                continue  # no table, or the built-in hands: a reference table, not a result
            tables += 1
            head = section.split("\n", 1)[0]
            assert named, f"{page.name}, {head}: a table without its command"
    assert tables >= 5 and commands >= tables


def _slug(heading: str) -> str:
    """GitHub's anchor of a heading."""
    text = re.sub(r"[`*_]", "", heading.strip().lower())
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def _anchors(path: Path) -> set[str]:
    text = re.sub(r"^```.*?^```", "", path.read_text(), flags=re.S | re.M)
    return {_slug(h) for h in re.findall(r"^#{1,6} (.+)$", text, flags=re.M)}


def test_every_relative_link_reaches_a_file_and_its_heading():
    links = 0
    for page in [README, *PAGES]:
        text = re.sub(r"^```.*?^```", "", page.read_text(), flags=re.S | re.M)
        text = re.sub(r"`[^`]*`", "", text)  # code spans hold no links
        for target in re.findall(r"\]\(([^)\s]+)\)", text):
            if re.match(r"\w+://|mailto:", target):
                continue
            links += 1
            path, _, anchor = target.partition("#")
            file = (page.parent / path).resolve() if path else page
            assert file.exists(), f"{page.name}: {target}"
            if anchor:
                assert anchor in _anchors(file), f"{page.name}: {target}: no such heading"
    assert links >= 20
