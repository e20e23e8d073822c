"""Published results are outputs (issue 30 item 3): every page of docs/results/ is what
the bench command it names writes from its stored runs, byte for byte, or is marked as
measured once, with its commit.

Each regenerable page names its command ("Reproduce with `...`"); the test runs that
command's bench on the stored JSON (`--replay FILE --render-to DIR`, `--from FILE`) into
a scratch folder and compares the page.
"""

from __future__ import annotations

import re
import shlex
from collections.abc import Callable, Sequence
from pathlib import Path

import pytest

from bench import complex as chapter7
from bench import mcm_loss, mtrp, mtrp_complete, system_speed, tsp_routes, user_missions

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "docs" / "results"

MEASURED_ONCE = {
    "deploy/deploy.md": "e2fc69f",
    "deploy/seeds/deploy.md": "86c8da8",
    "grid300/mtrp.md": "f719f4e",
    "mtrp_history.md": "e957ac8",
}
"""Pages no command writes from stored runs, and a commit each must name."""

COMMAND = re.compile(r"^Reproduce(?: with|:) `(python (?:-m bench\.|bench/)(\w+)(?:\.py)? [^`]*)`")

Bench = Callable[[Sequence[str] | None], int]
BENCHES: dict[str, Bench] = {
    "mtrp": mtrp.main,
    "mcm_loss": mcm_loss.main,
    "mtrp_complete": mtrp_complete.main,
    "complex": chapter7.main,
    "system_speed": system_speed.main,
    "tsp_routes": tsp_routes.main,
}


def pages() -> list[str]:
    """Every markdown page of docs/results/, relative to it."""
    return sorted(str(p.relative_to(RESULTS)) for p in RESULTS.rglob("*.md"))


def command_of(page: Path) -> tuple[str, list[str]]:
    """The bench and the arguments of the command the page names."""
    for line in page.read_text(encoding="utf-8").splitlines()[:6]:
        found = COMMAND.match(line)
        if found:
            return found.group(2), shlex.split(found.group(1))[2:]
    raise AssertionError(f"{page}: names no `Reproduce with` command in its first lines")


def option(args: list[str], name: str) -> str:
    """The value of `name` in `args`."""
    assert name in args, f"the command has no {name}: {shlex.join(args)}"
    return args[args.index(name) + 1]


def regenerate(page: str, scratch: Path) -> Path:
    """Write `page` again from its stored runs into `scratch`; return the new file."""
    bench, args = command_of(RESULTS / page)
    if bench == "user_missions":
        out = scratch / "user_missions.md"
        stored = RESULTS / "user_missions.json"
        assert user_missions.main(["--from", str(stored), "--md", str(out)]) == 0
        return out
    stored = ROOT / option(args, "--json")
    code = BENCHES[bench]([*args, "--replay", str(stored), "--render-to", str(scratch)])
    assert code == 0, f"{page}: the bench exited {code}"
    return scratch / Path(page).name


@pytest.mark.parametrize("page", [p for p in pages() if p not in MEASURED_ONCE])
def test_a_published_page_is_what_its_command_writes_from_its_stored_runs(
    page: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(ROOT)  # the commands name their files from the checkout's root
    written = regenerate(page, tmp_path)
    capsys.readouterr()
    published = (RESULTS / page).read_bytes()
    assert written.read_bytes() == published, (
        f"docs/results/{page} is not what its command writes from its stored runs; "
        f"run the command with --replay (or --from) and commit the page"
    )


@pytest.mark.parametrize("page", sorted(MEASURED_ONCE))
def test_a_page_no_command_regenerates_says_it_was_measured_once(page: str) -> None:
    text = (RESULTS / page).read_text(encoding="utf-8")
    head = "\n".join(text.splitlines()[:12])
    assert "measured once" in head.lower() and MEASURED_ONCE[page] in head


def test_every_page_is_regenerated_or_marked() -> None:
    """A new page must either name its command or join MEASURED_ONCE."""
    for page in pages():
        if page not in MEASURED_ONCE:
            bench, _ = command_of(RESULTS / page)
            assert bench in {*BENCHES, "user_missions"}, f"{page}: no render path for {bench}"
    assert set(MEASURED_ONCE) <= set(pages())
