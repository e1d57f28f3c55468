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
def test_to_line_is_json_dumps_of_to_json(t, body, pitch, roll, feet, phase, contact, margin, gait, events, bumps):
    """Whatever the values (negative zero, ties, inf, nan, ints, unicode), to_line spells what json.dumps would."""
    tick = Tick(t, body, pitch, roll, tuple(feet), tuple(phase), tuple(contact), margin, gait, tuple(events),
                tuple(bumps))
    assert tick.to_line() == json.dumps(tick.to_json(), sort_keys=True)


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
