"""Located diagnostics and the registry of stable diagnostic codes.

A diagnostic is a value, never an exception: loaders and checks collect them so
one run reports every problem. Codes are stable; ``hexnet lint --explain CODE``
prints the entry of :data:`CODES`.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

__all__ = ["Severity", "Span", "Diagnostic", "CodeInfo", "CODES", "explain", "LOAD_CODES"]


class Severity(enum.Enum):
    """How bad a finding is."""

    ERROR = "error"
    """The spec is wrong: it cannot mean what its author intended."""
    WARNING = "warning"
    """The spec is legal but probably not what was meant."""
    INFO = "info"
    """A remark; never fails a build on its own unless selected."""


@dataclass(frozen=True, slots=True, order=True)
class Span:
    """A position in a source file: 1-based line and column (0 when unknown)."""

    file: str
    line: int = 0
    col: int = 0

    def __str__(self) -> str:
        if self.line <= 0:
            return self.file
        return f"{self.file}:{self.line}:{self.col}"


@dataclass(frozen=True, slots=True)
class Diagnostic:
    """One finding: where, which code, how bad, what is wrong and how to fix it."""

    span: Span
    code: str
    message: str
    severity: Severity = Severity.ERROR
    hint: str | None = field(default=None, compare=False)

    @property
    def path(self) -> str:
        return self.span.file

    @property
    def line(self) -> int:
        return self.span.line

    @property
    def col(self) -> int:
        return self.span.col

    def sort_key(self) -> tuple:
        return (self.span.file, self.span.line, self.span.col, self.code, self.message)

    def format(self) -> str:
        text = f"{self.span}: {self.code} {self.message}"
        if self.hint:
            text += f" ({self.hint})"
        return text

    def to_json(self) -> dict:
        out = {
            "path": self.span.file,
            "line": self.span.line,
            "col": self.span.col,
            "code": self.code,
            "severity": self.severity.value,
            "message": self.message,
        }
        if self.hint:
            out["hint"] = self.hint
        return out


@dataclass(frozen=True, slots=True)
class CodeInfo:
    code: str
    severity: Severity
    title: str
    explanation: str
    example: str = ""


def _c(code: str, severity: Severity, title: str, explanation: str, example: str = "") -> CodeInfo:
    return CodeInfo(code, severity, title, explanation.strip(), example.strip())


E, W = Severity.ERROR, Severity.WARNING

# E0xx (and E105): the file cannot be read as one well-formed YAML mapping (exit 2).
# E1xx: the document breaks the language's schema or types (exit 1).
# E2xx/W2xx: the network, once expanded, is wrong or suspicious.
# E3xx/W3xx: gaits and geometry.  E4xx: invariants.
_ALL = [
    _c("E001", E, "cannot read spec file",
       "The path does not exist, is a directory, or cannot be opened."),
    _c("E002", E, "spec file too large",
       "The file is larger than the size limit (default 10 MB, set with --max-size). "
       "Specs are small; a huge file is almost certainly not a spec.",
       "hexnet lint --max-size 50MB big.yaml"),
    _c("E003", E, "not UTF-8 text",
       "The file holds bytes that are not UTF-8, or NUL bytes (a binary file). "
       "Save the spec as UTF-8."),
    _c("E004", E, "YAML syntax error",
       "The text is not valid YAML: an unclosed bracket or quote, a bad indentation, "
       "or a stray character. The location is where the parser gave up."),
    _c("E005", E, "YAML structure over limits",
       "The document nests too deeply, expands aliases past the node budget (an alias bomb), "
       "or holds more than one document. hexnet refuses it before building anything."),
    _c("E006", E, "tab character in indentation",
       "YAML forbids tabs for indentation. Replace them with spaces."),
    _c("E007", E, "not a spec document",
       "The file is empty, or its top level is not a mapping. A spec is a mapping with at least "
       "'robot' and 'behaviors'."),
    _c("E101", E, "wrong type",
       "A value has the wrong YAML type: for example a list where a mapping is required, "
       "or text where a number is required.",
       "robot: {legs: six}   # legs must be an integer"),
    _c("E102", E, "missing required key",
       "A mapping lacks a key the language requires (for example a link without 'kind')."),
    _c("E103", E, "unknown key",
       "A mapping holds a key the language does not define. Usually a typo; the message "
       "suggests the closest known key."),
    _c("E104", E, "unknown name",
       "A reference names a behavior, kind, gait, leg set or parameter that is not declared.",
       "links:\n  - {from: fre_leg[i], to: contact_leg[i], kind: inhibit}   # did you mean 'free_leg'?"),
    _c("E105", E, "duplicate key",
       "The same key appears twice in one mapping. YAML loaders usually keep the last one "
       "silently; hexnet refuses the ambiguity."),
    _c("W106", W, "YAML 1.1 scalar trap",
       "A plain scalar such as yes, no, on, off, 012 or 1:30 is read by YAML 1.1 loaders as a "
       "boolean or a number. hexnet keeps it as text; quote it, or write true/false or a decimal."),
    _c("E107", E, "invalid expression",
       "A 'for', 'when', 'never' or 'always' expression does not parse, or uses syntax outside "
       "the expression language (attributes, lambdas, comprehensions, assignments)."),
    _c("E108", E, "unknown term in expression",
       "An expression names a function or variable that is not in scope: not a loop variable, "
       "not a leg set, and not a term of the sender's behavior kind."),
    _c("E109", E, "leg index out of range",
       "A leg number is negative or not less than robot.legs."),
    _c("E110", E, "value out of range",
       "A parameter default lies outside its declared range, a range is empty, or a value "
       "that must be positive is not."),
    _c("E111", E, "unit error",
       "A unit is unknown, or a quantity's unit does not match the parameter's declared unit "
       "(for example '5 s' for a length in m).", "lift_height: {default: 5 s, unit: m}"),
    _c("E112", E, "invalid link",
       "A link's kind is not inhibit or exhibit, or it links a behavior to itself."),
    _c("E113", E, "duplicate name",
       "Two behaviors, gaits, invariants or parameters share a name."),
    _c("E201", E, "link to nothing",
       "A link, after template expansion, points at a behavior instance that does not exist "
       "(for example free_leg[6] on a six-legged robot), or its template expands to no link at all."),
    _c("E202", E, "dead behavior",
       "Nothing can exhibit this behavior: no link exhibits it and it is not declared "
       "'exhibited_by: operator'. It can never become active.",
       "behaviors:\n  roll: {exhibited_by: operator}"),
    _c("W203", W, "inhibit cycle can lock",
       "Behaviors inhibit each other in a cycle. If all of them become active together, each "
       "holds the next inhibited and the cycle can lock with none of them active. Two behaviors "
       "of the same leg inhibiting each other (free_leg and contact_leg competing for the leg's "
       "servo, paper section 2.2) are arbitration and are not reported."),
    _c("W204", W, "behavior without effect",
       "The behavior sends no messages and its kind has no servo action: it can be active but "
       "changes nothing."),
    _c("E205", E, "invalid adjacency",
       "An adjacency pair names the same leg twice, a leg out of range, or repeats a pair."),
    _c("W206", W, "behavior never inhibited where the architecture requires it",
       "A free_leg instance does not inhibit the contact_leg of its own leg, so both could drive "
       "the same leg (paper, section 2.2)."),
    _c("W207", W, "per-leg link template leaves out a leg",
       "A link template whose for-clause ranges one variable over legs (a range(...) or a literal "
       "list of leg numbers, used as a leg in the link's ends or its 'when') never takes some leg the "
       "robot has, so the links it makes for the other legs are missing for that one: for example "
       "support's inhibits written for 'i in range(5)' on a six-legged robot leave leg 5's neighbours "
       "unprotected. Write 'i in legs', or name a declared leg set (robot.sets) if the subset is meant. "
       "The checker lists such a template among a counterexample's suspects when the violation involves "
       "a leg it leaves out.",
       'links:\n  - {from: support, to: "free_leg[j]", kind: inhibit, for: "i in range(5), j in adjacent(i)", '
       'when: "free(i)"}   # 6 legs: leg 5 is left out'),
    _c("E301", E, "gait lifts adjacent legs",
       "A gait group lifts two legs that are adjacent, which the support rule forbids "
       "(paper, section 3.1)."),
    _c("E302", E, "gait group unstable",
       "While this group is lifted, the centre of gravity can leave the polygon of the "
       "supporting feet (or comes closer than geometry.min_margin) somewhere in the stride envelope."),
    _c("E303", E, "gait does not cover the legs",
       "A gait's groups must lift every leg exactly once per cycle."),
    _c("W304", W, "gait recovers a leg twice in a row",
       "Consecutive groups (cyclically) share a leg, so a leg would be recovered twice in a row "
       "(paper, section 4.1)."),
    _c("E305", E, "geometry inconsistent",
       "The robot's geometry cannot be built: a length is not positive, the hips do not match "
       "the leg count, or the stride exceeds what the legs can reach."),
    _c("E401", E, "invalid invariant",
       "An invariant needs exactly one of 'never' or 'always', and its terms must be defined."),
]

CODES: dict[str, CodeInfo] = {c.code: c for c in _ALL}
LOAD_CODES = frozenset({"E001", "E002", "E003", "E004", "E005", "E006", "E007", "E105"})
"""Codes that mean the input could not be loaded as one well-formed YAML mapping (exit 2).

Duplicate keys (E105) are here because YAML requires unique keys: such a file is not valid YAML,
even though most loaders accept it."""


def explain(code: str) -> str:
    """The long explanation of ``code``, for ``hexnet lint --explain``."""
    info = CODES[code.upper()]
    text = f"{info.code} ({info.severity.value}): {info.title}\n\n{info.explanation}\n"
    if info.example:
        text += "\nExample:\n" + "\n".join("    " + ln for ln in info.example.splitlines()) + "\n"
    return text
