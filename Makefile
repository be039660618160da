# tmfreq - natural frequencies of elastic planar linkages (transfer matrix method)
#
#   make            build build/tmfreq
#   make test       unit tests (cmocka) + command-line tests
#   make asan       the same suite built with AddressSanitizer + UBSan
#   make demo       crank-angle sweep of the bundled four-bar, with a plot
#   make bench      benchmarks (scripts/bench.sh); make bench-scaling: cost growth
#   make lint       kernels include no stdio and never exit
#   make fuzz       libFuzzer run over case files and commands (FUZZ_TIME=60 s)
#   make failalloc  every allocation made to fail in turn (tests/cli/failalloc.sh)
#   make install PREFIX=/usr/local [DESTDIR=...]   (make uninstall: the same)
#
# User CFLAGS are added after the project's warnings, never replacing them.
# WERROR=0 turns -Werror off.  SANITIZER=address,undefined builds with them.

PREFIX   ?= /usr/local
BUILD    ?= build
WERROR   ?= 1
SANITIZER ?=

CC       ?= cc
PKGS     := gsl lapacke
WARN     := -Wall -Wextra -pedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
            -Wpointer-arith -Wcast-qual -Wwrite-strings -Wformat=2 -Wvla
ifeq ($(WERROR),1)
WARN     += -Werror
endif
OPENMP   ?= -fopenmp
BASEFLAGS := -std=c11 -D_POSIX_C_SOURCE=200809L -O2 -g -Iinclude -Isrc $(WARN) $(OPENMP)
ifneq ($(SANITIZER),)
BASEFLAGS += -fsanitize=$(SANITIZER) -fno-omit-frame-pointer -fno-sanitize-recover=all
LDSAN     := -fsanitize=$(SANITIZER)
endif
LDSAN    += $(OPENMP)
# MUMPS, Debian's sequential build (libmumps-seq-dev): src/sparse.c
MUMPS_CFLAGS := -I/usr/include/mumps_seq
MUMPS_LIBS   := -ldmumps_seq -lmumps_common_seq -lmpiseq_seq -lpord_seq
ALLCFLAGS = $(BASEFLAGS) $(shell pkg-config --cflags $(PKGS) 2>/dev/null) $(MUMPS_CFLAGS) $(CFLAGS)
LIBS      = $(shell pkg-config --libs $(PKGS) 2>/dev/null) $(MUMPS_LIBS) -llapack -lblas -lcsv -lm
TESTLIBS  = $(shell pkg-config --libs cmocka 2>/dev/null || echo -lcmocka)

