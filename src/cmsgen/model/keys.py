"""Every key a structure file may hold, table by table, collected from the readers.

Each reader refuses keys outside its own module-level constant (``TOP_KEYS``,
``COMPONENT_KEYS``, … in :mod:`cmsgen.model.loader`, ``ATTACH_KEYS`` in
:mod:`cmsgen.model.attachments`, each generator's ``KEYS``, :data:`cmsgen.fe.io.FORMAT_KEYS`,
:data:`cmsgen.fe.section.SECTION_TYPES`, …). :data:`ACCEPTED_KEYS` gathers those constants
under the table they belong to, named as the headings of ``docs/structure-file.md`` name
them (``*`` for a name, ``[*]`` for an array index, as the loader's messages write a key:
``component.panel.modes.set``, ``attach[0].orientation``). A new generator, import format or
section type appears here by itself; ``tests/test_structure_file_doc.py`` then asks for its
documentation.

Examples
--------
>>> ACCEPTED_KEYS["component.*.modes"]
('set', 'normal', 'imaginary')
>>> ACCEPTED_KEYS['section.* with type = "circular_tube"']
('type', 'outer_diameter', 'thickness')
"""

from __future__ import annotations

import importlib

from cmsgen.fe.generators import GENERATORS
from cmsgen.fe.io import FORMAT_KEYS
from cmsgen.fe.material import MATERIAL_KEYS
from cmsgen.fe.section import SECTION_TYPES
from cmsgen.model.attachments import ATTACH_KEYS, ORIENTATION_KEYS, SPIDER_KEYS
from cmsgen.model.component_table import (
    COMPONENT_KEYS,
    CONTINUOUS_KEYS,
    DAMPER_KEYS,
    DAMPING_KEYS,
    MODES_KEYS,
)
from cmsgen.model.items import LOAD_KEYS, OUTPUT_KEYS, PAYLOAD_KEYS
from cmsgen.model.loader import BOUNDARY_KEYS, TOP_KEYS

__all__ = ["ACCEPTED_KEYS", "TOP_LEVEL"]

#: Name of the file's own (root) table in :data:`ACCEPTED_KEYS`.
TOP_LEVEL = "Top level"


def _generator_keys(name: str) -> tuple[str, ...]:
    return ("generator", *sorted(importlib.import_module(GENERATORS[name]).KEYS))


def _accepted() -> dict[str, tuple[str, ...]]:
    keys: dict[str, tuple[str, ...]] = {TOP_LEVEL: TOP_KEYS, "component.*": COMPONENT_KEYS}
    for name in GENERATORS:
        keys[f'component.*.fe with generator = "{name}"'] = _generator_keys(name)
    for fmt, fmt_keys in FORMAT_KEYS.items():
        keys[f'component.*.fe with format = "{fmt}"'] = fmt_keys
    keys.update({
        "component.*.continuous": CONTINUOUS_KEYS,
        "component.*.modes": MODES_KEYS,
        "component.*.damping": DAMPING_KEYS,
        "component.*.damping.dampers[*]": DAMPER_KEYS,
        "material.*": tuple(sorted(MATERIAL_KEYS)),
    })
    for kind, (allowed, _) in SECTION_TYPES.items():
        keys[f'section.* with type = "{kind}"'] = ("type", *allowed)
    keys.update({
        "boundary": BOUNDARY_KEYS,
        "attach[*]": ATTACH_KEYS,
        "attach[*].orientation": ORIENTATION_KEYS,
        "attach[*].node with spider": SPIDER_KEYS,
        "payload[*]": PAYLOAD_KEYS,
        "load[*]": LOAD_KEYS,
        "output[*]": OUTPUT_KEYS,
    })
    return keys


#: Table (as named in docs/structure-file.md) → the keys its reader accepts.
ACCEPTED_KEYS: dict[str, tuple[str, ...]] = _accepted()
