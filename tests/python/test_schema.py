"""The summary's layout (doc/summary.schema.json, JSON Schema 2020-12) holds for every example's
summary, and the schema is strict enough to refuse what the layout is not."""
import copy
import json
import os

import jsonschema
import pytest

from conftest import SOURCE, driver, example

SCHEMA = json.load(open(os.path.join(SOURCE, "doc", "summary.schema.json")))
EXPECTED = json.load(open(os.path.join(SOURCE, "tests", "data", "expected_examples.json")))
EXAMPLES = sorted(f for f in os.listdir(os.path.join(SOURCE, "examples")) if f.endswith(".yaml"))
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)


def test_schema_is_valid():
    jsonschema.Draft202012Validator.check_schema(SCHEMA)


@pytest.fixture(scope="module")
def summaries(tmp_path_factory):
    """Every example, a few steps, with output at t = 0 and at the end so that the history is not
    empty: at its regression test's coarse resolution (tests/data/expected_examples.json), or at its
    own for an example without one."""
    out = {}
    for name in EXAMPLES:
        d = tmp_path_factory.mktemp(name.replace(".yaml", ""))
        e = EXPECTED.get(name, {"args": []})
        args = list(e["args"])
        if "-sph_output_interval" in args:
            i = args.index("-sph_output_interval")
            del args[i:i + 2]
        driver(["-options_file_yaml", example(name)] + args + ["-sph_output_interval", "1e9", "-sph_max_steps", 4, "-sph_output_format", "hdf5",
                                                             "-sph_monitor", 0, "-sph_output_dir", d, "-sph_summary", d / "s.json"], ranks=e.get("ranks", 1))
        out[name] = json.load(open(d / "s.json"))
    return out


@pytest.mark.parametrize("name", EXAMPLES)
def test_example_summary_valid(summaries, name):
    s = summaries[name]
    errors = sorted(VALIDATOR.iter_errors(s), key=str)
    assert not errors, "\n".join("%s: %s" % (list(e.path), e.message) for e in errors)
    assert s["steps"] == 4 and len(s["history"]["time"]) == 2


def test_the_schema_refuses_other_layouts(summaries):
    solid = summaries["elastic_beam3d.yaml"]
    assert "probe" in solid and "deposit" in solid

    def refused(mutate):
        s = copy.deepcopy(solid)
        mutate(s)
        return not VALIDATOR.is_valid(s)

    # the README once described probe.oscillation as one period: it is a list, one entry per direction
    assert refused(lambda s: s["probe"].__setitem__("oscillation", s["probe"]["oscillation"][2]))
    assert refused(lambda s: s["probe"]["oscillation"].pop())           # 3D: three directions
    assert refused(lambda s: s["probe"]["history"].pop("uz"))
    assert refused(lambda s: s.pop("mass"))                             # a key missing
    assert refused(lambda s: s.__setitem__("runout", 0.3))              # a key the layout lacks
    assert refused(lambda s: s["deposit"].__setitem__("runout", "0.3 m"))
    assert refused(lambda s: s.pop("failure_line"))                     # solids have all three
    assert refused(lambda s: s.pop("solid_structure"))
    assert refused(lambda s: s.__setitem__("summary_version", 2))
    fluid = copy.deepcopy(summaries["dambreak2d.yaml"])
    assert VALIDATOR.is_valid(fluid) and "deposit" not in fluid
    fluid["history"]["failure_angle_deg"] = [None, None]                # no failure line without soil
    assert not VALIDATOR.is_valid(fluid)
