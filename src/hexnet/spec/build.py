"""Turn a located YAML tree into a :class:`~hexnet.spec.model.Spec`, collecting every problem.

Parse, don't validate: each section is read into typed objects; anything wrong
becomes a located diagnostic and a safe placeholder, so one run reports all
errors. Cross-references (names, expressions, gaits) are checked here too.
"""

from __future__ import annotations

import math
import re
from typing import Any

from hexnet import expr as X
from hexnet.diagnostics import Diagnostic, Severity, Span
from hexnet.spec import units as U
from hexnet.spec.model import (REMEMBER_LAST, Behavior, Expr, Gait, Geometry, GeometryKind, Invariant, LegGeometry,
                               Link, LinkKind, Messages, Param, Per, Ref, Robot, Source, Spec)
from hexnet.spec.source import YMap, YNode, YScalar, YSeq
from hexnet.vocabulary import FOR_NAMES, FREE_GAIT, GLOBAL_TERMS, INVARIANT_TERMS, KINDS

__all__ = ["build_spec", "for_env", "TOP_KEYS"]

TOP_KEYS = ("version", "name", "doc", "robot", "behaviors", "links", "gaits", "invariants", "messages")
_REQUIRED_TOP = ("robot", "behaviors")
_ROBOT_KEYS = ("legs", "adjacency", "sets", "geometry", "doc")
_GEOM_KEYS = ("kind", "dof", "body_length", "body_width", "tread", "stride", "step_height", "mass", "cog",
              "min_margin", "hips", "leg", "leg_stroke", "doc")
_LEG_KEYS = ("coxa", "femur", "tibia", "max_torque")
_BEHAVIOR_KEYS = ("kind", "per", "exhibited_by", "params", "doc")
_PARAM_KEYS = ("default", "unit", "range", "choices", "doc")
_LINK_KEYS = ("from", "to", "kind", "for", "when", "doc")
_INV_KEYS = ("name", "never", "always", "for", "doc")
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_REF = re.compile(r"\s*([A-Za-z_][A-Za-z0-9_]*)\s*(?:\[\s*([^\]]+?)\s*\])?\s*\Z")


def _suggest(word: str, options) -> str | None:
    import difflib  # only when there is a typo to explain

    close = difflib.get_close_matches(word, list(options), n=1, cutoff=0.6)
    return f"did you mean '{close[0]}'?" if close else None


def for_env(robot: Robot) -> dict[str, Any]:
    """The names a ``for`` template can use, for this robot."""
    n = robot.legs

    def adjacent(i):
        return list(robot.neighbours(int(i)))

    env: dict[str, Any] = {"legs": list(range(n)), "adjacency": [tuple(p) for p in robot.adjacency],
                           "adjacent": adjacent, "range": range}
    env.update({name: list(legs) for name, legs in robot.sets})
    return env


