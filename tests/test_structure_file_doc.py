"""docs/structure-file.md documents every key the loader accepts, and its examples run.

The accepted keys come from the readers themselves (``cmsgen.model.keys.ACCEPTED_KEYS``, built
from each reader's own key constant), so a key added to a reader and not to the page fails
here, and so does a key the page documents that no reader accepts.
"""

from __future__ import annotations

import contextlib
import io
import re
import shutil
import tomllib
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.fe.io import read_matrix_market, read_nodes
from cmsgen.model.components import build_component, build_components
from cmsgen.model.keys import ACCEPTED_KEYS
from cmsgen.model.loader import parse_structure

from structures import MODELS, ROOT

DOC = ROOT / "docs" / "structure-file.md"
_HEADING = re.compile(r"^(#{1,6}) (.+)$")
_KEY_ROW = re.compile(r"^\| `([^`]+)` \|")
_TOML = re.compile(r"^```toml\n(.*?)^```", re.M | re.S)


def sections(text: str) -> list[tuple[str, str]]:
    """(heading text without backticks, body up to the next heading) in page order; fenced
    blocks are skipped when looking for headings."""
    out: list[tuple[str, list[str]]] = [("", [])]
    fenced = False
    for line in text.splitlines():
        if line.lstrip().startswith("```"):
            fenced = not fenced
        m = None if fenced else _HEADING.match(line)
        if m:
            out.append((m.group(2).replace("`", "").strip(), []))
        else:
            out[-1][1].append(line)
    return [(h, "\n".join(body)) for h, body in out]


def table_of(heading: str) -> str | None:
    """The ACCEPTED_KEYS table a heading documents: ``PATH`` or ``PATH — description``."""
    for path in ACCEPTED_KEYS:
        if heading == path or heading.startswith(path + " — "):
            return path
    return None


def documented_keys(body: str) -> list[str]:
    """Keys in the first column of the section's key table (header ``| key | …``)."""
    keys, inside = [], False
    for line in body.splitlines():
        if line.startswith("| key |"):
            inside = True
        elif inside and line.startswith("|"):
            m = _KEY_ROW.match(line)
            if m:
                keys.append(m.group(1))
        elif inside:
            break
    return keys


def _doc() -> dict[str, str]:
    found: dict[str, str] = {}
    for heading, body in sections(DOC.read_text()):
        path = table_of(heading)
        if path is not None:
            assert path not in found, f"two sections document {path!r}"
            found[path] = body
    return found


@pytest.mark.parametrize("path", list(ACCEPTED_KEYS), ids=list(ACCEPTED_KEYS))
def test_every_accepted_key_is_documented_under_its_table(path):
    body = _doc().get(path)
    assert body is not None, f"docs/structure-file.md has no heading for {path!r}"
    keys = documented_keys(body)
    missing = sorted(set(ACCEPTED_KEYS[path]) - set(keys))
    unknown = sorted(set(keys) - set(ACCEPTED_KEYS[path]))
    assert not missing, f"{path}: keys the loader accepts but the page does not document"
    assert not unknown, f"{path}: keys the page documents but the loader refuses"
    assert len(keys) == len(set(keys)), f"{path}: a key is documented twice"


def test_every_key_table_belongs_to_a_known_table():
    """A section with a key table whose heading names no accepted table is stale."""
    for heading, body in sections(DOC.read_text()):
        if documented_keys(body):
            assert table_of(heading) is not None, heading


@pytest.mark.parametrize("path", list(ACCEPTED_KEYS), ids=list(ACCEPTED_KEYS))
def test_every_table_has_an_example(path):
    assert _TOML.search(_doc()[path]), f"{path}: no toml example"


def examples() -> list[tuple[str, str, str]]:
    """(id, base name or "", toml text) of every toml block of the page."""
    out = []
    for heading, body in sections(DOC.read_text()):
        for i, block in enumerate(_TOML.findall(body)):
            first = block.splitlines()[0]
            m = re.match(r"# (example|append to): (\w+)$", first)
            assert m, f"{heading}: a toml block must start with '# example: NAME' or " \
                      f"'# append to: NAME', not {first!r}"
            slug = re.sub(r"\W+", "-", table_of(heading) or heading).strip("-")
            out.append((f"{slug}-{i}", m.group(2) if m.group(1) == "append to" else "",
                        block))
    return out


