"""`screwlab progress`: the table, --csv FILE, --forget NAME (asking first unless --yes); learner names with
control characters never reach the terminal raw, and names that look like formulas are quoted in the CSV."""

from __future__ import annotations

import csv
import io
import subprocess
import sys

import pytest

from screwlab import cli
from screwlab.lessons import catalog
from screwlab.records import FILE_NAME, Records

EVIL = "Eve\x1b]0;pwned\x07"
FORMULA = "=HYPERLINK(1)"


@pytest.fixture
def data(tmp_path):
    r = Records(tmp_path / FILE_NAME, out=io.StringIO())
    ada, _ = r.sign_in(r.for_browser("a" * 30), "Ada")
    for answer, right in (("0.1", False), ("0.5", True)):
        r.record_answer(ada, "pitch", "pitch", answer, {}, right)
    r.record_answer(ada, "pitch", "split", "(1,2,3)", {}, True)
    r.record_reveal(ada, "pitch", "advance", "hint")
    r.record_reveal(ada, "pitch", "advance", "solution")
    r.record_answer(ada, "twists", "hinge", "x", {}, False)
    eve, _ = r.sign_in(r.for_browser("e" * 30), EVIL)
    r.record_answer(eve, "twists", "hinge", "y", {}, True)
    r.sign_in(r.for_browser("f" * 30), FORMULA)  # a name, no work yet
    anon = r.for_browser("n" * 30)  # an unnamed browser learner that did something
    r.record_answer(anon, "pitch", "pitch", "0.5", {}, True)
    r.for_browser("z" * 30)  # and one that did nothing: not listed
    r.close()
    return tmp_path, {"ada": ada, "eve": eve, "anon": anon}


def run(capsys, *args):
    code = cli.main(["progress", *args])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_the_table_lists_each_learner_and_lesson(data, capsys):
    folder, who = data
    code, out, _ = run(capsys, "--data-dir", str(folder))
    assert code == 0 and str(folder / FILE_NAME) in out
    lines = out.splitlines()
    header = next(i for i, line in enumerate(lines) if line.startswith("learner"))
    body = lines[header + 2 :]
    pitch = f"3. {catalog.get('pitch').title}"
    twists = f"2. {catalog.get('twists').title}"
    ada = [line.split() for line in body if line.startswith("Ada ")]
    assert len(ada) == 2
    rows = {" ".join(r[1:-2]): r for r in ada}  # (the last two cells: the date and the time)
    assert f"{twists} 0 3 1 0 0 0" in rows
    n_pitch = len(catalog.get("pitch").exercises)
    which = [i + 1 for i, e in enumerate(catalog.get("pitch").exercises) if e.key in ("pitch", "split")]
    assert f"{pitch} 2 {n_pitch} {' '.join(map(str, which))} 3 2 1 1" in rows
    assert "\x1b" not in out and "\x07" not in out and "Eve\\x1b]0;pwned\\x07" in out
    assert any(line.startswith(FORMULA) and "(nothing yet)" in line for line in body)
    assert any(line.startswith("#" + who["anon"].id[:6]) for line in body)
    assert len(body) == 5  # Ada ×2, Eve, the formula name, the unnamed learner with work


def test_csv_writes_the_same_rows(data, capsys, tmp_path):
    folder, who = data
    target = tmp_path / "out.csv"
    code, out, _ = run(capsys, "--data-dir", str(folder), "--csv", str(target))
    assert code == 0 and "5 rows" in out
    with open(target, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 5
    ada_pitch = next(r for r in rows if r["learner"] == "Ada" and r["lesson_id"] == "pitch")
    assert (ada_pitch["solved"], ada_pitch["attempts"], ada_pitch["right"]) == ("2", "3", "2")
    assert (ada_pitch["hints"], ada_pitch["solutions"], ada_pitch["learner_id"]) == ("1", "1", who["ada"].id)
    assert any(r["learner"] == EVIL for r in rows)  # the CSV keeps the name as it is
    assert any(r["learner"] == "'" + FORMULA for r in rows)  # but a spreadsheet will not run it
    code, _, err = run(capsys, "--data-dir", str(folder), "--csv", str(tmp_path / "no" / "such" / "dir.csv"))
    assert code == 1 and "cannot write" in err


def test_forget_asks_first_unless_yes(data, capsys, monkeypatch):
    folder, who = data
    answers = iter(["no", "yes"])
    monkeypatch.setattr("builtins.input", lambda prompt: next(answers))
    code, out, _ = run(capsys, "--data-dir", str(folder), "--forget", "ada")
    assert code == 1 and "nothing deleted" in out
    assert Records(folder / FILE_NAME).find("Ada") is not None
    code, out, _ = run(capsys, "--data-dir", str(folder), "--forget", "ada")
    assert code == 0 and "deleted the records of Ada (4 checked answers)" in out
    r = Records(folder / FILE_NAME)
    assert r.find("Ada") is None and r.answers(who["ada"]) == [] and r.find(EVIL) is not None
    r.close()
    monkeypatch.setattr("builtins.input", lambda prompt: pytest.fail("asked despite --yes"))
    code, out, _ = run(capsys, "--data-dir", str(folder), "--forget", "#" + who["anon"].id[:6], "--yes")
    assert code == 0 and Records(folder / FILE_NAME).learner(who["anon"].id) is None
    code, _, err = run(capsys, "--data-dir", str(folder), "--forget", "Nobody", "--yes")
    assert code == 2 and "no learner Nobody" in err


def test_forget_without_a_terminal_deletes_nothing(data):
    folder, _ = data
    proc = subprocess.run(
        [sys.executable, "-m", "screwlab", "progress", "--data-dir", str(folder), "--forget", "Ada"],
        stdin=subprocess.DEVNULL,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 1 and "nothing deleted" in proc.stdout
    assert Records(folder / FILE_NAME).find("Ada") is not None


def test_an_empty_data_directory_says_so(tmp_path, capsys):
    code, out, _ = run(capsys, "--data-dir", str(tmp_path / "fresh"))
    assert code == 0 and "No learner" in out