class _Builder:
    def __init__(self, path: str):
        self.path = path
        self.diags: list[Diagnostic] = []
        self.robot_ok = False

    # -- reporting ---------------------------------------------------------------------------
    def err(self, span: Span, code: str, message: str, hint: str | None = None,
            severity: Severity = Severity.ERROR) -> None:
        self.diags.append(Diagnostic(span, code, message, severity, hint))

    def expr_err(self, e: Expr, exc: X.ExprError) -> None:
        span = Span(e.span.file, e.span.line, e.span.col + exc.offset)
        self.err(span, exc.code, f"in '{e.text}': {exc.message}")

    # -- typed readers -----------------------------------------------------------------------
    def mapping(self, node: YNode | None, what: str) -> YMap | None:
        if isinstance(node, YMap):
            return node
        if node is not None:
            self.err(node.span, "E101", f"{what} must be a mapping, not {_describe(node)}")
        return None

    def keys(self, node: YMap, allowed, what: str, required=()) -> None:
        for key, span in node.keys.items():
            if key not in allowed:
                self.err(span, "E103", f"unknown key '{key}' in {what}", _suggest(key, allowed))
        for key in required:
            if key not in node.items:
                self.err(node.span, "E102", f"{what} needs '{key}'")

    def scalar(self, node: YNode | None, types, what: str):
        if node is None:
            return None
        if isinstance(node, YScalar) and isinstance(node.value, types) and not (
                isinstance(node.value, bool) and bool not in _as_tuple(types)):
            return node.value
        names = " or ".join(_type_name(t) for t in _as_tuple(types))
        self.err(node.span, "E101", f"{what} must be {names}, not {_describe(node)}")
        return None

    def text(self, node, what) -> str | None:
        return self.scalar(node, str, what)

    def number(self, node, what, unit: str = "m", positive: bool = False, allow_zero: bool = True) -> float | None:
        """A float in ``unit``; quantity strings in compatible units are converted."""
        if node is None:
            return None
        value = self._quantity(node, unit, what)
        if value is None:
            return None
        if not math.isfinite(value):
            self.err(node.span, "E110", f"{what} must be finite")
            return None
        if positive and (value < 0 or (value == 0 and not allow_zero)):
            self.err(node.span, "E110", f"{what} must be {'positive' if not allow_zero else 'at least 0'}, not {value:g}")
            return None
        return value

    def _quantity(self, node, unit: str | None, what: str) -> float | None:
        if isinstance(node, YScalar) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
            return float(node.value)
        if isinstance(node, YScalar) and isinstance(node.value, str):
            q = U.parse_quantity(node.value)
            if q is not None:
                value, src = q
                if src not in U.UNITS:
                    self.err(node.span, "E111", f"unknown unit '{src}' in {what}", _suggest(src, U.UNITS))
                    return None
                if unit is None:
                    self.err(node.span, "E111", f"{what} has a unit ('{src}') but its parameter declares none",
                             "add 'unit:' to the parameter")
                    return None
                if U.UNITS[src].dimension != U.UNITS[unit].dimension:
                    self.err(node.span, "E111", f"{what} is a {U.UNITS[src].dimension} ({src}), "
                             f"expected a {U.UNITS[unit].dimension} ({unit})")
                    return None
                return U.convert(value, src, unit)
        self.err(node.span, "E101", f"{what} must be a number, not {_describe(node)}")
        return None

    def integer(self, node, what, lo: int | None = None, hi: int | None = None) -> int | None:
        value = self.scalar(node, int, what)
        if value is None:
            return None
        if (lo is not None and value < lo) or (hi is not None and value > hi):
            bounds = f"between {lo} and {hi}" if hi is not None else f"at least {lo}"
            self.err(node.span, "E110", f"{what} must be {bounds}, not {value}")
            return None
        return value

    def seq(self, node, what) -> YSeq | None:
        if isinstance(node, YSeq):
            return node
        if node is not None:
            self.err(node.span, "E101", f"{what} must be a list, not {_describe(node)}")
        return None

    def leg_list(self, node, n_legs: int, what: str) -> tuple[int, ...] | None:
        seq = self.seq(node, what)
        if seq is None:
            return None
        legs = []
        for item in seq.items:
            leg = self.integer(item, f"a leg in {what}")
            if leg is None:
                continue
            if n_legs > 0 and not 0 <= leg < n_legs:  # n_legs 0: robot.legs itself is broken
                self.err(item.span, "E109", f"leg {leg} in {what} is out of range (the robot has legs 0..{n_legs - 1})")
                continue
            legs.append(leg)
        return tuple(legs)

    def expression(self, node, what) -> Expr | None:
        if node is None:
            return None
        if isinstance(node, YScalar) and isinstance(node.value, bool):
            return Expr("True" if node.value else "False", node.span)
        text = self.text(node, what)
        if text is None:
            return None
        e = Expr(text, Span(node.span.file, node.span.line, node.text_col))
        return e

    # -- sections ----------------------------------------------------------------------------
    def build(self, root: YNode) -> Spec | None:
        top = self.mapping(root, "the top level of a spec")
        if top is None:
            return None
        self.keys(top, TOP_KEYS, "the spec", _REQUIRED_TOP)
        version = 1
        if "version" in top.items:
            v = self.integer(top.items["version"], "version")
            if v is not None and v != 1:
                self.err(top.items["version"].span, "E110", f"language version {v} is not supported (this hexnet reads version 1)")
            version = v or 1
        name = self.text(top.items.get("name"), "name") or _stem(self.path)
        doc = self.text(top.items.get("doc"), "doc")
        before = sum(d.severity is Severity.ERROR for d in self.diags)
        robot = self.robot(top.items.get("robot"), top.span)
        # A missing robot section is reported with the top level's keys (E102), before this count.
        self.robot_ok = "robot" in top.items and sum(d.severity is Severity.ERROR for d in self.diags) == before
        behaviors = self.behaviors(top.items.get("behaviors"), robot)
        gaits = self.gaits(top.items.get("gaits"), robot)
        self.check_gait_params(behaviors, gaits)
        links = self.links(top.items.get("links"), behaviors, robot)
        invariants = self.invariants(top.items.get("invariants"), behaviors, robot)
        messages = self.messages(top.items.get("messages"))
        return Spec(self.path, name, robot, tuple(behaviors), tuple(links), tuple(gaits), tuple(invariants),
                    messages, version, doc)

    def messages(self, node) -> Messages:
        m = self.mapping(node, "messages")
        if m is None:
            return Messages()
        self.keys(m, ("capacity", "max_delay", "response_bound", "doc"), "messages")
        self.text(m.items.get("doc"), "messages.doc")
        cap = self.integer(m.items.get("capacity"), "messages.capacity", 1, 64) if "capacity" in m.items else 4
        delay = None
        node = m.items.get("max_delay")
        if node is not None and getattr(node, "value", None) != "unbounded":
            delay = self.integer(node, "messages.max_delay", 0, 64)
        bound = (self.integer(m.items.get("response_bound"), "messages.response_bound", 1, 64)
                 if "response_bound" in m.items else 1)
        return Messages(cap or 4, delay, bound or 1, m.span)

    def robot(self, node, top_span: Span) -> Robot:
        m = self.mapping(node, "robot")
        if m is None:
            return _placeholder_robot(self.path)
        self.keys(m, _ROBOT_KEYS, "robot", ("legs",))
        self.text(m.items.get("doc"), "robot.doc")
        legs = self.integer(m.items.get("legs"), "robot.legs", 1, 64) or 0
        adjacency: list[tuple[int, int]] = []
        seen = set()
        adj = self.seq(m.items.get("adjacency"), "robot.adjacency")
        for item in adj.items if adj else ():
            pair = self.seq(item, "an adjacency pair")
            if pair is None:
                continue
            if len(pair.items) != 2:
                self.err(item.span, "E205", f"an adjacency pair has two legs, not {len(pair.items)}")
                continue
            a, b = (self.integer(x, "a leg in robot.adjacency") for x in pair.items)
            if a is None or b is None:
                continue
            if legs > 0 and not (0 <= a < legs and 0 <= b < legs):
                self.err(item.span, "E205", f"adjacency pair [{a}, {b}] names a leg outside 0..{legs - 1}")
                continue
            if a == b:
                self.err(item.span, "E205", f"leg {a} cannot be adjacent to itself")
                continue
            key = (min(a, b), max(a, b))
            if key in seen:
                self.err(item.span, "E205", f"adjacency pair [{a}, {b}] is listed twice")
                continue
            seen.add(key)
            adjacency.append((a, b))
        sets: list[tuple[str, tuple[int, ...]]] = []
        sm = self.mapping(m.items.get("sets"), "robot.sets")
        if sm is not None:
            for sname, snode in sm.items.items():
                if not _NAME.match(sname) or sname in FOR_NAMES:
                    self.err(sm.keys[sname], "E113", f"'{sname}' cannot name a leg set (reserved or not an identifier)")
                    continue
                legs_of = self.leg_list(snode, legs, f"robot.sets.{sname}")
                if legs_of is not None:
                    sets.append((sname, legs_of))
        geometry = self.geometry(m.items.get("geometry"), legs, m.span)
        return Robot(legs, tuple(adjacency), tuple(sets), geometry, m.span)

    def geometry(self, node, legs: int, robot_span: Span) -> Geometry:
        m = self.mapping(node, "robot.geometry")
        if m is None:
            if node is None:
                self.err(robot_span, "E102", "robot needs 'geometry'")
            return _placeholder_geometry(legs, self.path)
        self.keys(m, _GEOM_KEYS, "robot.geometry",
                  ("body_length", "tread", "stride", "step_height", "mass", "min_margin"))
        self.text(m.items.get("doc"), "geometry.doc")
        kind_text = self.text(m.items.get("kind"), "geometry.kind") or "articulated"
        try:
            kind = GeometryKind(kind_text)
        except ValueError:
            self.err(m.items["kind"].span, "E104", f"unknown geometry kind '{kind_text}'",
                     _suggest(kind_text, [k.value for k in GeometryKind]))
            kind = GeometryKind.ARTICULATED
        g = {k: self.number(m.items.get(k), f"geometry.{k}", "m", positive=True, allow_zero=False)
             for k in ("body_length", "tread", "stride", "step_height")}
        mass = self.number(m.items.get("mass"), "geometry.mass", "kg", positive=True, allow_zero=False)
        margin = self.number(m.items.get("min_margin"), "geometry.min_margin", "m", positive=True)
        width = self.number(m.items.get("body_width"), "geometry.body_width", "m", positive=True, allow_zero=False)
        default_dof = 3 * legs if kind is GeometryKind.ARTICULATED else legs + 2
        dof = self.integer(m.items.get("dof"), "geometry.dof", 1) if "dof" in m.items else default_dof
        body_length = g["body_length"] or 1.0
        tread = g["tread"] or 1.0
        width = width or tread / 2
        cog = (0.0, 0.0)
        if "cog" in m.items:
            cs = self.seq(m.items["cog"], "geometry.cog")
            if cs is not None and len(cs.items) == 2:
                x, y = (self.number(c, "geometry.cog", "m") for c in cs.items)
                cog = (x or 0.0, y or 0.0)
            elif cs is not None:
                self.err(cs.span, "E101", "geometry.cog is [x, y] in metres")
        hips = self.hips(m, legs, body_length, width)
        leg = None
        if kind is not GeometryKind.ARTICULATED and "leg" in m.items:
            self.err(m.keys["leg"], "E103", "'leg' (coxa, femur, tibia) applies to articulated robots only")
        if kind is not GeometryKind.FRAME_WALKER and "leg_stroke" in m.items:
            self.err(m.keys["leg_stroke"], "E103", "'leg_stroke' applies to frame walkers only")
        if kind is GeometryKind.ARTICULATED:
            lm = self.mapping(m.items.get("leg"), "geometry.leg")
            if lm is None and "leg" not in m.items:
                self.err(m.span, "E102", "an articulated robot's geometry needs 'leg' (coxa, femur, tibia lengths)")
            if lm is not None:
                self.keys(lm, _LEG_KEYS, "geometry.leg", ("coxa", "femur", "tibia"))
                parts = [self.number(lm.items.get(k), f"geometry.leg.{k}", "m", positive=True, allow_zero=False)
                         for k in ("coxa", "femur", "tibia")]
                torque = self.number(lm.items.get("max_torque"), "geometry.leg.max_torque", "N*m", positive=True,
                                     allow_zero=False)
                if all(p is not None for p in parts):
                    leg = LegGeometry(*parts, max_torque=torque)  # type: ignore[arg-type]
                    reach = leg.coxa + leg.femur + leg.tibia
                    lateral = tread / 2 - width / 2
                    if g["stride"] and math.hypot(lateral, g["stride"] / 2) > reach:
                        self.err(m.items["stride"].span, "E305",
                                 f"stride {g['stride']:g} m is beyond the legs' reach ({reach:g} m)")
        stroke = None
        if kind is GeometryKind.FRAME_WALKER:
            stroke = self.number(m.items.get("leg_stroke"), "geometry.leg_stroke", "m", positive=True, allow_zero=False)
            if stroke is None and "leg_stroke" not in m.items:
                self.err(m.span, "E102", "a frame walker's geometry needs 'leg_stroke' (vertical leg travel)")
        if g["step_height"] and stroke and g["step_height"] > stroke:
            self.err(m.items["step_height"].span, "E305", "step_height is larger than the legs' vertical stroke")
        if width > tread:
            self.err(m.span, "E305", f"body_width {width:g} m is wider than the tread {tread:g} m")
        return Geometry(kind, dof or default_dof, body_length, width, tread, g["stride"] or 0.1,
                        g["step_height"] or 0.1, mass or 1.0, cog, margin if margin is not None else 0.0,
                        hips, leg, stroke, m.span)

    def hips(self, m: YMap, legs: int, length: float, width: float) -> tuple[tuple[float, float], ...]:
        if "hips" in m.items:
            hs = self.seq(m.items["hips"], "geometry.hips")
            out = []
            if hs is not None:
                if len(hs.items) != legs:
                    self.err(hs.span, "E305", f"geometry.hips lists {len(hs.items)} hips for {legs} legs")
                for h in hs.items:
                    p = self.seq(h, "a hip")
                    if p is None or len(p.items) != 2:
                        if p is not None:
                            self.err(p.span, "E101", "a hip is [x, y] in metres")
                        continue
                    x, y = (self.number(c, "a hip coordinate", "m") for c in p.items)
                    out.append((x or 0.0, y or 0.0))
            if len(out) == legs:
                return tuple(out)
        return default_hips(legs, length, width)

    def behaviors(self, node, robot: Robot) -> list[Behavior]:
        m = self.mapping(node, "behaviors")
        if m is None:
            return []
        out = []
        for name, bnode in m.items.items():
            span = m.keys[name]
            if not _NAME.match(name):
                self.err(span, "E101", f"'{name}' is not a behavior name (letters, digits and '_')")
                continue
            if name == "operator":
                self.err(span, "E113", "'operator' is the implicit source of operator exhibits; pick another name")
                continue
            bm = self.mapping(bnode, f"behavior '{name}'") if not _is_empty(bnode) else None
            if bm is not None:
                self.keys(bm, _BEHAVIOR_KEYS, f"behavior '{name}'")
            items = bm.items if bm is not None else {}
            kind = self.text(items.get("kind"), f"{name}.kind") if "kind" in items else name
            if kind not in KINDS:
                where = items["kind"].span if "kind" in items else span
                hint = _suggest(kind or "", KINDS) or "set 'kind:' to one of: " + ", ".join(sorted(KINDS))
                self.err(where, "E104", f"unknown behavior kind '{kind}'", hint)
                kind = "generic"
            info = KINDS[kind]
            per = Per.LEG if info.per_leg else Per.ONE
            if "per" in items:
                ptext = self.text(items["per"], f"{name}.per")
                if ptext not in ("leg", "one"):
                    self.err(items["per"].span, "E101", f"{name}.per is 'leg' or 'one', not {ptext!r}")
                else:
                    per = Per(ptext)
                    if info.per_leg and per is not Per.LEG:
                        self.err(items["per"].span, "E101", f"kind '{kind}' acts on one leg: it must be 'per: leg'")
                        per = Per.LEG
            src = Source.NETWORK
            if "exhibited_by" in items:
                stext = self.text(items["exhibited_by"], f"{name}.exhibited_by")
                try:
                    src = Source(stext)
                except ValueError:
                    self.err(items["exhibited_by"].span, "E101",
                             f"{name}.exhibited_by is 'operator' or 'network', not {stext!r}")
            params = self.params(items.get("params"), name, kind)
            doc = self.text(items.get("doc"), f"{name}.doc")
            out.append(Behavior(name, kind, per, src, tuple(params), doc, span))
        return out

    def params(self, node, owner: str, kind: str | None = None) -> list[Param]:
        m = self.mapping(node, f"{owner}.params")
        if m is None:
            return []
        out = []
        for pname, pnode in m.items.items():
            what = f"{owner}.{pname}"
            pspan = m.keys[pname]
            if not _NAME.match(pname):
                self.err(pspan, "E101", f"'{pname}' is not a parameter name")
                continue
            if isinstance(pnode, YScalar):
                pm = YMap({"default": pnode}, {"default": pnode.span}, pnode.span)
            else:
                pm = self.mapping(pnode, what)
                if pm is None:
                    continue
                self.keys(pm, _PARAM_KEYS, f"parameter {what}", ("default",))
            unit = self.text(pm.items.get("unit"), f"{what}.unit") if "unit" in pm.items else None
            if unit is not None and unit not in U.UNITS:
                self.err(pm.items["unit"].span, "E111", f"unknown unit '{unit}' for {what}",
                         _suggest(unit, U.UNITS) or "SI units: m, s, N, rad, kg, Hz, m/s, ...")
                unit = None
            choices = None
            if "choices" in pm.items:
                cs = self.seq(pm.items["choices"], f"{what}.choices")
                if cs is not None:
                    choices = tuple(c for c in (self.text(c, f"a choice of {what}") for c in cs.items) if c is not None)
            dnode = pm.items.get("default")
            default: Any = None
            if isinstance(dnode, YScalar):
                raw = dnode.value
                if isinstance(raw, bool) or (isinstance(raw, str) and (choices is not None or U.parse_quantity(raw) is None)):
                    default = raw
                    if choices is not None and raw not in choices:
                        self.err(dnode.span, "E110", f"default {raw!r} of {what} is not one of its choices",
                                 _suggest(str(raw), choices))
                else:
                    default = self._quantity(dnode, unit or ("1" if not isinstance(raw, str) else None), f"default of {what}")
            elif dnode is not None:
                self.err(dnode.span, "E101", f"the default of {what} must be a number, text or boolean, not {_describe(dnode)}")
            rng = None
            if "range" in pm.items:
                rs = self.seq(pm.items["range"], f"{what}.range")
                if rs is not None and len(rs.items) == 2:
                    lo, hi = (self._quantity(r, unit or "1", f"{what}.range") for r in rs.items)
                    if lo is not None and hi is not None:
                        if lo > hi:
                            self.err(rs.span, "E110", f"{what}.range [{lo:g}, {hi:g}] is empty")
                        else:
                            rng = (lo, hi)
                            if isinstance(default, float) and not lo <= default <= hi:
                                self.err(dnode.span, "E110",
                                         f"default {default:g} of {what} is outside its range [{lo:g}, {hi:g}]")
                elif rs is not None:
                    self.err(rs.span, "E101", f"{what}.range is [low, high]")
            if default is None and dnode is not None and not (isinstance(dnode, YScalar) and dnode.value is None):
                continue
            if kind == "raise_legs" and pname == REMEMBER_LAST and dnode is not None and not isinstance(default, bool):
                # The semantics reads it (raise_legs' memory of the group it just recovered): a boolean.
                self.err(dnode.span, "E101", f"{what} must be true or false, not {_describe(dnode)}",
                         "write true (the default: never the same leg twice in a row) or false")
                continue
            doc = self.text(pm.items.get("doc"), f"{what}.doc")
            out.append(Param(pname, default, unit, rng, choices, doc, pspan))
        return out

    def gaits(self, node, robot: Robot) -> list[Gait]:
        m = self.mapping(node, "gaits")
        if m is None:
            return []
        out = []
        for gname, gnode in m.items.items():
            span = m.keys[gname]
            if gname == FREE_GAIT:
                self.err(span, "E113", "'free' is the built-in free gait and cannot be redefined")
                continue
            doc = None
            if isinstance(gnode, YMap):
                self.keys(gnode, ("groups", "doc"), f"gait '{gname}'", ("groups",))
                doc = self.text(gnode.items.get("doc"), f"{gname}.doc")
                gnode = gnode.items.get("groups")
            gs = self.seq(gnode, f"gait '{gname}'")
            if gs is None:
                continue
            groups, spans = [], []
            for item in gs.items:
                legs = self.leg_list(item, robot.legs, f"a group of gait '{gname}'")
                if legs is not None:
                    if not legs:
                        self.err(item.span, "E303", f"gait '{gname}' has an empty group")
                        continue
                    groups.append(legs)
                    spans.append(item.span)
            out.append(Gait(gname, tuple(groups), doc, span, tuple(spans)))
        return out

    def check_gait_params(self, behaviors: list[Behavior], gaits: list[Gait]) -> None:
        names = {g.name for g in gaits} | {FREE_GAIT}
        for b in behaviors:
            for p in b.params:
                if p.name != "gait":
                    continue
                for choice in p.choices or ((p.default,) if isinstance(p.default, str) else ()):
                    if choice not in names:
                        self.err(p.span, "E104", f"parameter {b.name}.gait names gait '{choice}', which is not declared",
                                 _suggest(str(choice), names))

    def ref(self, node, what: str) -> Ref | None:
        text = self.text(node, what)
        if text is None:
            return None
        m = _REF.match(text)
        if not m:
            self.err(node.span, "E101", f"{what} {text!r} is not a behavior reference like 'free_leg[i]' or 'move_body'")
            return None
        return Ref(m.group(1), m.group(2), Span(node.span.file, node.span.line, node.text_col))

    def links(self, node, behaviors: list[Behavior], robot: Robot) -> list[Link]:
        seq = self.seq(node, "links")
        if seq is None:
            return []
        by_name = {b.name: b for b in behaviors}
        out = []
        for item in seq.items:
            lm = self.mapping(item, "a link")
            if lm is None:
                continue
            self.keys(lm, _LINK_KEYS, "a link", ("from", "to", "kind"))
            src = self.ref(lm.items.get("from"), "from")
            dst = self.ref(lm.items.get("to"), "to")
            ktext = self.text(lm.items.get("kind"), "link kind")
            kind = None
            if ktext is not None:
                try:
                    kind = LinkKind(ktext)
                except ValueError:
                    self.err(lm.items["kind"].span, "E112", f"link kind is 'inhibit' or 'exhibit', not {ktext!r}",
                             _suggest(ktext, ("inhibit", "exhibit")))
            for_ = self.expression(lm.items.get("for"), "for")
            when = self.expression(lm.items.get("when"), "when")
            doc = self.text(lm.items.get("doc"), "link doc")
            if src is None or dst is None or kind is None:
                continue
            link = Link(src, dst, kind, for_, when, doc, lm.span)
            if self.check_link(link, by_name, robot):
                out.append(link)
        return out

    def check_link(self, link: Link, by_name: dict[str, Behavior], robot: Robot) -> bool:
        checked = self.check_for(link.for_, robot)
        if checked is None:
            return False
        ok, loop_vars = checked
        for ref in (link.src, link.dst):
            b = by_name.get(ref.name)
            if b is None:
                self.err(ref.span, "E104", f"unknown behavior '{ref.name}'", _suggest(ref.name, by_name))
                ok = False
                continue
            if b.per is Per.LEG and ref.index is None:
                self.err(ref.span, "E104", f"'{ref.name}' is per leg: name an instance, e.g. '{ref.name}[i]'")
                ok = False
            elif b.per is Per.ONE and ref.index is not None:
                self.err(ref.span, "E104", f"'{ref.name}' has a single instance and takes no index")
                ok = False
            elif ref.index is not None:
                try:
                    tree = X.parse_expr(ref.index)
                    for name, _a, col in X.names_used(tree):
                        if name not in loop_vars and name not in ("legs",):
                            self.err(Span(ref.span.file, ref.span.line, ref.span.col + len(ref.name) + 1 + col),
                                     "E108", f"index '{ref.index}' uses '{name}', which no for-clause binds",
                                     _suggest(name, loop_vars) or "add e.g. for: \"i in legs\"")
                            ok = False
                except X.ExprError as exc:
                    self.err(ref.span, "E107", f"index of '{ref}': {exc.message}")
                    ok = False
        if link.when is not None and link.src.name in by_name:
            ok &= self.check_terms(link.when, loop_vars, _when_terms(by_name[link.src.name].kind),
                                   f"a condition of a '{by_name[link.src.name].kind}' sender", set())
        return ok

    def check_for(self, for_: Expr | None, robot: Robot) -> tuple[bool, set[str]] | None:
        """Check a for-template's names: (all known, loop variables), or None if it does not parse.

        Each clause may use the robot's names and the variables of the clauses before it.
        """
        if for_ is None:
            return True, set()
        try:
            clauses = X.parse_for(for_.text)
        except X.ExprError as exc:
            self.expr_err(for_, exc)
            return None
        env = for_env(robot)
        ok, loop_vars = True, set()
        for c in clauses:
            for name, _arity, col in X.names_used(ast_expr(c.iterable)):
                if name not in env and name not in loop_vars:
                    self.err(Span(for_.span.file, for_.span.line, for_.span.col + c.offset + col),
                             "E108", f"unknown name '{name}' in for-template",
                             _suggest(name, list(env) + sorted(loop_vars)))
                    ok = False
            loop_vars.update(c.targets)
        if ok:
            try:  # what the compiler will do: every binding must unpack, and there must not be millions
                X.expand_for(clauses, env)
            except X.ExprError as exc:
                self.expr_err(for_, exc)
                return None
        return ok, loop_vars

    def check_terms(self, e: Expr, loop_vars: set[str], terms: dict[str, int], whose: str,
                    behaviors: set[str]) -> bool:
        try:
            tree = X.parse_expr(e.text)
        except X.ExprError as exc:
            self.expr_err(e, exc)
            return False
        ok = True
        for name, arity, col in X.names_used(tree):
            span = Span(e.span.file, e.span.line, e.span.col + col)
            if arity == -2:
                if name not in behaviors:
                    self.err(span, "E108", f"'{name}' is not a behavior", _suggest(name, behaviors))
                    ok = False
            elif arity == -1:
                if name in loop_vars:
                    continue
                if terms.get(name) == 0 or name in behaviors:
                    continue
                hint = f"'{name}' takes an argument: {name}(i)" if terms.get(name, 0) > 0 else \
                    _suggest(name, list(terms) + sorted(loop_vars))
                self.err(span, "E108", f"unknown term '{name}' in {whose}", hint)
                ok = False
            else:
                if name not in terms:
                    self.err(span, "E108", f"unknown term '{name}' in {whose}",
                             _suggest(name, terms) or "known: " + ", ".join(sorted(terms)))
                    ok = False
                elif terms[name] != arity:
                    self.err(span, "E108", f"'{name}' takes {terms[name]} argument(s), not {arity}")
                    ok = False
        return ok

    def invariants(self, node, behaviors: list[Behavior], robot: Robot) -> list[Invariant]:
        seq = self.seq(node, "invariants")
        if seq is None:
            return []
        out, names = [], set()
        terms = {t.name: t.arity for t in INVARIANT_TERMS}
        bnames = {b.name for b in behaviors}
        for item in seq.items:
            im = self.mapping(item, "an invariant")
            if im is None:
                continue
            self.keys(im, _INV_KEYS, "an invariant", ("name",))
            name = self.text(im.items.get("name"), "invariant name")
            if name is None:
                continue
            if name in names:
                self.err(im.items["name"].span, "E113", f"invariant '{name}' is declared twice")
                continue
            names.add(name)
            never = self.expression(im.items.get("never"), "never")
            always = self.expression(im.items.get("always"), "always")
            for_ = self.expression(im.items.get("for"), "for")
            if (never is None) == (always is None):
                self.err(im.span, "E401", f"invariant '{name}' needs exactly one of 'never' or 'always'")
                continue
            checked = self.check_for(for_, robot)
            if checked is None:
                continue
            ok, loop_vars = checked
            e = never if never is not None else always
            ok &= self.check_terms(e, loop_vars, terms, f"invariant '{name}'", bnames)
            if ok:
                out.append(Invariant(name, never, always, for_, self.text(im.items.get("doc"), "doc"), im.span))
        return out


