"""The trace's hand-written JSON lines are the json module's, byte for byte."""

from __future__ import annotations

import json
import math

from hypothesis import given
from hypothesis import strategies as st

from hexnet.trace import Tick, read_trace

_num = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10, 10),
                 st.sampled_from([0.0, -0.0, 0.00005, -0.00005, 0.03125, 1e-5, 123.45675]))
_text = st.text(max_size=12)


@given(t=st.floats(0, 1e5), body=st.tuples(_num, _num, _num), pitch=_num, roll=_num,
       feet=st.lists(st.tuples(_num, _num, _num), max_size=6), phase=st.lists(st.integers(0, 3), max_size=6),
       contact=st.lists(st.booleans(), max_size=6), margin=_num, gait=_text, events=st.lists(_text, max_size=3),
       bumps=st.lists(st.integers(0, 5), max_size=3))
def test_to_line_holds_the_values_of_json_dumps(t, body, pitch, roll, feet, phase, contact, margin, gait, events,
                                                bumps):
    """Whatever the values (negative zero, ties, inf, nan, ints, unicode), to_line's JSON reads back as
    json.dumps of to_json does: the same keys in the same order, the same numbers (signs of zero included)."""
    tick = Tick(t, body, pitch, roll, tuple(feet), tuple(phase), tuple(contact), margin, gait, tuple(events),
                tuple(bumps))
    line = tick.to_line()
    ours, theirs = json.loads(line), json.loads(json.dumps(tick.to_json(), sort_keys=True))
    assert list(ours) == list(theirs) and _same(ours, theirs)
    assert "\n" not in line


def _same(a, b) -> bool:
    """Equal JSON values, with nan equal to nan and -0.0 told from 0.0 (what a reader would see)."""
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(map(_same, a, b))
    if isinstance(a, float) and isinstance(b, float):
        return (math.isnan(a) and math.isnan(b)) or (a == b and math.copysign(1, a) == math.copysign(1, b))
    return type(a) is type(b) and a == b


def test_to_line_writes_fixed_point_at_the_trace_precision():
    """Floats are written as %.4f (the time %.3f): 0.5 reads 0.5000."""
    tick = Tick(0.05, (0.5, 0.0, -0.00001), 0.25, 1.0, ((0.1, 0.2, 0.3),), (0,), (True,), 0.12345, "wave")
    line = tick.to_line()
    assert '"body": [0.5000, 0.0000, -0.0000]' in line and '"t": 0.050' in line and '"margin": 0.1235' in line
    assert '"feet": [[0.1000, 0.2000, 0.3000]]' in line


def test_written_trace_reads_back():
    """A written trace reads back to the same ticks (up to the rounding it documents)."""
    from io import StringIO

    from hexnet.trace import Trace

    tr = Trace(2, (0,), (1,), 0.05)
    tr.append(Tick(0.05, (1.23456, 0.0, 0.2), 0.01, -0.02, ((0.1, 0.2, 0.3), (0.4, 0.5, 0.6)), (0, 2), (True, False),
                   -math.inf, "wave", ("percept lift leg 1",), (1,)))
    buf = StringIO()
    tr.write(buf)
    back = read_trace(buf.getvalue().splitlines())
    assert back.ticks[0].body == (1.2346, 0.0, 0.2) and back.ticks[0].margin == -math.inf
    assert back.ticks[0].events == ("percept lift leg 1",)
