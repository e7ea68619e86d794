"""Every reference a user can read resolves inside the repository: README.md, docs/, the comments of the shipped
scenarios and the field descriptions of the schema name only files that exist, define every [R#]/[A#] tag and
every "§" section they cite in docs/model.md, and never point at the project's private specification."""

import re
from pathlib import Path

import pytest

from cablebot_cli.scenario import scenario_json_schema

REPOSITORY = Path(__file__).resolve().parents[1]
MODEL = REPOSITORY / "docs" / "model.md"
TOP_LEVEL = ("scenarios/", "docs/", "cablebot_cli/", "tests/", "benchmarks/", "results/reference/")
FORBIDDEN = ("MODEL.md", "DESIGN.md", "../shared", "/work/shared")


def scenario_comments(path: Path) -> str:
    return "\n".join(line for line in path.read_text(encoding="utf-8").splitlines() if line.lstrip().startswith("#"))


def schema_descriptions() -> str:
    found: list[str] = []

    def walk(node):
        if isinstance(node, dict):
            for key, value in node.items():
                if key == "description" and isinstance(value, str):
                    found.append(value)
                else:
                    walk(value)
        elif isinstance(node, list):
            for item in node:
                walk(item)

    walk(scenario_json_schema())
    return "\n".join(found)


def user_texts() -> dict[str, str]:
    texts = {"README.md": (REPOSITORY / "README.md").read_text(encoding="utf-8")}
    for path in sorted((REPOSITORY / "docs").glob("*.md")):
        texts[f"docs/{path.name}"] = path.read_text(encoding="utf-8")
    for path in sorted((REPOSITORY / "scenarios").glob("*.yaml")):
        texts[f"scenarios/{path.name} (comments)"] = scenario_comments(path)
    texts["schema descriptions"] = schema_descriptions()
    return texts


TEXTS = user_texts()
MODEL_TEXT = MODEL.read_text(encoding="utf-8")
SECTIONS = set(re.findall(r"^#{2,3} §(\d+(?:\.\d+)?) ", MODEL_TEXT, flags=re.MULTILINE))
TAGS = set(re.findall(r"\*\*\[([RA]\d+)\]", MODEL_TEXT))  # a tag is defined where it opens a bold span
CHECKS = {int(number) for number in re.findall(r"^\| (\d+) \|", MODEL_TEXT.split("## §7", 1)[1].split("## §8")[0], flags=re.MULTILINE)}
ITEMS = {int(number) for number in re.findall(r"^(\d+)\. ", MODEL_TEXT.split("## §8", 1)[1], flags=re.MULTILINE)}


def test_the_model_notes_define_what_they_are_cited_for():
    assert {"1.1", "1.2", "1.3", "1.4", "1.5", "2", "3", "4.1", "4.2", "5", "6", "7", "8"} <= SECTIONS
    assert {"9", "10", "11", "12", "13"} <= SECTIONS
    assert {f"R{number}" for number in range(1, 11)} | {"A1", "A2"} <= TAGS
    assert CHECKS == set(range(1, 24)) and ITEMS == set(range(1, 10))


@pytest.mark.parametrize("name", sorted(TEXTS))
def test_no_reference_to_the_private_specification(name):
    for forbidden in FORBIDDEN:
        assert forbidden not in TEXTS[name], f"{name} mentions {forbidden}"


@pytest.mark.parametrize("name", sorted(TEXTS))
def test_every_file_path_exists(name):
    text = TEXTS[name]
    links = re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", text)
    quoted = [
        path for path in re.findall(r"`([A-Za-z0-9_./-]+)`", text)
        if path.startswith(TOP_LEVEL) or path in ("README.md",)
    ]
    base = REPOSITORY / "docs" if name.startswith("docs/") else REPOSITORY
    for path in links:
        if not path.startswith(("http://", "https://")):
            assert (base / path).exists(), f"{name}: link to {path}, which the repository does not have"
    for path in quoted:
        assert (REPOSITORY / path).exists(), f"{name}: `{path}` does not exist in the repository"


@pytest.mark.parametrize("name", sorted(TEXTS))
def test_every_tag_is_defined_in_the_model_notes(name):
    for tag in re.findall(r"\[([RA]\d+)\]", TEXTS[name]):
        assert tag in TAGS, f"{name}: [{tag}] is not defined in docs/model.md"
    for first, last in re.findall(r"\[([RA]\d+)\]–\[([RA]\d+)\]", TEXTS[name]):
        assert first in TAGS and last in TAGS


@pytest.mark.parametrize("name", sorted(TEXTS))
def test_every_section_reference_is_a_section_of_the_model_notes(name):
    text = TEXTS[name]
    for match in re.finditer(r"§(\d+(?:\.\d+)?)(?:–(\d+(?:\.\d+)?))?(?: (check|item) (\d+))?", text):
        before = text[max(0, match.start() - 10) : match.start()]
        assert "paper" not in before, f"{name}: '{match.group()}' reads as the paper's section; write 'Section N'"
        for section in filter(None, (match.group(1), match.group(2))):
            assert section in SECTIONS, f"{name}: §{section} is not a section of docs/model.md"
        if match.group(3) == "check":
            assert match.group(1) == "7" and int(match.group(4)) in CHECKS, f"{name}: {match.group()}"
        if match.group(3) == "item":
            assert match.group(1) == "8" and int(match.group(4)) in ITEMS, f"{name}: {match.group()}"
    for number in re.findall(r"(?<!§7 )(?<!§7, )\bcheck (\d+)\b", text):
        assert int(number) in CHECKS, f"{name}: check {number} is not a check of docs/model.md §7"


def test_the_readme_anchors_exist():
    readme = TEXTS["README.md"]
    headings = {
        re.sub(r"[^a-z0-9 -]", "", heading.strip().lower()).replace(" ", "-")
        for heading in re.findall(r"^#+ (.+)$", readme, flags=re.MULTILINE)
    }
    for anchor in re.findall(r"\]\(#([^)]+)\)", readme):
        assert anchor in headings, f"README.md: link to #{anchor}, which is no heading"