def ast_expr(node):
    import ast

    return ast.Expression(node)


def _when_terms(kind: str) -> dict[str, int]:
    terms = {t.name: t.arity for t in GLOBAL_TERMS}
    terms.update({t.name: t.arity for t in KINDS[kind].terms})
    return terms


def default_hips(legs: int, length: float, width: float) -> tuple[tuple[float, float], ...]:
    """Hips evenly spaced front to back on each side: legs 0..n/2-1 left, the rest right (DESIGN section 2)."""
    half = legs // 2
    if half == 0:
        return tuple((0.0, 0.0) for _ in range(legs))
    xs = [length / 2 - k * length / (half - 1) if half > 1 else 0.0 for k in range(half)]
    left = [(x, width / 2) for x in xs]
    right = [(x, -width / 2) for x in xs]
    extra = [(0.0, 0.0)] * (legs - 2 * half)
    return tuple(left + right + extra)


def _placeholder_geometry(legs: int, path: str) -> Geometry:
    return Geometry(GeometryKind.ARTICULATED, 3 * legs, 1.0, 0.5, 1.0, 0.1, 0.1, 1.0, (0.0, 0.0), 0.0,
                    default_hips(legs, 1.0, 0.5), LegGeometry(0.1, 0.4, 0.4), None, Span(path))


