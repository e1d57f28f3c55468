# The two commands a new user needs: `make demo` and `make test`.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
OUT    ?= out

.PHONY: demo test bench soak mutation lint-specs clean help

help:
	@echo "make demo   - create .venv, install, lint, check, draw and walk spec/hexapod.yaml into $(OUT)/"
	@echo "make test   - create .venv, install, run the whole test suite"
	@echo "make bench  - run the benchmarks under bench/ (JSON on stdout)"
	@echo "make soak   - long campaigns: 5,000 random networks (2 to 8 legs) against the reference explorer, 306 native vs SPIN, max_delay 1,"
	@echo "              the seeded-bug budgets over 20 seeds, 1,000 fault walks"
	@echo "make mutation - mutation testing of hexnet.semantics, verify.model and verify.search with mutmut, one worker (docs/mutation.md)"

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

# setup.py builds the C kernel (src/hexnet/_kinematics.c) into src/hexnet; compileall writes the bytecode a
# regular install would have (an editable one otherwise compiles every module on every run where
# PYTHONDONTWRITEBYTECODE is set).
$(STAMP): pyproject.toml setup.py src/hexnet/_kinematics.c | $(BIN)/python
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test,bench]'
	$(BIN)/python -m compileall -q src
	@touch $(STAMP)

demo: $(STAMP)
	@mkdir -p $(OUT)
	$(BIN)/hexnet lint spec/hexapod.yaml spec/dante2.yaml && echo "demo: lint found nothing to report in spec/hexapod.yaml and spec/dante2.yaml"
	$(BIN)/hexnet check spec/hexapod.yaml --format json > $(OUT)/check-hexapod.json || true
	$(BIN)/hexnet check spec/hexapod.yaml
	$(BIN)/hexnet check spec/dante2.yaml --property adjacent-never-both-free --property free-contact-exclusive \
	    --property cog-in-support --property no-leg-recovered-twice --property no-deadlock --property bump-response
	@echo "demo: a seeded bug (tests/specs/mutants/no_support.yaml) and its counterexample:"
	$(BIN)/hexnet check tests/specs/mutants/no_support.yaml --property adjacent-never-both-free \
	    --trace-out $(OUT)/cex.json --trace-plot $(OUT)/cex.png; test $$? -eq 1
	@echo "demo: the same counterexample played on the kinematic robot (the runtime monitor flags it too):"
	$(BIN)/hexnet replay $(OUT)/cex.json --world kinematic --out $(OUT)/cex-world > $(OUT)/cex-world.txt; \
	    rc=$$?; tail -4 $(OUT)/cex-world.txt; test $$rc -eq 1
	$(BIN)/hexnet graph spec/hexapod.yaml -o $(OUT)/hexapod.svg
	$(BIN)/hexnet graph spec/hexapod.yaml -o $(OUT)/hexapod.png
	$(BIN)/hexnet graph spec/hexapod.yaml -o $(OUT)/hexapod.mmd
	$(BIN)/hexnet graph spec/dante2.yaml -o $(OUT)/dante2.svg
	$(BIN)/hexnet terrain --preset rough --seed 7 --size 14x3 --out $(OUT)/terrain
	$(BIN)/hexnet run spec/hexapod.yaml --terrain rough --seed 7 --gait wave --minutes 15 --out $(OUT)/walk
	@echo "demo: verdicts above (JSON in $(OUT)/check-hexapod.json), the mutant's counterexample in $(OUT)/cex.json"
	@echo "      and $(OUT)/cex.png, played on the robot in $(OUT)/cex-world/;"
	@echo "      diagrams in $(OUT)/ (hexapod.svg, hexapod.png, hexapod.mmd, dante2.svg);"
	@echo "      a 15-minute blind wave walk over rough terrain in $(OUT)/walk/ (metrics.json, trace.jsonl,"
	@echo "      leg_heights.png, basogram.png, footfalls.png); the terrain alone in $(OUT)/terrain/"
	$(BIN)/hexnet reproduce --quick --workers 2 --out $(OUT)/reproduce; \
	    echo "demo: the paper's results side by side (quick: 3 seeds, short walks) in $(OUT)/reproduce/report.md"

