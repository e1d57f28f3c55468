"""The JSON Schema of the spec language (src/hexnet/spec/schema.json) against the loader."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import jsonschema
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hexnet.diagnostics import Severity
from hexnet.spec import schema_text
from hexnet.spec.build import (_BEHAVIOR_KEYS, _GEOM_KEYS, _INV_KEYS, _LINK_KEYS, _PARAM_KEYS, _ROBOT_KEYS,
                               TOP_KEYS, build_spec)
from hexnet.spec.source import parse_yaml
from hexnet.spec.units import UNITS
from hexnet.testing.strategies import mutations, spec_documents, to_yaml
from hexnet.vocabulary import FOR_NAMES, FREE_GAIT, KINDS

ROOT = Path(__file__).resolve().parents[2]
SCHEMA_PATH = ROOT / "src" / "hexnet" / "spec" / "schema.json"
SCHEMA = json.loads(SCHEMA_PATH.read_text(encoding="utf-8"))
DEFS = SCHEMA["$defs"]
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)
SPECS = sorted((ROOT / "spec").glob("*.yaml"))

BASE = {
    "robot": {
        "legs": 2,
        "adjacency": [[0, 1]],
        "geometry": {"body_length": 0.5, "tread": 0.5, "stride": 0.2, "step_height": 0.1, "mass": 10,
                     "min_margin": 0.0, "leg": {"coxa": 0.05, "femur": 0.2, "tibia": 0.2}},
    },
    "behaviors": {"contact_leg": {"exhibited_by": "operator"}, "free_leg": {}},
    "links": [{"from": "free_leg[i]", "to": "contact_leg[i]", "kind": "inhibit", "for": "i in legs"}],
}

_MISSING = object()


def _spec(*changes) -> dict:
    """BASE with ``(dotted.path, value)`` changes applied; ``_MISSING`` deletes the key."""
    doc = copy.deepcopy(BASE)
    for path, value in changes:
        *parents, last = path.split(".")
        node = doc
        for p in parents:
            node = node[int(p)] if isinstance(node, list) else node.setdefault(p, {})
        if value is _MISSING:
            del node[last]
        elif isinstance(node, list):
            node[int(last):int(last) + 1] = [value]
        else:
            node[last] = value
    return doc


def _loader_errors(doc, text: str | None = None) -> list[str]:
    """The loader's error diagnostics for ``doc`` written out as YAML text (or for ``text``)."""
    if text is None:
        text = yaml.safe_dump(doc, sort_keys=False, allow_unicode=True)
    node, diags = parse_yaml(text, "<test>")
    if node is not None:
        _spec_obj, more = build_spec(node, "<test>")
        diags = diags + more
    return [f"{d.code} {d.message}" for d in diags if d.severity is Severity.ERROR]


def _schema_errors(doc) -> list[str]:
    """The schema's errors for ``doc`` after the same YAML round trip the loader sees."""
    data = yaml.safe_load(yaml.safe_dump(doc, sort_keys=False, allow_unicode=True))
    return [e.message for e in VALIDATOR.iter_errors(data)]


def _def_validator(name: str) -> jsonschema.Draft202012Validator:
    return jsonschema.Draft202012Validator({"$defs": DEFS, "$ref": f"#/$defs/{name}"})


# -- the schema itself ---------------------------------------------------------------------------

