"""Write a :class:`Spec` back as canonical YAML (``hexnet fmt``, ``Spec.dump``).

The output loads back to an identical network: values are written in SI with
their units, every default made explicit. Comments are not preserved.
"""

from __future__ import annotations

import json

from hexnet.spec.model import GeometryKind, Param, Per, Source, Spec

__all__ = ["dump"]


def _s(value) -> str:
    """A YAML scalar: strings double-quoted (JSON syntax is valid YAML), numbers exact."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    if value is None:
        return "null"
    return json.dumps(value, ensure_ascii=False)


def _flow(items) -> str:
    return "[" + ", ".join(_flow(i) if isinstance(i, (list, tuple)) else _s(i) for i in items) + "]"


def _param(p: Param) -> str:
    parts = [f"default: {_s(p.default)}"]
    if p.unit is not None:
        parts.append(f"unit: {_s(p.unit)}")
    if p.range is not None:
        parts.append(f"range: {_flow(p.range)}")
    if p.choices is not None:
        parts.append(f"choices: {_flow(p.choices)}")
    if p.doc:
        parts.append(f"doc: {_s(p.doc)}")
    return "{" + ", ".join(parts) + "}"


def dump(spec: Spec) -> str:
    out: list[str] = ["# Written by hexnet fmt; comments of the original are not kept.",
                      f"version: {spec.version}", f"name: {_s(spec.name)}"]
    if spec.doc:
        out.append(f"doc: {_s(spec.doc)}")
    r, g = spec.robot, spec.robot.geometry
    out += ["robot:", f"  legs: {r.legs}", f"  adjacency: {_flow(r.adjacency)}"]
    if r.sets:
        out.append("  sets:")
        out += [f"    {name}: {_flow(legs)}" for name, legs in r.sets]
    out += ["  geometry:", f"    kind: {g.kind.value}", f"    dof: {g.dof}"]
    for key in ("body_length", "body_width", "tread", "stride", "step_height", "mass", "min_margin"):
        out.append(f"    {key}: {_s(getattr(g, key))}")
    out.append(f"    cog: {_flow(g.cog)}")
    out.append(f"    hips: {_flow(g.hips)}")
    if g.kind is GeometryKind.ARTICULATED and g.leg is not None:
        torque = "" if g.leg.max_torque is None else f", max_torque: {_s(g.leg.max_torque)}"
        out.append(f"    leg: {{coxa: {_s(g.leg.coxa)}, femur: {_s(g.leg.femur)}, tibia: {_s(g.leg.tibia)}{torque}}}")
    if g.leg_stroke is not None:
        out.append(f"    leg_stroke: {_s(g.leg_stroke)}")
    delay = "" if spec.messages.max_delay is None else f", max_delay: {spec.messages.max_delay}"
    bound = "" if spec.messages.response_bound == 1 else f", response_bound: {spec.messages.response_bound}"
    out.append(f"messages: {{capacity: {spec.messages.capacity}{delay}{bound}}}")
    out.append("behaviors:")
    for b in spec.behaviors:
        out.append(f"  {b.name}:")
        out.append(f"    kind: {b.kind}")
        out.append(f"    per: {'leg' if b.per is Per.LEG else 'one'}")
        out.append(f"    exhibited_by: {'operator' if b.exhibited_by is Source.OPERATOR else 'network'}")
        if b.params:
            out.append("    params:")
            out += [f"      {p.name}: {_param(p)}" for p in b.params]
        if b.doc:
            out.append(f"    doc: {_s(b.doc)}")
    out.append("links:" if spec.links else "links: []")
    for link in spec.links:
        parts = [f"from: {_s(str(link.src))}", f"to: {_s(str(link.dst))}", f"kind: {link.kind.value}"]
        if link.for_ is not None:
            parts.append(f"for: {_s(link.for_.text)}")
        if link.when is not None:
            parts.append(f"when: {_s(link.when.text)}")
        if link.doc:
            parts.append(f"doc: {_s(link.doc)}")
        out.append("  - {" + ", ".join(parts) + "}")
    if spec.gaits:
        out.append("gaits:")
        for gait in spec.gaits:
            if gait.doc:
                out.append(f"  {gait.name}: {{groups: {_flow(gait.groups)}, doc: {_s(gait.doc)}}}")
            else:
                out.append(f"  {gait.name}: {_flow(gait.groups)}")
    if spec.invariants:
        out.append("invariants:")
        for inv in spec.invariants:
            parts = [f"name: {_s(inv.name)}"]
            if inv.never is not None:
                parts.append(f"never: {_s(inv.never.text)}")
            else:
                parts.append(f"always: {_s(inv.always.text)}")  # type: ignore[union-attr]
            if inv.for_ is not None:
                parts.append(f"for: {_s(inv.for_.text)}")
            if inv.doc:
                parts.append(f"doc: {_s(inv.doc)}")
            out.append("  - {" + ", ".join(parts) + "}")
    return "\n".join(out) + "\n"