test: $(STAMP)
	@$(BIN)/python -m pytest -q -p no:cacheprovider $(PYTEST_ARGS); rc=$$?; \
	if [ $$rc -eq 5 ]; then echo "make test: pytest collected no tests" >&2; exit 1; fi; exit $$rc
	$(BIN)/python -m pytest -q -p no:cacheprovider examples/
	@echo "make test: a bounded fault campaign (README, Property campaigns):"
	$(BIN)/hexnet fuzz spec/hexapod.yaml --examples 100 --seed 0 --faults all --gaits wave,tetrapod,tripod,free \
	    --out $(OUT)/fuzz

bench: $(STAMP)
	$(BIN)/python bench/lint.py
	$(BIN)/python bench/run.py
	$(BIN)/python bench/check.py
	$(BIN)/python bench/sim2d.py

soak: $(STAMP)
	HEXNET_SOAK=1 $(BIN)/python -m pytest -q -p no:cacheprovider tests/property/test_verify_reference.py \
	    tests/integration/test_check_mutants.py tests/integration/test_spin_agreement.py \
	    tests/integration/test_fuzz.py tests/property/test_run_properties.py tests/integration/test_check_deletions.py \
	    --hypothesis-show-statistics
	@echo "make soak: with max_delay 1 the shipped hexapod breaks adjacency (a slip's support inhibit overtaken by a lift):"
	$(BIN)/hexnet check spec/hexapod.yaml --max-delay 1 --property adjacent-never-both-free \
	    --first-violation --trace-out $(OUT)/delay1-cex.json > $(OUT)/delay1-cex.txt; test $$? -eq 1
	$(BIN)/hexnet fuzz tests/specs/mutants/no_support.yaml --examples 300 --faults crumble --gaits wave,tetrapod,free --out $(OUT)/fuzz; test $$? -eq 1
	$(BIN)/hexnet fuzz tests/specs/mutants/late_support.yaml --examples 300 --faults crumble --gaits wave,tetrapod,free --out $(OUT)/fuzz; test $$? -eq 1
	@echo "make soak: 1000 walks with every fault kind (README, Property campaigns: no violation expected)"
	$(BIN)/hexnet fuzz spec/hexapod.yaml --examples 1000 --seed 1 --faults all --gaits wave,tetrapod,tripod,free \
	    --out $(OUT)/fuzz

# Not part of `make test`: hours on one busy core (docs/mutation.md). Results stay in mutants/ (`mutmut results`,
# `mutmut show NAME`); a second run only tests mutants not yet tested or of functions changed since.
mutation: $(STAMP)
	@$(BIN)/python -c "import mutmut" 2>/dev/null || $(BIN)/python -m pip install --quiet -e '.[test,bench,mutation]'
	@mkdir -p $(OUT)
	nice -n 10 $(BIN)/mutmut run --max-children 1 > $(OUT)/mutmut-run.txt 2>&1 || { tail -20 $(OUT)/mutmut-run.txt; exit 1; }
	@$(BIN)/mutmut export-cicd-stats > /dev/null
	@$(BIN)/python -c "import json; s = json.load(open('mutants/mutmut-cicd-stats.json')); \
	    keys = ('killed', 'timeout', 'survived', 'no_tests', 'suspicious', 'segfault', 'skipped'); \
	    n = sum(s[k] for k in keys); d = s['killed'] + s['timeout']; \
	    print('make mutation: %d of %d mutants tested; %d killed (%d by a timeout), %.1f %% of those tested; %d survived, %d without tests' \
	          % (n, s['total'], d, s['timeout'], 100.0 * d / max(n, 1), s['survived'], s['no_tests']))"
	@$(BIN)/mutmut results

clean:
	rm -rf $(VENV) $(OUT) build src/*.egg-info src/hexnet/*.so