def test_schema_is_a_valid_draft_2020_12_schema():
    """The schema passes the draft 2020-12 metaschema."""
    assert SCHEMA["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    jsonschema.Draft202012Validator.check_schema(SCHEMA)


def test_schema_text_returns_the_file():
    """hexnet.spec.schema_text() (and so `hexnet schema`) serves exactly the shipped file."""
    assert json.loads(schema_text()) == SCHEMA


def test_every_property_has_a_description():
    """Every property of every mapping carries hover text for editors."""
    missing = []

    def walk(node, where):
        if isinstance(node, dict):
            for key, sub in node.get("properties", {}).items():
                target = DEFS[sub["$ref"].rsplit("/", 1)[1]] if "$ref" in sub else sub
                if not (sub.get("description") or target.get("description")):
                    missing.append(f"{where}.{key}")
            for key, sub in node.items():
                if key not in ("if", "then", "else"):  # constraints, not user-facing properties
                    walk(sub, f"{where}/{key}")
        elif isinstance(node, list):
            for i, sub in enumerate(node):
                walk(sub, f"{where}[{i}]")

    walk(SCHEMA, "#")
    assert missing == []
    assert all(d.get("description") for d in DEFS.values())


# -- shipped specs -------------------------------------------------------------------------------

def test_there_are_shipped_specs():
    """spec/ holds at least the hexapod spec."""
    assert ROOT / "spec" / "hexapod.yaml" in SPECS


@pytest.mark.parametrize("path", SPECS, ids=lambda p: p.name)
def test_shipped_spec_validates(path):
    """Every spec under spec/ is valid against the schema."""
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    errors = [f"{list(e.absolute_path)}: {e.message}" for e in VALIDATOR.iter_errors(data)]
    assert errors == []


# -- the four named rejections -------------------------------------------------------------------

def test_unknown_top_level_key_fails():
    """A misspelt top-level key ('behaviours') is rejected."""
    assert _schema_errors({**BASE, "behaviours": {}})


def test_unknown_behavior_key_fails():
    """An unknown key inside a behavior is rejected."""
    assert _schema_errors(_spec(("behaviors.free_leg", {"perr": "leg"})))


def test_bad_link_kind_fails():
    """A link kind other than inhibit/exhibit is rejected."""
    assert _schema_errors(_spec(("links.0.kind", "excite")))


@pytest.mark.parametrize("legs", ["six", 2.5, True, None, [2]])
def test_non_integer_legs_fails(legs):
    """robot.legs must be an integer."""
    assert _schema_errors(_spec(("robot.legs", legs)))


# -- schema and loader cannot drift --------------------------------------------------------------

@pytest.mark.parametrize("where, keys", [
    (("properties",), TOP_KEYS),
    (("$defs", "robot", "properties"), _ROBOT_KEYS),
    (("$defs", "geometry", "properties"), _GEOM_KEYS),
    (("$defs", "behavior", "properties"), _BEHAVIOR_KEYS),
    (("$defs", "param", "properties"), _PARAM_KEYS),
    (("$defs", "link", "properties"), _LINK_KEYS),
    (("$defs", "invariant", "properties"), _INV_KEYS),
], ids=["top", "robot", "geometry", "behavior", "param", "link", "invariant"])
def test_schema_keys_equal_loader_keys(where, keys):
    """Each mapping's schema properties are exactly the loader's key list, and closed."""
    node = SCHEMA
    for step in where[:-1]:
        node = node[step]
    assert set(node["properties"]) == set(keys)
    assert node["additionalProperties"] is False


def test_required_keys_match_loader():
    """The schema requires what the loader requires (E102)."""
    assert set(SCHEMA["required"]) == {"robot", "behaviors"}
    assert set(DEFS["robot"]["required"]) == {"legs", "geometry"}
    assert set(DEFS["geometry"]["required"]) == {"body_length", "tread", "stride", "step_height", "mass",
                                                 "min_margin"}
    assert set(DEFS["link"]["required"]) == {"from", "to", "kind"}
    assert set(DEFS["invariant"]["required"]) == {"name"}
    assert set(DEFS["param"]["required"]) == {"default"}


def test_every_kind_is_in_the_kind_enum():
    """Every KINDS key is an allowed behavior kind, and nothing else is."""
    enum = DEFS["behavior"]["properties"]["kind"]["enum"]
    assert set(KINDS) <= set(enum)
    assert set(enum) == set(KINDS)
    assert len(DEFS["behavior"]["properties"]["kind"]["enumDescriptions"]) == len(enum)


def test_kind_named_behaviors_and_per_leg_kinds_follow_vocabulary():
    """Behaviors named after a kind are listed for completion; per-leg kinds are those of KINDS."""
    assert set(DEFS["behaviors"]["properties"]) == set(KINDS)
    per_leg = {k for k, info in KINDS.items() if info.per_leg}
    assert set(DEFS["behavior"]["if"]["properties"]["kind"]["enum"]) == per_leg
    assert {k for k, s in DEFS["behaviors"]["properties"].items() if "if" in s} == per_leg


def test_units_follow_the_unit_table():
    """The unit enum is the loader's unit table, and typed quantities accept exactly their dimension's units."""
    assert set(DEFS["unit"]["enum"]) == set(UNITS)
    for name, dimension in (("length", "length"), ("positiveLength", "length"), ("mass", "mass")):
        v = _def_validator(name)
        accepted = {u for u in UNITS if v.is_valid(f"1.5 {u}")}
        assert accepted == {u for u, info in UNITS.items() if info.dimension == dimension and u != "1"}, name


def test_reserved_names_follow_vocabulary():
    """Leg-set names exclude the for-template names; gait names exclude the built-in free gait."""
    assert set(DEFS["robot"]["properties"]["sets"]["propertyNames"]["not"]["enum"]) == set(FOR_NAMES)
    assert SCHEMA["properties"]["gaits"]["propertyNames"]["not"]["const"] == FREE_GAIT


# -- differential: loader and schema agree on small variants -------------------------------------

ACCEPTED = {
    "base": _spec(),
    "header": _spec(("version", 1), ("name", "biped"), ("doc", "two legs")),
    "quantity strings": _spec(("robot.geometry.mass", "10 kg"), ("robot.geometry.body_length", "50 cm"),
                              ("robot.geometry.min_margin", "0 m"), ("robot.geometry.cog", ["1 cm", 0]),
                              ("robot.geometry.leg.tibia", "200 mm"), ("robot.geometry.body_width", ".2 m")),
    "leg torque limit": _spec(("robot.geometry.leg.max_torque", "74 N*m")),
    "leg torque limit number": _spec(("robot.geometry.leg.max_torque", 12.5)),
    "hips and dof": _spec(("robot.geometry.hips", [[0.1, 0.1], ["-10 cm", -0.1]]), ("robot.geometry.dof", 6),
                          ("robot.geometry.kind", "articulated")),
    "frame walker": _spec(("robot.geometry.kind", "frame_walker"), ("robot.geometry.leg", _MISSING),
                          ("robot.geometry.leg_stroke", "0.5 m")),
    "sets": _spec(("robot.sets", {"left": [0], "right": [1], "none": []}), ("links.0.for", "i in left")),
    "robot doc, no adjacency": _spec(("robot.doc", "a biped"), ("robot.adjacency", _MISSING)),
    "empty behavior value": _spec(("behaviors.support", None)),
    "custom behavior": _spec(("behaviors.walker", {"kind": "generic", "doc": "relays"}),
                             ("links", [{"from": "walker", "to": "free_leg[0]", "kind": "exhibit"}])),
    "behavior fields": _spec(("behaviors.contact_leg", {"kind": "contact_leg", "per": "leg",
                                                        "exhibited_by": "network", "doc": "standing"}),
                             ("behaviors.roll", {"per": "one"}), ("behaviors.pitch", {"per": "leg"}),
                             ("behaviors.free_leg", {"kind": "generic", "per": "one"}), ("links", [])),
    "param shorthand": _spec(("behaviors.free_leg.params", {"lift": 0.1, "n": 3, "mode": "fast", "on_": True})),
    "param mapping": _spec(("behaviors.free_leg.params", {
        "lift_height": {"default": "10 cm", "unit": "m", "range": [0, "1 m"], "doc": "how high"},
        "ratio": {"default": 0.5, "unit": "1", "range": [0, 1]},
        "angle": {"default": "5 deg", "unit": "rad"},
        "flag": {"default": False},
        "style": {"default": "b", "choices": ["a", "b"]}})),
    "gaits both forms": _spec(("gaits", {"alt": [[0], [1]], "both": {"groups": [[0, 1]], "doc": "hop"},
                                         "none": []})),
    "gait parameter": _spec(("behaviors.raise_legs", {"params": {"gait": {"default": "alt",
                                                                          "choices": ["alt", "free"]}}}),
                            ("gaits", {"alt": [[0], [1]]})),
    "link fields": _spec(("links.0.when", "free(i)"), ("links.0.doc", "exclusive"),
                         ("links.1", {"from": " free_leg [ i ] ", "to": "contact_leg[i]", "kind": "exhibit",
                                      "for": "i in legs", "when": True})),
    "invariants": _spec(("invariants", [
        {"name": "adjacent", "never": "free(i) and free(j)", "for": "(i, j) in adjacency", "doc": "support"},
        {"name": "stable", "always": "stable"},
        {"name": "trivial", "always": True}])),
    "messages": _spec(("messages", {"capacity": 64, "doc": "deep"})),
    "no behaviors": _spec(("behaviors", {}), ("links", [])),
}

REJECTED = {
    "unknown top key": _spec(("behaviours", {})),
    "missing robot": _spec(("robot", _MISSING)),
    "missing behaviors": _spec(("behaviors", _MISSING), ("links", [])),
    "version 2": _spec(("version", 2)),
    "name not text": _spec(("name", 3)),
    "links null": _spec(("links", None)),
    "legs text": _spec(("robot.legs", "six")),
    "legs float": _spec(("robot.legs", 2.5)),
    "legs zero": _spec(("robot.legs", 0)),
    "legs 65": _spec(("robot.legs", 65)),
    "unknown robot key": _spec(("robot.leg", 2)),
    "adjacency triple": _spec(("robot.adjacency", [[0, 1, 1]])),
    "adjacency twice": _spec(("robot.adjacency", [[0, 1], [0, 1]])),
    "adjacency negative": _spec(("robot.adjacency", [[0, -1]])),
    "set named legs": _spec(("robot.sets", {"legs": [0]})),
    "set not a list": _spec(("robot.sets", {"left": 0})),
    "missing geometry": _spec(("robot.geometry", _MISSING)),
    "unknown geometry key": _spec(("robot.geometry.weight", 10)),
    "geometry kind": _spec(("robot.geometry.kind", "wheeled")),
    "articulated without leg": _spec(("robot.geometry.leg", _MISSING)),
    "frame walker without stroke": _spec(("robot.geometry.kind", "frame_walker")),
    "unknown leg key": _spec(("robot.geometry.leg.foot", 0.1)),
    "leg missing tibia": _spec(("robot.geometry.leg.tibia", _MISSING)),
    "torque in metres": _spec(("robot.geometry.leg.max_torque", "74 m")),
    "torque zero": _spec(("robot.geometry.leg.max_torque", 0)),
    "torque negative text": _spec(("robot.geometry.leg.max_torque", "-5 N*m")),
    "torque without unit": _spec(("robot.geometry.leg.max_torque", "74")),
    "mass in metres": _spec(("robot.geometry.mass", "10 m")),
    "mass negative": _spec(("robot.geometry.mass", -1)),
    "length zero": _spec(("robot.geometry.body_length", 0)),
    "length negative text": _spec(("robot.geometry.tread", "-0.5 m")),
    "length no unit": _spec(("robot.geometry.stride", "0.2")),
    "cog three": _spec(("robot.geometry.cog", [0, 0, 0])),
    "dof zero": _spec(("robot.geometry.dof", 0)),
    "unknown behavior key": _spec(("behaviors.free_leg", {"perr": "leg"})),
    "custom name without kind": _spec(("behaviors.walker", {})),
    "custom name empty": _spec(("behaviors.walker", None)),
    "behavior named operator": _spec(("behaviors.operator", {"kind": "generic"})),
    "behavior name not identifier": _spec(("behaviors.free-leg", {"kind": "free_leg"})),
    "behavior not a mapping": _spec(("behaviors.free_leg", [1])),
    "unknown kind": _spec(("behaviors.free_leg", {"kind": "walk"})),
    "per both": _spec(("behaviors.free_leg", {"per": "both"})),
    "per-leg kind per one": _spec(("behaviors.free_leg", {"per": "one"})),
    "per-leg explicit kind per one": _spec(("behaviors.lifter", {"kind": "free_leg", "per": "one"})),
    "exhibited by human": _spec(("behaviors.free_leg", {"exhibited_by": "human"})),
    "params null": _spec(("behaviors.free_leg", {"params": None})),
    "unknown param key": _spec(("behaviors.free_leg.params", {"h": {"default": 1, "max": 2}})),
    "param without default": _spec(("behaviors.free_leg.params", {"h": {"unit": "m"}})),
    "param null": _spec(("behaviors.free_leg.params", {"h": None})),
    "param list": _spec(("behaviors.free_leg.params", {"h": [1, 2]})),
    "param default list": _spec(("behaviors.free_leg.params", {"h": {"default": [1]}})),
    "param shorthand quantity": _spec(("behaviors.free_leg.params", {"h": "5 m"})),
    "param unknown unit": _spec(("behaviors.free_leg.params", {"h": {"default": 1, "unit": "furlong"}})),
    "param range one": _spec(("behaviors.free_leg.params", {"h": {"default": 1, "range": [1]}})),
    "param name": _spec(("behaviors.free_leg.params", {"2h": 1})),
    "choices not text": _spec(("behaviors.free_leg.params", {"h": {"default": "a", "choices": ["a", 1]}})),
    "link unknown key": _spec(("links.0.type", "inhibit")),
    "link without kind": _spec(("links.0.kind", _MISSING)),
    "link bad kind": _spec(("links.0.kind", "excite")),
    "link bad reference": _spec(("links.0.from", "free_leg[i")),
    "link reference number": _spec(("links.0.to", 3)),
    "link when number": _spec(("links.0.when", 3)),
    "link not a mapping": _spec(("links", ["free_leg[i] -| contact_leg[i]"])),
    "gait named free": _spec(("gaits", {"free": [[0]]})),
    "gait empty group": _spec(("gaits", {"g": [[0], []]})),
    "gait without groups": _spec(("gaits", {"g": {"doc": "x"}})),
    "gait unknown key": _spec(("gaits", {"g": {"groups": [[0]], "legs": 2}})),
    "gait not a list": _spec(("gaits", {"g": 0})),
    "invariant both": _spec(("invariants", [{"name": "x", "never": "free(0)", "always": "stable"}])),
    "invariant neither": _spec(("invariants", [{"name": "x"}])),
    "invariant without name": _spec(("invariants", [{"always": "stable"}])),
    "invariant unknown key": _spec(("invariants", [{"name": "x", "always": "stable", "level": 1}])),
    "messages capacity zero": _spec(("messages", {"capacity": 0})),
    "messages unknown key": _spec(("messages", {"size": 4})),
}


@pytest.mark.parametrize("name", list(ACCEPTED))
def test_loader_accepted_variant_validates(name):
    """A spec the loader accepts without errors is valid against the schema."""
    doc = ACCEPTED[name]
    assert _loader_errors(doc) == []
    assert _schema_errors(doc) == []


@pytest.mark.parametrize("name", list(REJECTED))
def test_loader_rejected_variant_fails(name):
    """A spec the loader rejects for shape or type is rejected by the schema too."""
    doc = REJECTED[name]
    assert _loader_errors(doc) != []
    assert _schema_errors(doc) != []


# -- properties ----------------------------------------------------------------------------------

_TEXT = st.text(alphabet="abm /*-+.e019 ", max_size=8)
_QUANTITY = st.builds(lambda x, u: f"{x:g} {u}",
                      st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False),
                      st.sampled_from(sorted(UNITS) + ["furlong", "M"]))
