"""The documentation inside every FMU (fmu-pack/src/documentation.rs), FMI 2.0 and FMI 3.0.

Each FMU of a fresh `fmu-pack build` carries documentation/index.html and
documentation/licenses/LICENSE-MIT, LICENSE-APACHE (the repository's files, byte for byte);
the page's variable table lists exactly the variables of the FMU's own modelDescription.xml,
in its order, with the same value reference, causality, variability, initial, type, unit, min,
max, start and description; its equations section states the model's equations (text with an
'='); its step-size section gives the DefaultExperiment's stepSize; its
links resolve inside the archive.
"""

from __future__ import annotations

import html.parser
import pathlib
import posixpath
import xml.etree.ElementTree as ET
import zipfile

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
INDEX = "documentation/index.html"
LICENSES = {
    "documentation/licenses/LICENSE-MIT": "LICENSE-MIT",
    "documentation/licenses/LICENSE-APACHE": "LICENSE-APACHE",
}
COLUMNS = [
    "name",
    "valueReference",
    "causality",
    "variability",
    "initial",
    "type",
    "unit",
    "min",
    "max",
    "start",
    "description",
]
STANDARDS = pytest.mark.parametrize("folder", [".", "fmi3"], ids=["fmi2", "fmi3"])


class Page(html.parser.HTMLParser):
    """The rows of the table `variable-table` (cells as text), the h2 sections' text, the links."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.header: list[str] = []
        self.rows: list[list[str]] = []
        self.links: list[str] = []
        self.sections: dict[str, str] = {}
        self._table = False
        self._cell: list[str] | None = None
        self._row: list[str] | None = None
        self._section: str | None = None

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "table" and attrs.get("id") == "variable-table":
            self._table = True
        elif tag == "tr" and self._table:
            self._row = []
        elif tag in ("td", "th") and self._row is not None:
            self._cell = []
        elif tag == "a" and "href" in attrs:
            self.links.append(attrs["href"])
        elif tag == "h2":
            self._section = attrs.get("id")
            self.sections[self._section] = ""

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            self._row.append("".join(self._cell))
            self._cell = None
        elif tag == "tr" and self._row is not None:
            if self.header:
                self.rows.append(self._row)
            else:
                self.header = self._row
            self._row = None
        elif tag == "table":
            self._table = False

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)
        if self._section is not None:
            self.sections[self._section] += data


def description_rows(xml: bytes, version: str) -> list[list[str]]:
    """The variables of a modelDescription.xml as the page's columns."""
    root = ET.fromstring(xml)
    rows = []
    if version == "2.0":
        for sv in root.find("ModelVariables"):
            (typed,) = list(sv)
            rows.append(
                [
                    sv.get("name"),
                    sv.get("valueReference"),
                    sv.get("causality"),
                    sv.get("variability"),
                    sv.get("initial", ""),
                    typed.tag,
                    typed.get("unit", ""),
                    typed.get("min", ""),
                    typed.get("max", ""),
                    typed.get("start", ""),
                    sv.get("description", ""),
                ]
            )
    else:
        units = {t.get("name"): t.get("unit") for t in root.find("TypeDefinitions")}
        for v in root.find("ModelVariables"):
            rows.append(
                [
                    v.get("name"),
                    v.get("valueReference"),
                    v.get("causality"),
                    v.get("variability"),
                    v.get("initial", ""),
                    v.tag,
                    units.get(v.get("declaredType"), ""),
                    v.get("min", ""),
                    v.get("max", ""),
                    v.get("start", ""),
                    v.get("description", ""),
                ]
            )
    return rows


@STANDARDS
def test_every_fmu_carries_its_documentation(dist, fmu_name, folder):
    with zipfile.ZipFile(dist / folder / f"{fmu_name}.fmu") as z:
        names = z.namelist()
        assert INDEX in names
        for entry, source in LICENSES.items():
            assert z.read(entry) == (REPO / source).read_bytes(), entry
        xml = z.read("modelDescription.xml")
        page = Page()
        page.feed(z.read(INDEX).decode("utf-8"))
        page.close()
    root = ET.fromstring(xml)
    version = root.get("fmiVersion")

    assert page.header == COLUMNS
    expected = description_rows(xml, version)
    assert [r[0] for r in page.rows] == [r[0] for r in expected], "the variables, in the description's order"
    assert page.rows == expected

    assert {"model", "equations", "step-size", "variables", "license"} <= set(page.sections)
    step = root.find("DefaultExperiment").get("stepSize")
    assert f"stepSize {step} s" in page.sections["step-size"]
    assert "Zheng" in page.sections["model"]  # the paper
    # The model's equations: a heading and real text (every FMU's has an equation, an '=').
    equations = page.sections["equations"].strip()
    assert equations.startswith("Equations"), equations[:80]
    body = equations.removeprefix("Equations").strip()
    assert len(body) >= 60 and "=" in body, f"{fmu_name}: equations section without equations: {body!r}"
    for link in page.links:
        assert posixpath.normpath(posixpath.join("documentation", link)) in names, link
    assert len(page.links) == len(LICENSES)
