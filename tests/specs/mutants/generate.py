"""Generate the seeded-bug specs in this folder from spec/hexapod.yaml: python tests/specs/mutants/generate.py (from the repo root)."""
import pathlib
base = pathlib.Path("spec/hexapod.yaml").read_text()
L = {
 "free_contact": '  - {from: "free_leg[i]", to: "contact_leg[i]", kind: inhibit, for: "i in legs"}\n',
 "contact_free": '  - {from: "contact_leg[i]", to: "free_leg[i]", kind: inhibit, for: "i in legs"}\n',
 "raise_contact": '  - {from: raise_legs, to: "contact_leg[i]", kind: inhibit, for: "i in legs", when: "selected(i) and not placing"}\n',
 "bump": '  - {from: "free_leg[i]", to: move_body, kind: inhibit, for: "i in legs", when: "bump(i)"}\n',
 "support_inh": '  - {from: support, to: "free_leg[j]", kind: inhibit, for: "i in legs, j in adjacent(i)", when: "free(i)"}\n',
 "support_exh": '  - {from: support, to: "contact_leg[j]", kind: exhibit, for: "i in legs, j in adjacent(i)", when: "free(i)"}\n',
 "raise_free": '  - {from: raise_legs, to: "free_leg[i]", kind: exhibit, for: "i in legs", when: "selected(i) and not placing"}\n',
 "raise_move": '  - {from: raise_legs, to: move_body, kind: exhibit, when: moving}\n',
 "move_lower": '  - {from: move_body, to: lower_legs, kind: exhibit, when: moved}\n',
 "lower_raise": '  - {from: lower_legs, to: raise_legs, kind: exhibit}\n',
}
for v in L.values():
    assert v in base, v
M = {
 "no_support": ("support's links removed (section 3.1's rule gone)", "adjacent-never-both-free",
                [(L["support_inh"], ""), (L["support_exh"], "")]),
 "support_exhibits": ("support's inhibit of the neighbours' free_leg swapped for an exhibit", "adjacent-never-both-free",
                [(L["support_inh"], L["support_inh"].replace("kind: inhibit", "kind: exhibit"))]),
 "arbitration_exhibit": ("contact_leg exhibits its free_leg instead of inhibiting it (inhibit and exhibit swapped)",
                "free-contact-exclusive", [(L["contact_free"], L["contact_free"].replace("kind: inhibit", "kind: exhibit"))]),
 "paper_literal": ("only free_leg inhibits contact_leg (the paper taken literally, no arbitration back)",
                "free-contact-exclusive", [(L["contact_free"], ""), (L["raise_contact"], "")]),
 "no_bump_reflex": ("the bump inhibit of move_body dropped", "bump-response", [(L["bump"], "")]),
 "late_bump_reflex": ("the bump inhibit of move_body sent only once the body has moved", "bump-response",
                [(L["bump"], L["bump"].replace('when: "bump(i)"', 'when: "bump(i) and free(0) and free(1)"'))]),
 "gait_adjacent": ("a gait that lifts legs 0 and 1 together: support holds leg 1 down, so the step never completes", "no-deadlock",
                [("    groups: [[2], [1], [0], [5], [4], [3]]\n", "    groups: [[0, 1], [2, 3], [4, 5]]\n")]),
 "gait_adjacent_no_support": ("a gait that lifts legs 0 and 1 together, and no support behavior to stop it",
                "adjacent-never-both-free",
                [("    groups: [[2], [1], [0], [5], [4], [3]]\n", "    groups: [[0, 1], [2, 3], [4, 5]]\n"),
                 (L["support_inh"], ""), (L["support_exh"], "")]),
 "gait_one_side": ("a gait that lifts the whole left side, then the right: support blocks it", "no-deadlock",
                [("    groups: [[2], [1], [0], [5], [4], [3]]\n", "    groups: [[0, 1, 2], [3, 4, 5]]\n")]),
 "no_lower_signal": ("lower_legs never signals raise_legs: the step cycle cannot close", "no-deadlock",
                [(L["lower_raise"], "")]),
 "no_moved_signal": ("move_body never signals lower_legs", "no-deadlock", [(L["move_lower"], "")]),
 "no_move_body": ("raise_legs never exhibits move_body", "no-deadlock", [(L["raise_move"], "")]),
 "never_release_contact": ("raise_legs does not inhibit the contact_leg it raises: no leg can ever lift",
                "every-leg-recovers", [(L["raise_contact"], "")]),
 "long_stride": ("a stride of 0.40 m: the wave gait's five-leg support no longer holds the CoG margin",
                "cog-in-support", [("    stride: 0.24 m          # at most about half the body length (0.30 m leaves no margin)\n",
                                    "    stride: 0.40 m\n")]),
 "late_support": ("support's inhibit of a neighbour's free_leg is sent only once that neighbour is already free "
                "(the async race: it arrives after the lifted leg has left the ground)", "adjacent-never-both-free",
                [(L["support_inh"], L["support_inh"].replace('when: "free(i)"', 'when: "free(i) and free(j)"'))]),
 "tiny_fifo": ("one-message FIFOs: a send finds its link full", "bounded-fifo",
                [("messages: {capacity: 4,", "messages: {capacity: 1,")]),
 "no_last_leg_memory": ("raise_legs in the free gait without its memory of the last legs moved "
                "(remember_last: false): it may recover the leg it has just put down", "no-leg-recovered-twice",
                [("      gait: {default: wave, choices: [wave, tetrapod, tripod, free], doc: gait pattern (section 5)}\n",
                  "      gait: {default: free, choices: [wave, tetrapod, tripod, free], doc: gait pattern (section 5)}\n"
                  "      remember_last: {default: false, doc: the mutation (default true)}\n")]),
}
out = pathlib.Path("tests/specs/mutants")
for name, (doc, prop, subs) in M.items():
    text = base
    for a, b in subs:
        assert a in text, (name, a)
        text = text.replace(a, b, 1)
    text = text.replace("name: hexapod\n", f"name: mutant-{name.replace('_', '-')}\n", 1)
    head = f"# Seeded bug (tests/specs/mutants): {doc}.\n# hexnet check must reject it with property {prop}.\n"
    text = text.replace("# yaml-language-server: $schema=../src/hexnet/spec/schema.json\n",
                        "# yaml-language-server: $schema=../../../src/hexnet/spec/schema.json\n" + head, 1)
    (out / f"{name}.yaml").write_text(text)
(out / "EXPECTED").write_text("".join(f"{n} {p}\n" for n, (d, p, s) in M.items()))