_SCALARS = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6),
                     st.floats(allow_nan=False, allow_infinity=False), _TEXT, _QUANTITY)
_VALUES = st.one_of(_SCALARS, st.lists(_SCALARS, max_size=3), st.dictionaries(_TEXT, _SCALARS, max_size=2))
_SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@_SETTINGS
@given(value=_VALUES)
def test_param_shorthand_agrees_with_loader(value):
    """A bare parameter value is valid in the schema exactly when the loader accepts it."""
    doc = _spec(("behaviors.free_leg.params", {"p": value}))
    assert (_loader_errors(doc) == []) == (_schema_errors(doc) == [])


@_SETTINGS
@given(default=_VALUES, unit=st.one_of(st.just(_MISSING), st.sampled_from(sorted(UNITS))),
       rng=st.one_of(st.just(_MISSING), st.lists(st.one_of(st.integers(-5, 5), _QUANTITY), min_size=2, max_size=2)))
def test_param_mapping_accepted_by_loader_validates(default, unit, rng):
    """Any parameter mapping the loader accepts is valid in the schema."""
    param = {"default": default}
    if unit is not _MISSING:
        param["unit"] = unit
    if rng is not _MISSING:
        param["range"] = rng
    doc = _spec(("behaviors.free_leg.params", {"p": param}))
    if _loader_errors(doc) == []:
        assert _schema_errors(doc) == []