EXAMPLES = examples()
COMPLETE = {re.match(r"# example: (\w+)", t).group(1): t for _, base, t in EXAMPLES if not base}


@pytest.fixture(scope="module")
def example_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A folder laid out as the repository root for the examples' relative paths:
    ``models/imported_frame/``, ``tests/data/nastran/`` plus the files of the other import
    formats."""
    d = tmp_path_factory.mktemp("examples")
    shutil.copytree(MODELS / "imported_frame", d / "models" / "imported_frame")
    shutil.copytree(MODELS.parent / "tests" / "data" / "nastran", d / "tests" / "data" / "nastran")
    return d


def _write_import_files(d: Path, text: str) -> None:
    """The import files an example names and the repository does not hold."""
    frame = MODELS / "imported_frame"
    if "model.full" in text:
        examples_mod = pytest.importorskip("ansys.mapdl.reader.examples")
        shutil.copy(examples_mod.fullfile, d / "model.full")
        shutil.copy(examples_mod.rstfile, d / "model.rst")
    if "frame.op4" in text or "frame.bdf" in text:
        k = read_matrix_market(frame / "K.mtx")
        m = read_matrix_market(frame / "M.mtx")
    if "frame.op4" in text:
        pytest.importorskip("pyNastran")
        from cmsgen.fe.io.nastran import write_op4_matrices

        write_op4_matrices(d / "frame.op4", {"KAA": k, "MAA": m})
    if "frame.bdf" in text:
        bdf = pytest.importorskip("pyNastran.bdf.bdf")
        ids, _ = read_nodes(frame / "nodes.csv")
        model = bdf.BDF(debug=None)
        label = np.column_stack([np.repeat(ids, 6), np.tile(np.arange(1, 7), ids.size)])
        for name, a in (("KAAX", k), ("MAAX", m)):
            up = sp.triu(a).tocoo()                       # symmetric: form 6, one triangle
            model.add_dmig(name, 6, 2, 2, 0, None,
                           [tuple(map(int, label[j])) for j in up.col],
                           [tuple(map(int, label[i])) for i in up.row], up.data.tolist())
        with contextlib.redirect_stdout(io.StringIO()):
            model.write_bdf(str(d / "frame.bdf"), size=16, is_double=True, enddata=True)


@pytest.mark.parametrize(("base", "text"), [(b, t) for _, b, t in EXAMPLES],
                         ids=[i for i, _, _ in EXAMPLES])
def test_example_loads_and_builds(example_dir, base, text):
    full = f"{COMPLETE[base]}\n{text}" if base else text
    _write_import_files(example_dir, full)
    path = example_dir / "example.toml"
    s = parse_structure(tomllib.loads(full), example_dir, path)
    fes = build_components(s)                   # the instances' components, nodes checked
    for name in s.components:                   # and those no instance uses
        fe = fes.get(name) or build_component(s, name)
        assert fe.n_dof > 0
    if "spider" in full:                        # spiders are built per instance
        from cmsgen.assembly.global_fe import assemble_global

        assert assemble_global(s, fes).n_dof > 0


@pytest.mark.parametrize(("base", "text"), [(b, t) for _, b, t in EXAMPLES],
                         ids=[i for i, _, _ in EXAMPLES])
def test_example_passes_check(example_dir, capsys, base, text):
    """Each example as a file (a fragment appended to its complete example) passes
    ``cmsgen check``: its mode sets are formed and the assembly is no mechanism, which
    loading and building alone do not show."""
    from cmsgen.cli.main import main

    full = f"{COMPLETE[base]}\n{text}" if base else text
    _write_import_files(example_dir, full)
    path = example_dir / "example.toml"
    path.write_text(full)
    assert main(["check", str(path), "--quiet"]) == 0, capsys.readouterr().err


def test_spider_example_text_counts_the_radius_nodes(example_dir, capsys):
    """The spider section's prose says how many nodes ``radius = 0.22`` catches; ``check
    --json`` lists the same number for that spider (cube_below:100)."""
    import json

    from cmsgen.cli.main import main

    body = _doc()["attach[*].node with spider"]
    said = re.search(r"within 0\.22 m of its top-face centre: (\d+) nodes", body)
    assert said, "the spider section does not say how many nodes radius 0.22 catches"
    text = next(t for _, b, t in EXAMPLES if "radius = 0.22" in t)
    path = example_dir / "spider.toml"
    path.write_text(f"{COMPLETE['base']}\n{text}")
    assert main(["check", str(path), "--json", "--quiet"]) == 0
    spiders = json.loads(capsys.readouterr().out)["spiders"]
    got = next(sp["nodes"] for sp in spiders if sp["instance"] == "cube_below")
    assert got == int(said.group(1))


def test_every_fragment_names_a_complete_example():
    bases = {base for _, base, _ in EXAMPLES if base}
    assert bases and bases <= set(COMPLETE), bases - set(COMPLETE)


def test_continuous_section_says_what_the_commands_do(tmp_path, capsys):
    """The continuous-beam section's example, its rod replacing the base's arm: ``eig`` (method
    III) refuses it with the message the section quotes, keyed ``--method``; the global FE
    yardstick and ``frf`` use the equivalent FE beam."""
    from cmsgen.cli.main import main

    body = _doc()["component.*.continuous"]
    quoted = re.search(r'"(method III needs[^"]*)"', body)
    assert quoted, "the section does not say that method III refuses a continuous component"
    text = next(t for i, b, t in EXAMPLES if i.startswith("component-continuous") and b)
    path = tmp_path / "rod.toml"
    path.write_text(COMPLETE["base"].replace('component = "arm"', 'component = "rod"', 1)
                    + "\n" + text)
    assert main(["eig", str(path), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert f"{path}: component.rod.continuous: " in err
    assert " ".join(quoted.group(1).split()) in err
    for argv in (["fe-eig", "--modes", "4"],
                 ["frf", "--force", "arm:9:uz", "--response", "arm:9:uz", "--fmin", "1",
                  "--fmax", "2", "--points", "2"]):
        assert main([argv[0], str(path), *argv[1:], "--quiet"]) == 0, capsys.readouterr().err


def test_payload_in_modes_figures_are_measured(capsys):
    """The payload section's figures for ``in_modes = false`` are what the command it names
    gives: the largest |difference| and its mode over the first 30 and over all 40 modes."""
    import json

    from cmsgen.cli.main import main

    body = _doc()["payload[*]"]
    model = MODELS / "thesis" / "case_study_1_beam.toml"
    first = re.search(r"--modes 30 --compare-fe` differs from the\s+global FE model by up to "
                      r"([\d.]+) % on mode (\d+) of the first 30 modes", body)
    every = re.search(r"with `--modes 40`, every mode of the 40-coordinate model, by up to "
                      r"([\d.]+) % on mode (\d+)", body)
    assert first and every, "the payload section's in_modes figures are missing"
    for found, n in ((first, 30), (every, 40)):
        assert main(["eig", str(model), "--modes", str(n), "--compare-fe", "--json",
                     "--quiet"]) == 0
        diff = json.loads(capsys.readouterr().out)["difference_pct"]
        worst = max((abs(d), k + 1) for k, d in enumerate(diff) if d is not None)
        assert (round(worst[0], 2), worst[1]) == (float(found.group(1)), int(found.group(2)))


@pytest.mark.parametrize(("kind", "dims", "limit", "row"), [
    ("circular_tube", {"outer_diameter": 0.04}, 0.02, "≤ ro"),
    ("rectangular_tube", {"width": 0.04, "height": 0.08}, 0.02, "≤ min(b, h)/2"),
], ids=["circular", "rectangular"])
def test_section_thickness_limit_is_the_loaders(kind, dims, limit, row):
    """The documented largest thickness is the loader's: it is accepted (a solid bar) and
    just above is refused (the page said '2t ≥ min(b, h): solid', the loader refused
    t = 0.021 with b = 0.04: 'must not exceed half the smaller side, 0.02')."""
    from cmsgen.errors import InputError
    from cmsgen.fe.section import section_from_spec as parse_section

    body = dict(sections(DOC.read_text(encoding="utf-8")))[f"section.* with type = \"{kind}\""]
    assert any(line.startswith("| `thickness` |") and row in line
               for line in body.splitlines())
    solid = parse_section({"type": kind, **dims, "thickness": limit}, "section.s")
    assert solid.A == pytest.approx(np.pi * limit**2 if kind == "circular_tube" else 0.04 * 0.08)
    with pytest.raises(InputError, match="must not exceed"):
        parse_section({"type": kind, **dims, "thickness": 1.05 * limit}, "section.s")


@pytest.mark.parametrize(("units", "expected"), [
    ({}, (1.0, 1.0)), ({"length": 1.0}, (1.0, 1.0)), ({"force": 4.0}, (1.0, 4.0)),
    ({"length": 1e-3}, (1e-3, 1.0)),
], ids=["empty", "length-only", "force-only", "mm"])
def test_units_table_defaults_are_documented(units, expected):
    """A key of ``units = { length, force }`` left out is 1, as the page says (it showed
    only ``{ length = L, force = F }``; {}, { length = 1.0 }, { force = 4.0 } were taken
    with a silent 1)."""
    from cmsgen.fe.io.units import parse_units

    text = DOC.read_text(encoding="utf-8")
    assert "a key left out is 1" in text and text.count("so `{ length = 1e-3 }` is mm") == 4
    assert parse_units({"units": units}, "c.fe") == expected


@pytest.mark.parametrize(("angle", "ok"), [(1e6, True), (-1e6, True), (1.01e6, False)],
                         ids=["at-limit", "minus-limit", "above"])
def test_orientation_angle_limit_is_documented(angle, ok):
    """The page gives the ±1e6 deg limit the loader enforces (it was undocumented)."""
    from cmsgen.errors import InputError

    body = dict(sections(DOC.read_text(encoding="utf-8")))[
        "attach[*].orientation — the nominal rotation of a child"]
    assert any(line.startswith("| `angles` |") and "±1e6" in line for line in body.splitlines())
    beam = {"generator": "beam", "length": 1.0, "elements": 2,
            "material": {"E": 7e10, "rho": 2700.0},
            "section": {"type": "general", "A": 1e-3, "Iy": 1e-8, "Iz": 1e-8, "J": 2e-8}}
    data = {"name": "a", "root": "b", "component": {"b": {"fe": beam}},
            "attach": [{"name": "c", "component": "b", "parent": "b", "parent_node": 3,
                        "node": 1, "orientation": {"angles": [angle, 0.0, 0.0]}}]}
    if ok:
        parse_structure(data, ROOT)
    else:
        with pytest.raises(InputError, match=r"orientation\.angles: 1\.01e\+06 is above"):
            parse_structure(data, ROOT)


def test_driven_axis_figures_are_measured(tmp_path):
    """The driven-axis figures are what the command they name gives on the base example
    with the arm driven about z (the page said −3.058 relative, −0.058 inertial; the
    command gives D = −3.0859)."""
    from cmsgen.api import state_space

    body = _doc()["attach[*]"]
    found = re.search(r"gives D = −([\d.]+) relative to the driven frame \(node 7 is 3 m out\), "
                      r"so per unit θ̈ the\s+inertial acceleration is −[\d.]+ \+ 3 = −(\d+\.\d+)",
                      body)
    assert found, "the driven-axis figures are missing"
    text = COMPLETE["base"].replace('free_axes = ["z"]', 'driven_axes = ["z"]')
    assert 'driven_axes = ["z"]' in text
    (tmp_path / "base.toml").write_text(text)
    d = float(state_space(tmp_path / "base.toml", ["arm:z:acc"],
                          ["arm:7:uy:acceleration"]).system.D[0, 0])
    assert f"{-d:.3f}" == found.group(1) and f"{-(d + 3.0):.3f}" == found.group(2)
    readme = " ".join((ROOT / "README.md").read_text(encoding="utf-8").split())
    assert f"−{-d:.3f} relative against −{-(d + 3.0):.3f} inertial" in readme
