"""Export a network's checked transition system as a Promela model for SPIN.

The model is an independent translation of what :class:`verify.model.Model`
explores (async delivery, the same slicing, environment assumptions and
``max_delay``), written from the compiled :class:`~hexnet.graph.NetGraph`, so
SPIN's verdicts can cross-check the native checker's.

Covered: async mode at any ``max_delay``: 0 (world events only while no
relevant message is in flight), k > 0 (every message in flight carries its age,
``qa``: the percepts that overtook it; a percept waits while some message has
aged k, and ages every message in flight) or unbounded; bumps and (guarded or
unguarded) slips; one start gait per model (the spec's, or any declared gait or the free
gait: ``translate(..., gait=...)``), without gait switching;
reduced (sliced) or unreduced (``Options.reduce``) links; the safety properties:
every compiled invariant instance, ``bounded-fifo`` and ``no-deadlock``, each an
assertion; and ``bump-response``, the native definition (after a bump that finds
move_body active, *some* schedule of at most ``messages.response_bound``
deliveries inactivates it): an existential over schedules, which no LTL formula
over one run states, so ``probe()`` searches those schedules depth first over
saved copies of the state (hidden, outside the state vector) and the result is
asserted. Not covered, and refused with a :class:`~hexnet.errors.UsageError`
when asked for: sync mode, ``every-leg-recovers``, ``gait-cycles`` and
``gait-switching`` (``check --backend spin`` reports these "not checked"). SPIN
does no symmetry reduction: it explores the native model without it.

Shape: one ``init`` process; a ``d_step`` sets the start state, which is the
native checker's (``Model.initial``: ``hexnet.semantics``' quiescent start,
written out as values; a network that never comes to rest starts, as natively,
where the semantics stopped delivering), and checks it; then a ``do`` loop
offers one ``d_step`` per event class, whose guard is the event's enabling
condition, followed by ``settle()`` and ``check()``. One process, so SPIN's
partial-order reduction has nothing to prune.

``no-deadlock`` is the native definition, not Promela's end states: ``NETEV``
is the disjunction of the guards of every option but the environment's (bump,
slip), generated from the same list as the loop's options, and asserted after
every event. (Bumps and slips are almost always enabled, so the loop itself
would hardly ever block.) SPIN runs with ``-E``.

Geometry enters as ``stable_tab``: per support bitmask, whether the CoG margin
meets ``geometry.min_margin``. Each event prints ``HX <event>`` and each
overflow ``HX overflow <link>``, so ``spin -DREPLAY -t`` (which replays a whole
trail, assertions disabled) maps back to :class:`~hexnet.semantics.Event` s
(:func:`parse_trail`); assertion ``n`` names itself in pan's report as
``hx[n]``, first in its expression (pan truncates long ones). Each property's
assertions fire at most once per search (``hidden`` report flags), so ``pan
-c0 -e`` leaves one trail per violated property.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass, field

from hexnet.errors import UsageError
from hexnet.expr import ExprError, eval_static, parse_expr
from hexnet.graph import NetGraph
from hexnet.semantics import Event, Mode, Percept, Stage
from hexnet.spec.model import LinkKind
from hexnet.vocabulary import FREE_GAIT, Phase
from verify.model import Model

__all__ = ["export_promela", "PromelaModel", "translate", "parse_trail", "COVERED_BUILTINS", "UNCOVERED",
           "DEADLOCK_TEXT", "DEADLOCK_DETAIL"]

COVERED_BUILTINS = ("no-deadlock", "bounded-fifo", "bump-response")
UNCOVERED = ("every-leg-recovers", "gait-cycles", "gait-switching")
DEADLOCK_TEXT = "some step of the network or the robot is always possible"  # as verify.search words it
DEADLOCK_DETAIL = "nothing can happen but a bump or a slip: the network and the robot are stuck"

_SUPPORT, _LIFTING, _FREE, _LOWERING = (int(p) for p in (Phase.SUPPORT, Phase.LIFTING, Phase.FREE, Phase.LOWERING))
_RAISE, _MOVE, _LOWER = 0, 1, 2


@dataclass
class PromelaModel:
    """The Promela text and what is needed to map SPIN's output back."""

    text: str
    model: Model
    asserts: list[tuple[str, str, str]]  # per assertion number: (property, instance text, detail)
    properties: list[str]  # the properties this model decides, in order
    groups: dict[int, tuple[int, ...]] = field(default_factory=dict)  # leg mask -> group tuple
    tracked: tuple[int, ...] = ()  # local FIFO index -> graph edge index


def export_promela(graph: NetGraph, options=None, *, gait: str | None = None) -> str:
    """The Promela model of ``graph`` under ``options`` (a :class:`verify.check.Options`), started in ``gait``
    (None: the spec's start gait, raise_legs' ``gait`` parameter)."""
    return translate(graph, options, gait=gait).text


def _options(options):
    if options is None:
        from verify.check import Options

        options = Options()
    return options


MAX_LEGS = 14
"""The widest robot the export writes: stable_tab has 2**legs entries, each a margin over the stride envelope."""