@_SETTINGS
@given(field=st.sampled_from(["body_length", "tread", "stride", "step_height", "mass", "min_margin",
                              "body_width"]),
       value=st.one_of(st.integers(-3, 3), st.floats(-3, 3, allow_nan=False), _QUANTITY, _TEXT, st.none()))
def test_geometry_value_accepted_by_loader_validates(field, value):
    """Any geometry number or quantity the loader accepts is valid in the schema."""
    doc = _spec((f"robot.geometry.{field}", value), ("robot.geometry.tread", 2.0)) if field != "tread" else \
        _spec(("robot.geometry.tread", value))
    if _loader_errors(doc) == []:
        assert _schema_errors(doc) == []


@_SETTINGS
@given(doc=spec_documents())
def test_generated_specs_validate(doc):
    """Every spec the public spec strategy generates (and the loader accepts) validates."""
    text = to_yaml(doc)
    assert _loader_errors(doc, text) == []
    assert [e.message for e in VALIDATOR.iter_errors(yaml.safe_load(text))] == []


@_SETTINGS
@given(case=mutations())
def test_mutated_spec_accepted_by_loader_validates(case):
    """A randomly edited spec that the loader still accepts is valid in the schema."""
    _kind, doc = case
    text = to_yaml(doc)
    if _loader_errors(doc, text) == []:
        assert [e.message for e in VALIDATOR.iter_errors(yaml.safe_load(text))] == []
