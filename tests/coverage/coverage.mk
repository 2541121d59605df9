# SPDX-License-Identifier: MIT
# make coverage: line and branch coverage of firmware/ over the unit tests (gcc --coverage,
# gcovr from Debian), per file into docs/coverage.md; HTML with every line in build/cov/.
# The firmware and the tests are built at -O1 with --coverage (no sanitizers: `make test` has
# them); the sim library is the ordinary build (only firmware/ is measured). About 5 minutes.
COV_CFLAGS := -std=c11 -O1 -g --coverage $(WARN) $(FW_INC)
COV_BIN := $(patsubst tests/unit/%.c,$(B)/cov/tests/%,$(TEST_SRC))

$(B)/cov/obj/%.o: %.c $(FW_HDR) $(SIM_HDR) $(TEST_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(COV_CFLAGS) $(SIM_CFLAGS_EXTRA) $(if $(filter tests/%,$<),$(TEST_INC)) -c $< -o $@
$(B)/cov/libqshade.a: $(patsubst %.c,$(B)/cov/obj/%.o,$(FW_SRC))
	@rm -f $@; ar rcs $@ $^
$(B)/cov/tests/%: $(B)/cov/obj/tests/unit/%.o $(B)/libqshade_sim.a $(B)/cov/libqshade.a
	@mkdir -p $(dir $@)
	$(CC) --coverage -o $@ $^ -lcmocka $(SIM_LIBS)

.PHONY: coverage
coverage:
	@command -v gcovr >/dev/null 2>&1 || { \
	  if [ "$$(id -u)" = 0 ]; then echo "coverage: installing gcovr"; \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends gcovr >$(B).cov-deps.log 2>&1 \
	      || { tail -5 $(B).cov-deps.log; exit 1; }; \
	  else echo "coverage: gcovr missing. Run:"; echo "  sudo apt-get install -y gcovr"; exit 1; fi; }
	@$(MAKE) --no-print-directory -j$(JOBS) $(COV_BIN) $(B)/san/qshade-sim
	@find $(B)/cov -name '*.gcda' -delete
	@fail=0; for t in $(COV_BIN); do \
	  echo "coverage: $$t"; $$t >$$t.log 2>&1 || { tail -20 $$t.log; fail=1; }; \
	done; [ $$fail = 0 ] || { echo "coverage: a test failed"; exit 1; }
	@gcovr -r . --object-directory $(B)/cov/obj --filter 'firmware/' --exclude-unreachable-branches \
	  --json-summary-pretty --json-summary $(B)/cov/summary.json --html-details $(B)/cov/index.html \
	  --txt $(B)/cov/summary.txt --print-summary
	@python3 tests/coverage/report.py $(B)/cov/summary.json >docs/coverage.md
	@echo "coverage: docs/coverage.md, build/cov/index.html"