def _placeholder_robot(path: str) -> Robot:
    return Robot(0, (), (), _placeholder_geometry(0, path), Span(path))


def _is_empty(node) -> bool:
    return isinstance(node, YScalar) and node.value is None


def _as_tuple(types) -> tuple:
    return types if isinstance(types, tuple) else (types,)


def _type_name(t) -> str:
    return {str: "text", int: "an integer", float: "a number", bool: "true or false"}.get(t, t.__name__)


def _describe(node) -> str:
    if isinstance(node, YMap):
        return "a mapping"
    if isinstance(node, YSeq):
        return "a list"
    v = node.value
    if v is None:
        return "empty"
    if isinstance(v, bool):
        return f"the boolean {str(v).lower()}"
    if isinstance(v, (int, float)):
        return f"the number {v!r}"
    return f"the text {v!r}" if len(v) < 40 else "a long text"


def _stem(path: str) -> str:
    import os

    return os.path.splitext(os.path.basename(path))[0]


def build_spec(root: YNode, path: str, info: dict | None = None) -> tuple[Spec | None, list[Diagnostic]]:
    """Build a spec from a located tree; the spec is ``None`` only when the top level is unusable.

    ``info``, if given, receives ``robot_ok``: whether the robot section loaded without errors.
    """
    b = _Builder(path)
    spec = b.build(root)
    if info is not None:
        info["robot_ok"] = b.robot_ok
    return spec, b.diags