SRC      := $(filter-out src/main.c,$(wildcard src/*.c))
OBJ      := $(SRC:src/%.c=$(BUILD)/obj/%.o)
TESTSRC  := $(wildcard tests/test_*.c)
TESTBIN  := $(TESTSRC:tests/%.c=$(BUILD)/tests/%)
BENCHBIN := $(BUILD)/bench/bench_sweep $(BUILD)/bench/bench_accuracy
LIB      := $(BUILD)/libtmfreq.a
BIN      := $(BUILD)/tmfreq

.PHONY: all test quick suite asan demo bench bench-scaling lint clean deps valgrind valgrind-cli valgrind-cli-quick
all: $(BIN)

$(BUILD)/obj/%.o: src/%.c | $(BUILD)/obj
	$(CC) $(ALLCFLAGS) -MMD -MP -c $< -o $@

$(BUILD)/obj/main.o: src/main.c | $(BUILD)/obj
	$(CC) $(ALLCFLAGS) -MMD -MP -c $< -o $@

$(LIB): $(OBJ)
	rm -f $@ && ar rcs $@ $^

$(BIN): $(BUILD)/obj/main.o $(LIB)
	$(CC) $(LDSAN) $(LDFLAGS) -o $@ $^ $(LIBS)

$(BUILD)/tests/%: tests/%.c tests/testutil.h $(LIB) | $(BUILD)/tests
	$(CC) $(ALLCFLAGS) -DTF_SOURCE_DIR='"$(CURDIR)"' -MMD -MP -o $@ $< $(LIB) $(LDSAN) $(LDFLAGS) $(TESTLIBS) $(LIBS)

$(BUILD)/obj $(BUILD)/tests:
	mkdir -p $@

# The unit tests print cmocka's own summary per program; tests/run.sh adds up
# every program and the command-line tests and ends with
# "N passed, N failed, N skipped".
# `make test` installs missing packages, runs the suite, then the same suite
# under AddressSanitizer + UBSan.  `make quick`: the plain suite only.
test: deps
	@$(MAKE) --no-print-directory suite
	@$(MAKE) --no-print-directory BUILD=build-asan SANITIZER=address,undefined suite

quick: deps
	@$(MAKE) --no-print-directory suite

# the benchmark programs are built too, so that a change that breaks them fails here
suite: $(BIN) $(TESTBIN) $(BENCHBIN) $(BUILD)/tmfreq-failalloc
	@sh tests/run.sh $(BUILD)

asan: deps
	@$(MAKE) --no-print-directory BUILD=build-asan SANITIZER=address,undefined suite

valgrind: $(BIN) $(TESTBIN)
	@VALGRIND="valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite --show-possibly-lost=no" sh tests/run.sh $(BUILD)

# the input-handling and command tests with the binary under valgrind (~7 min);
# -quick: the first run of each command and every 8th run under valgrind (~1 min)
valgrind-cli: $(BIN)
	@sh scripts/install-deps.sh valgrind
	@sh tests/valgrind-cli.sh $(BUILD)

valgrind-cli-quick: $(BIN)
	@sh scripts/install-deps.sh valgrind
	@VALGRIND_EVERY=8 sh tests/valgrind-cli.sh $(BUILD)

# ---- fuzzing (docs/reliability.md) -----------------------------------------
# tests/fuzz/fuzz_case.c built with clang -fsanitize=fuzzer,address,undefined
# in build-fuzz (no OpenMP: the target runs one thread); make fuzz runs it
# for FUZZ_TIME seconds from a corpus seeded with cases/ and tests/bad/.
FUZZ_BUILD := build-fuzz
FUZZ_TIME  ?= 60
FUZZ_BIN   := $(FUZZ_BUILD)/fuzz_case
# make fuzz-ci (.ci/run): 60 s, seed 1, going on after timeouts and
# running out of memory (listed at the end), stopping at a crash or a
# sanitizer report.
# make fuzz-coverage: llvm-cov's line and branch coverage of the corpus.
.PHONY: fuzz fuzz-build fuzz-ci fuzz-coverage
fuzz-coverage:
	@sh tests/fuzz/coverage.sh
fuzz-ci:
	@$(MAKE) --no-print-directory fuzz FUZZ_TIME=60 FUZZ_FLAGS="-seed=1 -fork=1 -ignore_timeouts=1 -ignore_ooms=1"

fuzz: deps
	@sh scripts/install-deps.sh clang libclang-rt-dev
	@$(MAKE) --no-print-directory fuzz-build
	@FUZZ_TIME=$(FUZZ_TIME) FUZZ_FLAGS="$(FUZZ_FLAGS)" sh tests/fuzz/run.sh $(FUZZ_BIN)

fuzz-build:
	@$(MAKE) --no-print-directory BUILD=$(FUZZ_BUILD) CC=clang OPENMP= \
	    SANITIZER=fuzzer-no-link,address,undefined CFLAGS="$(CFLAGS) -Wno-unknown-pragmas" $(FUZZ_BIN)

$(BUILD)/fuzz_case: tests/fuzz/fuzz_case.c $(LIB)
	$(CC) $(ALLCFLAGS) -fsanitize=fuzzer -o $@ $< $(LIB) -fsanitize=fuzzer,address,undefined $(LDFLAGS) $(LIBS)

# ---- allocation failure injection (docs/reliability.md) ---------------------
# tmfreq linked with tests/failalloc.c and --wrap: TF_FAIL_ALLOC=K makes the
# K-th allocation of the project's own code fail.  make failalloc: every K
# over the commands of tests/cli/failalloc.sh, in the ASan build (leaks
# too); make test runs its quick subset.
FAILALLOC_WRAP := -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=strdup
.PHONY: failalloc
$(BUILD)/obj/failalloc.o: tests/failalloc.c | $(BUILD)/obj
	$(CC) $(ALLCFLAGS) -c $< -o $@

$(BUILD)/tmfreq-failalloc: $(BUILD)/obj/main.o $(BUILD)/obj/failalloc.o $(LIB)
	$(CC) $(LDSAN) $(LDFLAGS) $(FAILALLOC_WRAP) -o $@ $^ $(LIBS)

failalloc: deps
	@$(MAKE) --no-print-directory BUILD=build-asan SANITIZER=address,undefined build-asan/tmfreq \
	    build-asan/tmfreq-failalloc
	@FAILALLOC=full RUN_UNITS=0 RUN_CLI=tests/cli/failalloc.sh sh tests/run.sh build-asan

demo: deps
	@$(MAKE) --no-print-directory all
	@sh scripts/demo.sh $(BIN)

$(BUILD)/bench/%: bench/%.c $(LIB)
	@mkdir -p $(BUILD)/bench
	$(CC) $(ALLCFLAGS) -o $@ $< $(LIB) $(LDSAN) $(LDFLAGS) $(LIBS)

bench: deps
	@$(MAKE) --no-print-directory all $(BENCHBIN)
	@sh scripts/bench.sh $(BUILD)

# How the cost grows with the structure (generated ladders, welded chains,
# grids; a few minutes): scripts/bench-scaling.sh, docs/performance.md.
bench-scaling: $(BIN)
	@sh scripts/bench-scaling.sh $(BUILD)

lint:
	@sh scripts/lint.sh

# ---- install, uninstall ---------------------------------------------------
#   make install PREFIX=/usr/local DESTDIR=/tmp/stage
# installs what is already built (it builds with the usual flags only what is
# missing), never rebuilding with other flags:
#   bin/tmfreq, bin/tmfreq-plot-{sweep,shape,campbell,palette}
#   lib/libtmfreq.a, lib/pkgconfig/tmfreq.pc
#   include/tmfreq/*.h (the public headers, PUBLIC_HEADERS only)
#   share/man/man1/tmfreq.1, share/man/man5/tmfreq-case.5
#   share/doc/tmfreq/*.md, share/doc/tmfreq/examples/freq.c
# `make uninstall` (same PREFIX, DESTDIR) removes exactly those files and the
# directories of tmfreq's own (include/tmfreq, share/doc/tmfreq).
PUBLIC_HEADERS := status model case config kinematics solver sweep shape critical track limits
PLOT_SCRIPTS   := sweep shape campbell palette
DOCS           := README.md docs/case-format.md docs/cli.md docs/method.md \
                  docs/performance.md docs/stability.md docs/speed.md \
                  docs/reliability.md
MANPAGES       := man/tmfreq.1 man/tmfreq-case.5
BINDIR     ?= $(PREFIX)/bin
LIBDIR     ?= $(PREFIX)/lib
INCLUDEDIR ?= $(PREFIX)/include
MANDIR     ?= $(PREFIX)/share/man
DOCDIR     ?= $(PREFIX)/share/doc/tmfreq
PCDIR      ?= $(LIBDIR)/pkgconfig
VERSION    := $(shell sed -n 's/^\#define TF_VERSION "\(.*\)"/\1/p' src/cli.h)
INSTALL    ?= install
# in tmfreq.pc, relative to ${prefix} when under PREFIX (relocatable)
PCLIBDIR     = $(patsubst $(PREFIX)/%,$${prefix}/%,$(LIBDIR))
PCINCLUDEDIR = $(patsubst $(PREFIX)/%,$${prefix}/%,$(INCLUDEDIR))

.PHONY: install uninstall
$(BUILD)/tmfreq.pc: tmfreq.pc.in src/cli.h FORCE
	@mkdir -p $(BUILD)
	@sed -e 's|@PREFIX@|$(PREFIX)|; s|@LIBDIR@|$(PCLIBDIR)|; s|@INCLUDEDIR@|$(PCINCLUDEDIR)|; s|@VERSION@|$(VERSION)|' \
	    tmfreq.pc.in > $@.tmp && mv $@.tmp $@
FORCE:

install: $(BIN) $(LIB) $(BUILD)/tmfreq.pc
	$(INSTALL) -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(LIBDIR) $(DESTDIR)$(PCDIR) \
	    $(DESTDIR)$(INCLUDEDIR)/tmfreq $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man5 \
	    $(DESTDIR)$(DOCDIR)/examples
	$(INSTALL) -m 755 $(BIN) $(DESTDIR)$(BINDIR)/tmfreq
	for s in $(PLOT_SCRIPTS); do \
	    $(INSTALL) -m 755 scripts/plot-$$s.sh $(DESTDIR)$(BINDIR)/tmfreq-plot-$$s || exit 1; done
	$(INSTALL) -m 644 $(LIB) $(DESTDIR)$(LIBDIR)/libtmfreq.a
	$(INSTALL) -m 644 $(BUILD)/tmfreq.pc $(DESTDIR)$(PCDIR)/tmfreq.pc
	$(INSTALL) -m 644 $(PUBLIC_HEADERS:%=include/tmfreq/%.h) $(DESTDIR)$(INCLUDEDIR)/tmfreq
	$(INSTALL) -m 644 man/tmfreq.1 $(DESTDIR)$(MANDIR)/man1/tmfreq.1
	$(INSTALL) -m 644 man/tmfreq-case.5 $(DESTDIR)$(MANDIR)/man5/tmfreq-case.5
	$(INSTALL) -m 644 $(DOCS) $(DESTDIR)$(DOCDIR)
	$(INSTALL) -m 644 examples/freq.c $(DESTDIR)$(DOCDIR)/examples/freq.c

uninstall:
	rm -f $(DESTDIR)$(BINDIR)/tmfreq $(PLOT_SCRIPTS:%=$(DESTDIR)$(BINDIR)/tmfreq-plot-%)
	rm -f $(DESTDIR)$(LIBDIR)/libtmfreq.a $(DESTDIR)$(PCDIR)/tmfreq.pc
	rm -f $(PUBLIC_HEADERS:%=$(DESTDIR)$(INCLUDEDIR)/tmfreq/%.h)
	rm -f $(DESTDIR)$(MANDIR)/man1/tmfreq.1 $(DESTDIR)$(MANDIR)/man5/tmfreq-case.5
	rm -f $(addprefix $(DESTDIR)$(DOCDIR)/,$(notdir $(DOCS))) $(DESTDIR)$(DOCDIR)/examples/freq.c
	-rmdir $(DESTDIR)$(INCLUDEDIR)/tmfreq $(DESTDIR)$(DOCDIR)/examples $(DESTDIR)$(DOCDIR) 2>/dev/null
# ---- end of install, uninstall ----------------------------------------------

deps:
	@sh scripts/install-deps.sh

clean:
	rm -rf build build-asan

-include $(OBJ:.o=.d) $(BUILD)/obj/main.d $(TESTBIN:=.d)