def translate(graph: NetGraph, options=None, *, gait: str | None = None, report_once: bool = True) -> PromelaModel:
    """Translate ``graph`` under ``options``, started in ``gait``; raises :class:`UsageError` for what is not
    covered.

    ``gait`` (a declared gait or the free gait; None: the spec's, raise_legs' ``gait`` parameter) is the gait
    raise_legs starts and stays in: the start state is ``Model(graph, gait=gait).initial()``, and the advance
    rule that gait's (no gait switching). ``Options.gaits`` is not read here: one model per gait
    (``check --backend spin`` exports one for each gait it searches).

    ``report_once=False`` asserts every property in every state, not only at its first violation found:
    for ``pan -i``, which keeps searching for shorter trails to the same assertion (the once-only report
    flags would hide them).
    """
    options = _options(options)
    if gait is not None:
        from verify.check import selected_gaits

        selected_gaits(graph, (gait,))  # an unknown gait, or a network without raise_legs: a UsageError
    if options.mode is not Mode.ASYNC:
        raise UsageError("the Promela export covers async mode only (sync mode: use the native backend)")
    # The model SPIN explores: the native one, with its slicing (``reduce``) but without symmetry reduction,
    # which SPIN does not do (so SPIN's state count is the native count without symmetry, plus one).
    model = Model(graph, options.mode, environment=options.environment, max_delay=options.max_delay,
                  gait=gait, reduce=getattr(options, "reduce", True), symmetry=False)
    if model.max_delay is not None and not 0 <= model.max_delay <= 255:
        raise UsageError(f"the Promela export covers max_delay 0 to 255 or unbounded, not {model.max_delay}")
    return _Writer(model, tuple(options.properties), report_once).write()


class _Writer:
    def __init__(self, model: Model, wanted: tuple[str, ...], report_once: bool = True):
        self.m = model
        self.report_once = report_once
        self.sem = sem = model.sem
        self.g = model.graph
        self.L = sem.legs
        # max_delay k > 0: every message in flight carries its age (world events that overtook it), as natively
        self.aging = model.max_delay is not None and model.max_delay > 0
        inv_names = [i.name for i in model.inv.declared]
        known = inv_names + list(COVERED_BUILTINS)
        bad = [p for p in wanted if p in UNCOVERED]
        if bad:
            raise UsageError(f"the Promela export does not cover {bad[0]!r} (liveness and the gait properties "
                             "need the native backend); it covers the invariants, bounded-fifo, no-deadlock and "
                             "bump-response")
        unknown = [p for p in wanted if p not in known]
        if unknown:
            raise UsageError(f"unknown property {unknown[0]!r}; known: {', '.join(sorted(known + list(UNCOVERED)))}")
        self.props = [p for p in known if not wanted or p in wanted]
        self.tracked = model._tracked
        self.local = {e: t for t, e in enumerate(self.tracked)}
        self.cap = sem.capacity
        self.raisers = sem.raisers
        self.movers = sem.movers
        self.lowerers = sem.lowerers
        self.mask_t = "byte" if self.L <= 8 else "short" if self.L <= 15 else "int"
        if self.L > MAX_LEGS:
            raise UsageError(f"the Promela export covers robots with at most {MAX_LEGS} legs, and this one has "
                             f"{self.L}: it tabulates the CoG margin of every one of the 2**legs support sets "
                             f"(stable_tab; 16,384 at {MAX_LEGS} legs, minutes to compute), and its leg masks are "
                             "32-bit integers. The native checker has no such limit: hexnet check")
        self.groups: dict[int, tuple[int, ...]] = {}
        for g in model._groups:
            mask = _mask(g)
            if mask in self.groups and self.groups[mask] != tuple(g):
                raise UsageError(f"gait groups {list(self.groups[mask])} and {list(g)} hold the same legs in a "
                                 "different order; the Promela export keys groups by their legs")
            self.groups[mask] = tuple(g)
        self._check_slicing()

    def _check_slicing(self) -> None:
        # The activation formulas below read relevant registers only: every sliced link into a relevant
        # node must be an exhibit of an operator-exhibited node, whose operator exhibit dominates it.
        sem, m = self.sem, self.m
        for e in m.sliced_edges:
            d = sem.dst[e]
            if d in m.relevant_nodes and (self.g.edge(e).kind is not LinkKind.EXHIBIT or not any(
                    sem.operator_edge[x] for x in sem.exhibits_in[d])):
                raise UsageError(f"link #{e} is sliced but observed: the Promela export cannot encode this slicing")

    # -- expressions ---------------------------------------------------------------------------
    def reg(self, e: int) -> str:
        return "1" if self.sem.operator_edge[e] else f"reg[{self.local[e]}]"

    def act(self, k: int) -> str:
        return f"ACT_{k}"

    def act_def(self, k: int) -> str:
        sem = self.sem
        rel = self.m._relevant_set
        ex = [self.reg(e) for e in sem.exhibits_in[k] if e in rel]
        inh = [self.reg(e) for e in sem.inhibits_in[k] if e in rel]
        if not ex:
            return "0"
        body = "(" + " || ".join(ex) + ")"
        if inh:
            body += " && !(" + " || ".join(inh) + ")"
        return f"({body})"

    def up(self, leg: int) -> str:
        ks = self.sem.up[leg]
        return "(" + " || ".join(self.act(k) for k in ks) + ")" if ks else "0"

    def down(self, leg: int) -> str:
        ks = self.sem.down[leg]
        return "(" + " || ".join(self.act(k) for k in ks) + ")" if ks else "0"

    def all_in(self, mask_var: str, phase: int) -> str:
        return "(" + " && ".join(f"((({mask_var} >> {i}) & 1) == 0 || phase[{i}] == {phase})"
                                 for i in range(self.L)) + ")"

    def all_phase(self, legs, phase: int) -> str:
        legs = list(legs)
        return "(" + " && ".join(f"phase[{i}] == {phase}" for i in legs) + ")" if legs else "1"

    def selected_any(self, leg: int, what: str = "rl_grp") -> str:
        if not self.raisers:
            return "0"
        return "(" + " || ".join(f"((({what}[{r}] >> {leg}) & 1) == 1)" for r in range(len(self.raisers))) + ")"

    def expr(self, text: str, node: int | None) -> str:
        """``text`` (a substituted ``when`` or invariant) as a Promela 0/1 expression."""
        try:
            tree = parse_expr(text)
        except ExprError as exc:
            raise UsageError(f"cannot translate {text!r}: {exc.message}") from None
        return f"(({self._x(tree.body, node, text)}) -> 1 : 0)"

    def _x(self, n: ast.AST, node: int | None, text: str) -> str:
        x = lambda c: self._x(c, node, text)  # noqa: E731
        if isinstance(n, ast.BoolOp):
            op = " && " if isinstance(n.op, ast.And) else " || "
            return "(" + op.join(x(v) for v in n.values) + ")"
        if isinstance(n, ast.UnaryOp):
            if isinstance(n.op, ast.Not):
                return f"!({x(n.operand)})"
            if isinstance(n.op, ast.USub):
                return f"(-({x(n.operand)}))"
            return x(n.operand)
        if isinstance(n, ast.Constant):
            if isinstance(n.value, bool):
                return "1" if n.value else "0"
            if isinstance(n.value, int):
                return str(n.value)
        if isinstance(n, ast.IfExp):
            return f"(({x(n.test)}) -> ({x(n.body)}) : ({x(n.orelse)}))"
        if isinstance(n, ast.BinOp):
            ops = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Mod: "%", ast.FloorDiv: "/"}
            op = ops.get(type(n.op))
            if op:
                return f"({x(n.left)} {op} {x(n.right)})"
        if isinstance(n, ast.Compare):
            parts, left = [], n.left
            for op, right in zip(n.ops, n.comparators):
                if isinstance(op, (ast.In, ast.NotIn)):
                    if not isinstance(right, (ast.Tuple, ast.List)):
                        break
                    alts = " || ".join(f"({x(left)} == {x(v)})" for v in right.elts) or "0"
                    parts.append(f"({alts})" if isinstance(op, ast.In) else f"!({alts})")
                else:
                    sym = {ast.Eq: "==", ast.NotEq: "!=", ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">",
                           ast.GtE: ">="}[type(op)]
                    parts.append(f"({x(left)} {sym} {x(right)})")
                left = right
            else:
                return "(" + " && ".join(parts) + ")"
        if isinstance(n, ast.Name):
            return self._term(n.id, None, node, text)
        if isinstance(n, ast.Call) and isinstance(n.func, ast.Name) and len(n.args) == 1:
            arg = n.args[0]
            if n.func.id == "active":
                if not (isinstance(arg, ast.Constant) and isinstance(arg.value, str)):
                    raise UsageError(f"cannot translate {text!r}: active() takes a behavior reference")
                return self._term("active", arg.value, node, text)
            try:
                i = eval_static(arg, {})
            except Exception:  # noqa: BLE001 - any failure means the argument is not a constant
                i = None
            if not isinstance(i, int) or isinstance(i, bool) or not 0 <= i < self.L:
                raise UsageError(f"cannot translate {text!r}: {n.func.id}() needs a constant leg index")
            return self._term(n.func.id, i, node, text)
        raise UsageError(f"cannot translate {text!r} to Promela: '{ast.unparse(n)}' is not supported")

    def _term(self, name: str, arg, node: int | None, text: str) -> str:
        sem = self.sem
        if name == "free":
            return f"(phase[{arg}] != {_SUPPORT})"
        if name == "contact":
            return f"(phase[{arg}] == {_SUPPORT})"
        if name == "bump":
            return f"(bump[{arg}] == 1)"
        kind = sem.kinds[node] if node is not None else None
        if node is None:
            if name == "active":
                if arg not in sem.index:
                    return "0"
                k = sem.index[arg]
                if k not in self.m.relevant_nodes:
                    raise UsageError(f"cannot translate {text!r}: {arg} is sliced away")
                return self.act(k)
            if name == "recovering":
                return self.selected_any(arg)
            if name == "recovered_last":
                return self.selected_any(arg, "rl_prev")
            if name == "stable":
                return "(stable_tab[SUPMASK] == 1)"
        elif kind == "raise_legs":
            r = self.raisers.index(node)
            if name == "selected":
                return f"(((rl_grp[{r}] >> {arg}) & 1) == 1)"
            if name == "raised":
                return f"(rl_grp[{r}] != 0 && {self.all_in(f'rl_grp[{r}]', _FREE)})"
            if name == "moving":
                return f"(rl_stage[{r}] == {_MOVE})"
            if name == "placing":
                return f"(rl_stage[{r}] == {_LOWER})"
        elif kind == "move_body" and name == "moved":
            return f"(mb_moved[{self.movers.index(node)}] == 1)"
        elif kind == "lower_legs":
            lo = self.lowerers.index(node)
            if name == "lowering":
                return f"(ll_has[{lo}] == 1 && ((ll_low[{lo}] >> {arg}) & 1) == 1)"
            if name == "lowered":
                return f"(ll_has[{lo}] == 1 && {self.all_in(f'll_low[{lo}]', _SUPPORT)})"
        where = f"a {kind} link" if node is not None else "an invariant"
        raise UsageError(f"cannot translate {text!r}: the term {name!r} is not available in {where}")

    # -- the model -----------------------------------------------------------------------------
    def write(self) -> PromelaModel:
        m, sem, g = self.m, self.sem, self.g
        out: list[str] = []
        w = out.append
        env = m.environment
        spec = g.spec
        w("/* Promela model of the hexnet behavior network " + _c(spec.name) + " (" + _c(str(spec.path)) + ")")
        w(" * generated by hexnet's verify.promela: the transition system of the native checker, translated.")
        w(f" * mode async; messages.capacity {self.cap}; max_delay "
          + ("0: world events only while no relevant message is in flight" if m.max_delay == 0
             else "unbounded: world events at any time" if m.max_delay is None
             else f"{m.max_delay}: a world event only while no message in flight has been overtaken by"
                  f" {m.max_delay} world events (qa: each message's age)"))
        start_gait = self._gait()
        w(f" * raise_legs gait: {start_gait}, from its start (no gait switching)")
        w(" * assumptions:")
        for a in env.assumptions():
            w(f" *   - {_c(a)}")
        w(f" * slicing: {len(m.relevant_edges)} relevant links kept, {len(m.sliced_edges)} sliced away;"
          " operator exhibits are constant 1")
        w(" * properties: " + ", ".join(self.props))
        w(" * geometry: stable_tab[support bitmask] = CoG margin >= geometry.min_margin over the stride envelope")
        w(" * event markers: 'HX <event>' (printf, seen by spin -DREPLAY -t); assertion n reads hx[n] */")
        w("")
        L, NT, CAP = self.L, len(self.tracked), self.cap
        w(f"#define SUPPORT {_SUPPORT}")
        w(f"#define LIFTING {_LIFTING}")
        w(f"#define FREE {_FREE}")
        w(f"#define LOWERING {_LOWERING}")
        w(f"#define CAP {CAP}")
        w("")
        w("/* per tracked link t: the receiver's register, the sender's last sent value, the FIFO (oldest first,")
        w("   unused slots 0) and its length */")
        for t, e in enumerate(self.tracked):
            link = g.edge(e)
            w(f"/* link t={t} (#{e}): {link.kind.value} {link.src} -> {link.dst}"
              + (f" when {_c(link.when)}" if link.when else "") + f"  [{_c(str(link.span))}] */")
        n = max(NT, 1)
        w(f"bool reg[{n}];")
        w(f"bool out[{n}];")
        w(f"bool qv[{n * CAP}];")
        w(f"byte qn[{n}];")
        if self.aging:
            w(f"byte qa[{n * CAP}];  /* per FIFO slot: the world events (percepts) that overtook it; unused 0 */")
        w(f"byte phase[{L}];  /* SUPPORT, LIFTING, FREE, LOWERING */")
        w(f"bool bump[{L}];")
        nr, nm, nl = len(self.raisers), len(self.movers), len(self.lowerers)
        w("/* raise_legs memories (" + ", ".join(sem.node_ids[k] for k in self.raisers)
          + "): group and previous group as leg bitmasks, stage RAISE 0 / MOVE 1 / LOWER 2, armed */")
        w(f"{self.mask_t} rl_grp[{max(nr, 1)}];")
        w(f"{self.mask_t} rl_prev[{max(nr, 1)}];")
        w(f"byte rl_stage[{max(nr, 1)}];")
        w(f"bool rl_armed[{max(nr, 1)}];")
        w("/* move_body memories (" + ", ".join(sem.node_ids[k] for k in self.movers) + "): moved */")
        w(f"bool mb_moved[{max(nm, 1)}];")
        w("/* lower_legs memories (" + ", ".join(sem.node_ids[k] for k in self.lowerers)
          + "): whether captured, and the captured legs as a bitmask */")
        w(f"bool ll_has[{max(nl, 1)}];")
        w(f"{self.mask_t} ll_low[{max(nl, 1)}];")
        w("")
        w("/* scratch and report flags: kept out of the state vector */")
        w(f"hidden byte wnt[{n}];")
        w("hidden byte ti, tj;")
        w("hidden byte ovf;  /* 1 + the first tracked link whose FIFO was full this event, or 0 */")
        w(f"hidden byte stable_tab[{1 << L}];")
        self.asserts: list[tuple[str, str, str]] = []
        for inv in m.inv.compiled:
            if inv.name in self.props:
                self.asserts.append((inv.name, inv.text, ""))
        fifo_assert = -1
        if "bounded-fifo" in self.props and self.tracked:
            fifo_assert = len(self.asserts)
            self.asserts.append(("bounded-fifo", "", "a send found the link's FIFO full"))
        deadlock_assert = -1
        self.deadlock_check = ""
        if "no-deadlock" in self.props:
            deadlock_assert = len(self.asserts)
            self.asserts.append(("no-deadlock", DEADLOCK_TEXT, DEADLOCK_DETAIL))
        self.response = "bump-response" in self.props and bool(self.movers)
        if self.response:  # no move_body: nothing to inhibit, the property holds (as natively)
            bound = m.response_bound
            self.asserts.append(("bump-response", f"after a bump, move_body is inhibited within {bound} network steps",
                                 f"no schedule of {bound} deliveries stops move_body"))
            w("hidden byte bumped;  /* the event just taken was a bump */")
            w("hidden byte responded;  /* probe(): some schedule of response_bound deliveries stops move_body */")
            w("hidden byte povf, pi;")
            w("hidden byte " + ", ".join(f"pt{l}" for l in range(1, bound + 1)) + ";" if bound else "")
        self.flag = {name: i for i, name in enumerate(dict.fromkeys(a[0] for a in self.asserts))}
        if self.asserts:
            w(f"hidden byte reported[{len(self.flag)}];  /* per property: " + ", ".join(self.flag) + " */")
            w(f"hidden byte hx[{len(self.asserts)}];  /* always 0: names assertion n in pan's report as hx[n] */")
            w("#ifdef REPLAY")
            w("#define REPLAY_ON 1  /* spin -DREPLAY -t: replay a whole trail without stopping at assertions */")
            w("#else")
            w("#define REPLAY_ON 0")
            w("#endif")
        w("")
        w("/* the message rule per relevant node: some exhibit register set, no inhibit register set */")
        for k in sorted(m.relevant_nodes):
            w(f"#define ACT_{k} {self.act_def(k)}  /* {sem.node_ids[k]} */")
        w("#define SUPMASK (" + " + ".join(f"((phase[{i}] == SUPPORT) << {i})" for i in range(L)) + ")")
        w("#define QUIET (" + (" && ".join(f"qn[{t}] == 0" for t in range(NT)) or "1") + ")")
        if self.aging:
            w(f"#define MAXD {m.max_delay}")
            w("/* some message in flight has been overtaken by max_delay world events: it must arrive first */")
            w("#define AGED (" + (" || ".join(f"(qn[{t}] > 0 && qa[{t * CAP}] >= MAXD)" for t in range(NT)) or "0")
              + ")")
        self.events = self._events()
        w("/* no-deadlock as the native checker defines it: some event other than a bump or a slip is enabled")
        w("   (the disjunction of the guards of the non-environment options of init's loop, below) */")
        w("#define NETEV (" + (" || ".join(f"({ev.guard})" for ev in self.events if not ev.env) or "0") + ")")
        w("")
        w("inline deliver(t) {")
        w("  reg[t] = qv[t * CAP];")
        w("  tj = 0;")
        w("  do :: tj < CAP - 1 -> qv[t * CAP + tj] = qv[t * CAP + tj + 1]; tj++ :: else -> break od;")
        w("  qv[t * CAP + CAP - 1] = 0;")
        if self.aging:
            w("  tj = 0;")
            w("  do :: tj < CAP - 1 -> qa[t * CAP + tj] = qa[t * CAP + tj + 1]; tj++ :: else -> break od;")
            w("  qa[t * CAP + CAP - 1] = 0;")
        w("  qn[t]--")
        w("}")
        w("")
        if self.aging:
            w("/* a world event (a percept) overtakes every message in flight: each ages by one */")
            w("inline age() {")
            w("  ti = 0;")
            w(f"  do :: ti < {NT} ->")
            w("       tj = 0;")
            w("       do :: tj < qn[ti] -> qa[ti * CAP + tj]++; tj++ :: else -> break od;")
            w("       ti++")
            w("     :: else -> break od")
            w("}")
            w("")
        self._settle(w)
        if self.response:
            self._probe(w)
        self._check(w, fifo_assert, deadlock_assert)
        self._init(w)
        text = "\n".join(out) + "\n"
        return PromelaModel(text, m, self.asserts, self.props, self.groups, self.tracked)

    def _gait_of(self, k: int) -> str:
        """The gait raiser ``k`` starts and stays in: the model's start gait, or the node's ``gait`` parameter."""
        if self.m.start_gait is not None:
            return self.m.start_gait
        return str(self.g.node(self.sem.node_ids[k]).param("gait", FREE_GAIT))

    def _gait(self) -> str:
        return ", ".join(dict.fromkeys(self._gait_of(k) for k in self.raisers)) or "none (no raise_legs)"

    def _settle(self, w) -> None:
        sem, L = self.sem, self.L
        w("/* after every event: memories follow activations, then every sender sends what changed */")
        w("inline settle() {")
        for r, k in enumerate(self.raisers):
            sig = [self.reg(e) for e in sem.signals_in[k]]
            signalled = "(" + " || ".join(sig) + ")" if sig else "0"
            w(f"  /* {sem.node_ids[k]}: RAISE -> MOVE once the group is free; a signal counts only if seen"
              " disabled in MOVE (armed) */")
            w("  if")
            w(f"  :: {self.act(k)} ->")
            w(f"     if :: rl_stage[{r}] == 0 && rl_grp[{r}] != 0 && {self.all_in(f'rl_grp[{r}]', _FREE)} ->"
              f" rl_stage[{r}] = 1 :: else -> skip fi;")
            w(f"     if :: rl_stage[{r}] == 1 && !rl_armed[{r}] && !{signalled} -> rl_armed[{r}] = 1"
              " :: else -> skip fi;")
            w(f"     if :: rl_stage[{r}] == 1 && rl_armed[{r}] && {signalled} -> rl_stage[{r}] = 2;"
              f" rl_armed[{r}] = 0 :: else -> skip fi")
            w("  :: else -> skip")
            w("  fi;")
        for j, k in enumerate(self.movers):
            w(f"  /* {sem.node_ids[k]}: moved resets when inactive */")
            w(f"  if :: !{self.act(k)} && mb_moved[{j}] -> mb_moved[{j}] = 0 :: else -> skip fi;")
        for j, k in enumerate(self.lowerers):
            capture = " + ".join(f"((phase[{i}] != SUPPORT) << {i})" for i in range(L))
            w(f"  /* {sem.node_ids[k]}: captures the legs not supporting when it becomes active */")
            w(f"  if :: {self.act(k)} && !ll_has[{j}] -> ll_has[{j}] = 1; ll_low[{j}] = {capture}")
            w(f"     :: !{self.act(k)} && ll_has[{j}] -> ll_has[{j}] = 0; ll_low[{j}] = 0")
            w("     :: else -> skip fi;")
        for t, e in enumerate(self.tracked):
            link = self.g.edge(e)
            s = sem.src[e]
            cond = self.expr(link.when, s) if link.when is not None else "1"
            want = self.act(s) if cond == "1" else f"({self.act(s)} && {cond})"
            w(f"  wnt[{t}] = {want};  /* {link.kind.value} {link.src} -> {link.dst} */")
        w("  /* a changed value is appended; into a full FIFO, it cancels the undelivered last message instead */")
        w("  ti = 0;")
        w("  do")
        w("  :: ti < %d ->" % len(self.tracked))
        w("     if :: wnt[ti] != out[ti] ->")
        cancel_age = " qa[ti * CAP + qn[ti]] = 0;" if self.aging else ""
        w("          if :: qn[ti] >= CAP -> qn[ti]--; qv[ti * CAP + qn[ti]] = 0;" + cancel_age
          + " if :: ovf == 0 -> ovf = ti + 1"
          " :: else -> skip fi")
        w("             :: else -> qv[ti * CAP + qn[ti]] = wnt[ti]; qn[ti]++ fi;")
        w("          out[ti] = wnt[ti]")
        w("        :: else -> skip fi;")
        w("     ti++")
        w("  :: else -> break")
        w("  od")
        w("}")
        w("")

    def _state_arrays(self) -> list[tuple[str, str, int]]:
        """(type, name, size) of every array a delivery and settle() may change."""
        n, CAP = max(len(self.tracked), 1), self.cap
        nr, nm, nl = (max(len(x), 1) for x in (self.raisers, self.movers, self.lowerers))
        out = [("bool", "reg", n), ("bool", "out", n), ("bool", "qv", n * CAP), ("byte", "qn", n)]
        if self.aging:
            out.append(("byte", "qa", n * CAP))
        out += [(self.mask_t, "rl_grp", nr), (self.mask_t, "rl_prev", nr), ("byte", "rl_stage", nr),
                ("bool", "rl_armed", nr), ("bool", "mb_moved", nm), ("bool", "ll_has", nl), (self.mask_t, "ll_low", nl)]
        return out

    def _probe(self, w) -> None:
        """``probe()``: ``responded`` = some schedule of at most ``response_bound`` deliveries (each with its
        settle()) leaves every move_body inactive, searched depth first over saved copies of the state and
        restored after: the native ``verify.search._bump_response``, which searches the same schedules."""
        bound, NT = self.m.response_bound, len(self.tracked)
        arrays = self._state_arrays()
        w("#define MOVING (" + " || ".join(self.act(k) for k in self.movers) + ")")
        for level in range(bound):
            for typ, name, size in arrays:
                w(f"hidden {'byte' if typ == 'bool' else typ} sv{level}_{name}[{size}];")
            for what, (a, b) in (("save", ("sv{l}_{x}", "{x}")), ("restore", ("{x}", "sv{l}_{x}"))):
                w(f"inline {what}{level}() {{")
                for typ, name, size in arrays:
                    dst, src = a.format(l=level, x=name), b.format(l=level, x=name)
                    w(f"  pi = 0; do :: pi < {size} -> {dst}[pi] = {src}[pi]; pi++ :: else -> break od;")
                w("  skip")
                w("}")

        def level(l: int, pad: str) -> None:
            v = f"pt{l}"
            w(f"{pad}save{l - 1}();")
            w(f"{pad}{v} = 0;")
            w(f"{pad}do")
            w(f"{pad}:: {v} < {NT} && !responded ->")
            w(f"{pad}   if")
            w(f"{pad}   :: qn[{v}] > 0 ->")
            w(f"{pad}      deliver({v}); settle();")
            w(f"{pad}      if")
            w(f"{pad}      :: !MOVING -> responded = 1")
            if l < bound:
                w(f"{pad}      :: else ->")
                level(l + 1, pad + "         ")
            else:
                w(f"{pad}      :: else -> skip")
            w(f"{pad}      fi;")
            w(f"{pad}      restore{l - 1}()")
            w(f"{pad}   :: else -> skip")
            w(f"{pad}   fi;")
            w(f"{pad}   {v}++")
            w(f"{pad}:: else -> break")
            w(f"{pad}od")

        w("inline probe() {")
        w("  responded = 0;")
        w("  povf = ovf;")
        if bound > 0 and NT:
            level(1, "  ")
            w("  ;")
        w("  ovf = povf")
        w("}")
        w("")

    def _check(self, w, fifo_assert: int, deadlock_assert: int) -> None:
        w("/* the properties, after every event; each property reports once (the first violation found) */")
        w("inline check() {")
        for a, (name, text, _) in enumerate(self.asserts):
            f = self.flag[name]
            # the report guard: the first violation found only, or (report_once off) every one
            first, mark = (f"!reported[{f}] && ", f" reported[{f}] = 1;") if self.report_once else ("", "")
            if name == "bounded-fifo":
                w(f"  /* {a}: bounded-fifo: no send finds its link's FIFO full */")
                w(f"  if :: ovf != 0 -> printf(\"HX overflow %d\\n\", ovf - 1) :: else -> skip fi;")
                w(f"  if :: ovf != 0{' && ' + first[:-4] if first else ''} ->{mark}"
                  f" assert(hx[{a}] || REPLAY_ON || ovf == 0) /* bounded-fifo */")
                w("     :: else -> skip fi;")
                continue
            if name == "bump-response":
                w(f"  /* {a}: bump-response: after a bump while move_body is active, some schedule of at most"
                  f" {self.m.response_bound} deliveries inactivates it (probe) */")
                w(f"  if :: {first}bumped && MOVING -> probe();")
                w(f"        if :: !responded ->{mark} assert(hx[{a}] || REPLAY_ON || responded) /* bump-response */"
                  " :: else -> skip fi")
                w("     :: else -> skip fi;")
                w("  bumped = 0;")
                continue
            if name == "no-deadlock":
                # Written out where check() is used, after it: NETEV is too long for an inline's body.
                w(f"  /* {a}: no-deadlock: after check(), see NODEADLOCK */")
                self.deadlock_check = (f"if :: {first}!NETEV ->{mark}"
                                       f" assert(hx[{a}] || REPLAY_ON || NETEV) /* no-deadlock */ :: else -> skip fi")
                continue
            inv = next(c for c in self.m.inv.compiled if c.name == name and c.text == text)
            ok = self.expr(text, None)
            ok = f"!{ok}" if inv.never else ok
            w(f"  /* {a}: {name}: {'never' if inv.never else 'always'} {_c(text)} */")
            w(f"  if :: {first}!({ok}) ->{mark}"
              f" assert(hx[{a}] || REPLAY_ON || {ok}) /* {name} */")
            w("     :: else -> skip fi;")
        w("  ovf = 0")
        w("}")
        w("")

    def _events(self) -> list[_Option]:
        """One option per event class of :meth:`verify.model.Model.events`: guard, effect, marker, environment?"""
        m, sem, g, L = self.m, self.sem, self.g, self.L
        env = m.environment
        out: list[_Option] = []
        for t, e in enumerate(self.tracked):
            link = g.edge(e)
            out.append(_Option(f"qn[{t}] > 0", f"deliver({t})", f"deliver {e}",
                               f"deliver {link.kind.value} {link.src} -> {link.dst}"))
        # max_delay 0: percepts only while nothing is in flight; k > 0: while no message has aged k; they age all
        quiet = "QUIET && " if m.max_delay == 0 else "!AGED && " if self.aging else ""
        aged = "; age()" if self.aging else ""
        env_on = env.bumps or env.slips
        for leg in range(L):
            up, down = self.up(leg), self.down(leg)
            ph = f"phase[{leg}]"
            opts = [
                ("lift", f"{up} && !{down} && ({ph} == SUPPORT || {ph} == LOWERING)", f"{ph} = LIFTING", False),
                ("clear", f"{up} && !{down} && {ph} == LIFTING", f"{ph} = FREE", False),
                ("descend", f"{down} && !{up} && ({ph} == LIFTING || {ph} == FREE)", f"{ph} = LOWERING", False),
                ("touchdown", f"{down} && !{up} && {ph} == LOWERING", f"{ph} = SUPPORT; bump[{leg}] = 0", False),
            ]
            if env_on and env.slips:
                guard = f"{ph} == SUPPORT && !{up}"
                if env.guarded_slips:
                    guard += " && " + self._slip_guard(leg)
                opts.append(("slip", guard, f"{ph} = LOWERING", True))
            if env_on and env.bumps:
                opts.append(("bump", f"{up} && {ph} == FREE && !bump[{leg}]",
                             f"bump[{leg}] = 1" + ("; bumped = 1" if self.response else ""), True))
            opts.append(("unbump", f"{up} && bump[{leg}]", f"bump[{leg}] = 0", False))
            for name, guard, body, environmental in opts:
                out.append(_Option(f"{quiet}{guard}", body + aged, f"percept {name} {leg}", f"percept {name} leg {leg}",
                                   environmental))
        for j, k in enumerate(self.movers):
            out.append(_Option(f"{quiet}{self.act(k)} && !mb_moved[{j}]", f"mb_moved[{j}] = 1{aged}", f"stroke_done {k}",
                               f"percept stroke_done {sem.node_ids[k]}"))
        for r, k in enumerate(self.raisers):
            for target, cond in self._advances(k):
                base = f"{self.act(k)} && rl_stage[{r}] == {_LOWER} && {self.all_in(f'rl_grp[{r}]', _SUPPORT)}"
                out.append(_Option(f"{base} && {cond}", f"rl_prev[{r}] = rl_grp[{r}]; rl_grp[{r}] = {target};"
                                   f" rl_stage[{r}] = {_RAISE}; rl_armed[{r}] = 0", f"advance {k} {target}",
                                   f"{sem.node_ids[k]} advances to legs {list(self.groups[target])}"))
        return out

    def _start(self, w) -> None:
        """The native start state (``Model.initial``: the quiescent start of ``hexnet.semantics``) as values."""
        m, sem, CAP = self.m, self.sem, self.cap
        start = m.initial().net
        w("    /* the start state: hexnet.semantics' quiescent start (every message the initial configuration sends")
        w("       delivered, lowest link first), as the native checker computes it; zero values are omitted */")
        for t, e in enumerate(self.tracked):
            vals = [f"reg[{t}] = 1" if start.regs[e] else "", f"out[{t}] = 1" if start.out[e] else ""]
            q = start.chans[e]
            if len(q) > CAP:
                raise UsageError(f"link #{e} starts with {len(q)} messages in flight, above messages.capacity")
            vals += [f"qv[{t * CAP + i}] = 1" for i, v in enumerate(q) if v]
            if q:
                vals.append(f"qn[{t}] = {len(q)}")
            vals = [v for v in vals if v]
            if vals:
                w("    " + "; ".join(vals) + ";")
        for i, p in enumerate(start.phase):
            if int(p) != _SUPPORT:
                w(f"    phase[{i}] = {int(p)};")
            if start.bump[i]:
                w(f"    bump[{i}] = 1;")
        stages = {Stage.RAISE: _RAISE, Stage.MOVE: _MOVE, Stage.LOWER: _LOWER}
        for r, k in enumerate(self.raisers):
            mem = start.mem[k]
            w(f"    rl_grp[{r}] = {_mask(mem.group)}; rl_prev[{r}] = {_mask(mem.previous)};"
              f" rl_stage[{r}] = {stages[mem.stage]}; rl_armed[{r}] = {int(mem.armed)};"
              f"  /* {sem.node_ids[k]}: legs {list(mem.group)}, after {list(mem.previous)}, {mem.stage.value} */")
        for j, k in enumerate(self.movers):
            if start.mem[k].moved:
                w(f"    mb_moved[{j}] = 1;")
        for j, k in enumerate(self.lowerers):
            low = start.mem[k].lowering
            if low is not None:
                w(f"    ll_has[{j}] = 1; ll_low[{j}] = {_mask(low)};")

    def _init(self, w) -> None:
        m, L = self.m, self.L
        w("init {")
        w("  d_step {")
        for mask in range(1 << L):
            support = tuple(i for i in range(L) if mask >> i & 1)
            if m.inv.margin(support) >= m.inv.min_margin:
                w(f"    stable_tab[{mask}] = 1;")
        self._start(w)
        w("    ovf = 0;")
        w("    check()" + (";" if self.deadlock_check else ""))
        if self.deadlock_check:
            w("    " + self.deadlock_check)
        w("  };")
        w("  /* one option per event class: its guard is the event's enabling condition; the loop blocks only when")
        w("     no event at all is possible, which the no-deadlock assertion (NETEV) has already reported */")
        w("  do")
        w("  :: atomic {")
        w("     if")
        for ev in self.events:
            w(f"     :: d_step {{ {ev.guard} -> {ev.body}; printf(\"HX {ev.marker}\\n\") }}  /* {_c(ev.comment)}"
              + (" (environment)" if ev.env else "") + " */")
        w("     fi;")
        w("     d_step { settle(); check()" + (f"; {self.deadlock_check} }}" if self.deadlock_check else " }"))
        w("     }")
        w("  od")
        w("}")

    def _slip_guard(self, leg: int) -> str:
        # Model._slip_allowed: one lost foothold at a time, and only under standing, unselected, unexhibited neighbours.
        L = self.L
        parts = [f"(phase[{i}] == SUPPORT || {self.selected_any(i)})" for i in range(L)]
        for j in self.sem._adjacent[leg]:
            parts.append(f"phase[{j}] == SUPPORT && !{self.up(j)} && !{self.selected_any(j)}")
        return "(" + " && ".join(parts) + ")"

    def _advances(self, k: int) -> list[tuple[int, str]]:
        """Per target group mask, the condition (beyond the common guard) under which raise_legs may advance to it.

        The gait's order is static, so per current group the rule is fixed: the next group of the gait (if
        disjoint, and only once it supports), the first disjoint group (a group outside the gait), or the free
        gait's choices (a single supporting leg not just recovered whose neighbours support). Under
        ``remember_last: false`` "disjoint" and "not just recovered" are dropped, as in the semantics.
        """
        r = self.raisers.index(k)
        gait = self._gait_of(k)
        groups = [tuple(x) for x in self.sem.gait_groups.get(gait, ())]
        remember = self.sem.remembers_last[k]  # remember_last: false, no choice avoids the group just recovered
        conds: dict[int, list[str]] = {}

        def add(target: int, cond: str) -> None:
            conds.setdefault(target, []).append(cond)

        def free_rule(cur: int, at: str) -> None:
            for leg in range(self.L):
                if remember and cur >> leg & 1:
                    continue
                c = self.all_phase((leg,) + tuple(self.sem._adjacent[leg]), _SUPPORT)
                add(1 << leg, f"{at}{c}")

        for cur in sorted(self.groups):
            at = f"rl_grp[{r}] == {cur} && "
            if not groups:
                free_rule(cur, at)
                continue
            cur_t = self.groups[cur]
            last = set(cur_t) if remember else set()
            if cur_t in groups:
                nxt = groups[(groups.index(cur_t) + 1) % len(groups)]
                if not set(nxt) & last:
                    add(_mask(nxt), at + self.all_phase(nxt, _SUPPORT))
                    continue
            first = next((x for x in groups if not set(x) & last), None)
            if first is not None:
                add(_mask(first), at + self.all_phase(first, _SUPPORT))
            else:
                free_rule(cur, at)
        return [(t, "(" + " || ".join(f"({c})" for c in cs) + ")") for t, cs in sorted(conds.items())]


@dataclass(frozen=True)
class _Option:
    """One option of init's event loop."""

    guard: str
    body: str
    marker: str  # printed as 'HX <marker>' and parsed back by parse_trail
    comment: str
    env: bool = False  # a bump or a slip: does not count against no-deadlock


def _mask(group) -> int:
    out = 0
    for i in group:
        out |= 1 << i
    return out


def _c(text: str) -> str:
    """Text safe inside a C comment."""
    return text.replace("*/", "* /").replace("/*", "/ *")


def parse_trail(pm: PromelaModel, output: str) -> tuple[list[Event], int | None]:
    """The events of a ``spin -DREPLAY -t`` run and the graph edge that overflowed last (None: none)."""
    sem = pm.model.sem
    events: list[Event] = []
    edge: int | None = None
    for line in output.splitlines():
        words = line.split()
        if "HX" not in words:
            continue
        words = words[words.index("HX") + 1:]
        if len(words) < 2:
            continue
        if words[0] == "deliver":
            events.append(Event.deliver(int(words[1])))
        elif words[0] == "percept":
            events.append(Event.sense(Percept(words[1]), int(words[2])))
        elif words[0] == "stroke_done":
            events.append(Event.sense(Percept.STROKE_DONE, node=sem.node_ids[int(words[1])]))
        elif words[0] == "advance":
            events.append(Event.advance(sem.node_ids[int(words[1])], pm.groups[int(words[2])]))
        elif words[0] == "overflow":
            edge = pm.tracked[int(words[1])]
    return events, edge
