# reparam - top-level Makefile.
#
#   make                 the library (static and shared) and the CLI, in build/
#   make demo            retime the bundled walk by the paper's Figure 3 curve
#   make check           install missing dependencies (as root), run the tests
#   make check-asan      the tests under AddressSanitizer + UBSan
#   make check-valgrind  the tests under valgrind (errors and leaks fail)
#   make bench           throughput, memory, quality against libsamplerate, soxr
#   make fuzz            libFuzzer targets, FUZZ_SECONDS or FUZZ_RUNS each (needs clang)
#   make install         PREFIX (/usr/local) and DESTDIR honoured
#   make clean

VERSION    = 0.9.0
SOVERSION  = 1
PREFIX    ?= /usr/local
LIBDIR    ?= $(PREFIX)/lib
INCLUDEDIR?= $(PREFIX)/include
BINDIR    ?= $(PREFIX)/bin
MANDIR    ?= $(PREFIX)/share/man
DESTDIR   ?=

CC        ?= cc
CFLAGS    ?= -O3 -g
WARN       = -std=c99 -Wall -Wextra -pedantic -Werror
# Contraction into FMA would make the same sum round differently in
# different places; the stream's bit-exactness relies on one rounding.
# Nothing here reads the FP exception flags; saying so lets GCC turn the
# kernels' selects and floor into vector code (values are unchanged).
BASEFLAGS  = $(WARN) -ffp-contract=off -fno-trapping-math -Iinclude
# every object also writes the headers it included (obj/x.d): a changed
# header rebuilds what uses it (the list below is only the first build's)
DEPFLAGS   = -MMD -MP
LDLIBS     = -lm
B         ?= build

# The three parts (README, "Layout"), their sources by folder: the library
# (lib/: the instruction-set table, the map, the kernels, the stream), the
# command line (cli/) and the plugins (plugins/). Each part sees the public
# headers (include/) and its own folder; the library's folders see those
# below them (doc/DESIGN.md, "Module map"): simd, then map and kernel, then
# stream. So the build, not habit, keeps the CLI and the plugins on the
# public API.
LIB_DIRS = lib lib/simd lib/map lib/kernel lib/stream lib/chan lib/bvh
LIB_SRC  = $(foreach d,$(LIB_DIRS),$(wildcard $(d)/*.c))
LIB_OBJ  = $(LIB_SRC:%.c=$(B)/obj/%.o)
LIB_HDR  = include/reparam.h $(foreach d,$(LIB_DIRS),$(wildcard $(d)/*.h))
lib_inc  = $(if $(findstring lib/stream/,$(1)),-Ilib/stream -Ilib/kernel -Ilib/map -Ilib/simd,\
           $(if $(findstring lib/map/,$(1)),-Ilib/map -Ilib/simd,\
           $(if $(findstring lib/kernel/,$(1)),-Ilib/kernel,\
           $(if $(findstring lib/simd/,$(1)),-Ilib/simd,\
           $(if $(findstring lib/chan/,$(1)),-Ilib/chan,\
           $(if $(findstring lib/bvh/,$(1)),-Ilib/bvh))))))
# what the tests and fuzzers that look inside the library see
LIB_INC  = -Ilib/stream -Ilib/kernel -Ilib/map -Ilib/simd -Ilib/chan -Ilib/bvh

# One core compiled per instruction set (doc/DESIGN.md, "Fast paths"): the
# files of the AVX2 and AVX-512 copies get their -m flags here, on x86-64.
ifeq ($(shell uname -m),x86_64)
ISA_avx2   = -mavx2
ISA_avx512 = -mavx512f
endif
isa_flags = $(if $(findstring _avx512.,$(1)),$(ISA_avx512),$(if $(findstring _avx2.,$(1)),$(ISA_avx2)))

STATIC  = $(B)/libreparam.a
SHARED  = $(B)/libreparam.so.$(VERSION)
SONAME  = libreparam.so.$(SOVERSION)

TESTS   = velocity map kernel stream batch quality output smooth plugin live lfo warp ends fft channels
TEST_BIN= $(TESTS:%=$(B)/tests/check_%)

CLI_SRC = $(wildcard cli/*.c)
CLI_OBJ = $(CLI_SRC:%.c=$(B)/obj/%.o)
CLI_HDR = include/reparam.h include/reparam_plugin.h $(wildcard cli/*.h)
PLUGINDIR ?= $(LIBDIR)/reparam/plugins
PLUGIN  = $(B)/plugins/reparam.so
# the live stream for LADSPA hosts (sox, ffmpeg, Audacity, Ardour): built
# where Debian's ladspa-sdk gives ladspa.h (make check installs it)
LADSPA_PLUGIN = $(B)/plugins/reparam-ladspa.so
LADSPA_H = $(wildcard /usr/include/ladspa.h)
LADSPADIR ?= $(LIBDIR)/ladspa
# the same as an LV2 bundle, where Debian's lv2-dev gives lv2/core/lv2.h
LV2_BUNDLE = $(B)/lv2/reparam-live.lv2
LV2_H = $(wildcard /usr/include/lv2/core/lv2.h)
LV2DIR ?= $(LIBDIR)/lv2
HOST_EXAMPLE = $(B)/examples/host
CLI     = $(B)/reparam
SNDFILE_FLAGS = $(shell pkg-config --cflags sndfile 2>/dev/null)
SNDFILE_LIBS  = $(shell pkg-config --libs sndfile 2>/dev/null)

CHECK_FLAGS = $(shell pkg-config --cflags check 2>/dev/null)
CHECK_LIBS  = $(shell pkg-config --libs check 2>/dev/null)

.PHONY: fuzz blender-addon check-blender all lib cli plugin demo demo-run check check-run check-asan check-tsan check-valgrind bench install \
        uninstall clean deps embed-example

all: lib cli plugin $(HOST_EXAMPLE)

lib: $(STATIC) $(SHARED)

cli: $(CLI)

plugin: $(PLUGIN) $(if $(LADSPA_H),$(LADSPA_PLUGIN)) $(if $(LV2_H),$(LV2_BUNDLE)/reparam-live.so)

$(B)/obj/cli/%.o: cli/%.c $(CLI_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(BASEFLAGS) $(DEPFLAGS) -pthread -Icli $(SNDFILE_FLAGS) $(CLI_DEFS) $(CFLAGS) -c $< -o $@

# the loader's default search folder, the one installed plugin's
$(B)/obj/cli/plugin_host.o: CLI_DEFS = -DRPI_PLUGIN_DIR='"$(PLUGINDIR)"'

$(CLI): $(CLI_OBJ) $(STATIC)
	$(CC) $(CFLAGS) $(LDFLAGS) -pthread -o $@ $(CLI_OBJ) $(STATIC) $(SNDFILE_LIBS) -ldl $(LDLIBS)

# The plugin carries its own copy of the library, hidden: the version
# script leaves reparam_plugin_descriptor as its only exported symbol.
$(PLUGIN): plugins/offline.c plugins/reparam_plugin.map include/reparam_plugin.h $(LIB_OBJ)
	@mkdir -p $(dir $@)
	$(CC) $(BASEFLAGS) -fPIC -fvisibility=hidden $(CFLAGS) -shared \
	    -Wl,--version-script=plugins/reparam_plugin.map -o $@ plugins/offline.c \
	    $(LIB_OBJ) $(LDFLAGS) $(LDLIBS)

$(LADSPA_PLUGIN): plugins/ladspa.c plugins/live_ports.c plugins/live_ports.h plugins/ladspa.map \
                  include/reparam.h $(LIB_OBJ)
	@mkdir -p $(dir $@)
	$(CC) $(BASEFLAGS) -fPIC -fvisibility=hidden $(CFLAGS) -shared \
	    -Wl,--version-script=plugins/ladspa.map -o $@ plugins/ladspa.c plugins/live_ports.c \
	    $(LIB_OBJ) $(LDFLAGS) $(LDLIBS)

$(LV2_BUNDLE)/reparam-live.so: plugins/lv2.c plugins/live_ports.c plugins/live_ports.h \
                               plugins/lv2.map plugins/lv2/manifest.ttl plugins/lv2/reparam-live.ttl \
                               include/reparam.h $(LIB_OBJ)
	@mkdir -p $(LV2_BUNDLE)
	cp plugins/lv2/manifest.ttl plugins/lv2/reparam-live.ttl $(LV2_BUNDLE)/
	$(CC) $(BASEFLAGS) -fPIC -fvisibility=hidden $(CFLAGS) -shared \
	    -Wl,--version-script=plugins/lv2.map -o $@ plugins/lv2.c plugins/live_ports.c \
	    $(LIB_OBJ) $(LDFLAGS) $(LDLIBS)

$(HOST_EXAMPLE): examples/host.c include/reparam_plugin.h
	@mkdir -p $(dir $@)
	$(CC) $(BASEFLAGS) $(SNDFILE_FLAGS) $(CFLAGS) $< -o $@ $(LDFLAGS) $(SNDFILE_LIBS) -ldl -lm

# deliberately broken plugins for the loader's checks
$(B)/tests/bad_major.so: tests/bad_plugin.c include/reparam_plugin.h
	@mkdir -p $(dir $@)
	$(CC) $(BASEFLAGS) -fPIC -DBAD_MAJOR $(CFLAGS) -shared -o $@ $< $(LDFLAGS)

$(B)/tests/bad_size.so: tests/bad_plugin.c include/reparam_plugin.h
	@mkdir -p $(dir $@)
	$(CC) $(BASEFLAGS) -fPIC -DBAD_SIZE $(CFLAGS) -shared -o $@ $< $(LDFLAGS)

# misbehaving plugins and an old (ABI 1.0) one, a build flag each (tests/bad_plugin.c)
BAD_RUNNING = stall:STALL bad_status:BAD_STATUS no_detail:NO_DETAIL null_id:NULL_ID \
              endless:ENDLESS old_float:OLD_FLOAT
BAD_RUNNING_SO = $(foreach b,$(BAD_RUNNING),$(B)/tests/$(word 1,$(subst :, ,$(b))).so)
$(BAD_RUNNING_SO): tests/bad_plugin.c include/reparam_plugin.h
	@mkdir -p $(dir $@)
	$(CC) $(BASEFLAGS) -fPIC -D$(word 2,$(subst :, ,$(filter $(basename $(notdir $@)):%,$(BAD_RUNNING)))) \
	    $(CFLAGS) -shared -o $@ $< $(LDFLAGS)

$(B)/tests/no_symbol.so: tests/bad_plugin.c
	@mkdir -p $(dir $@)
	$(CC) $(BASEFLAGS) -fPIC -DNO_SYMBOL $(CFLAGS) -shared -o $@ $< $(LDFLAGS)

$(B)/tests/check_plugin: tests/check_plugin.c tests/testutil.h $(STATIC) $(B)/obj/cli/plugin_host.o \
                         $(PLUGIN) $(B)/tests/bad_major.so $(B)/tests/bad_size.so \
                         $(B)/tests/no_symbol.so
	@mkdir -p $(dir $@)
	$(CC) $(BASEFLAGS) $(LIB_INC) -Icli $(CHECK_FLAGS) $(CFLAGS) -DTEST_DATA='"tests/data"' \
	    -DPLUGIN_FILE='"$(PLUGIN)"' -DBAD_DIR='"$(B)/tests"' $< -o $@ $(B)/obj/cli/plugin_host.o \
	    $(STATIC) $(CHECK_LIBS) $(LDFLAGS) -ldl $(LDLIBS)

$(B)/obj/lib/%.o: lib/%.c $(LIB_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(BASEFLAGS) $(DEPFLAGS) $(call lib_inc,$<) -fPIC $(CFLAGS) $(call isa_flags,$<) -c $< -o $@

$(STATIC): $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(SHARED): $(LIB_OBJ) lib/libreparam.map
	$(CC) -shared -Wl,-soname,$(SONAME) -Wl,--version-script=lib/libreparam.map $(CFLAGS) $(LDFLAGS) -o $@ $(LIB_OBJ) $(LDLIBS)
	ln -sf libreparam.so.$(VERSION) $(B)/$(SONAME)
	ln -sf $(SONAME) $(B)/libreparam.so

# ---- tests -------------------------------------------------------------

# sox is a test dependency: the CLI tests run real pipelines through it
deps:
	@tools/deps.sh sox parallel librsvg2-bin libxml2-utils ladspa-sdk ffmpeg lv2-dev lilv-utils ecasound \
	    python3-numpy python3-pytest

# ---- demo -------------------------------------------------------------

$(B)/mkwalk: examples/mkwalk.c
	@mkdir -p $(B)
	$(CC) $(BASEFLAGS) $(CFLAGS) $< -o $@ -lm

demo:
	@tools/deps.sh
	@$(MAKE) --no-print-directory demo-run

demo-run: $(CLI) $(if $(LADSPA_H),$(LADSPA_PLUGIN))
	@mkdir -p $(B)/demo
	@echo "== a real clip: tests/data/mocap/cmu_131_01.bvh (CMU subject 131, start, walk, stop;"
	@echo "   994 frames at 120 Hz, 31 joints)"
	@echo "== the regions of examples/fig3.vel over it (the paper's Figure 3):"
	$(CLI) --regions -v examples/fig3.vel tests/data/mocap/cmu_131_01.bvh
	$(CLI) -v examples/fig3.vel --plot $(B)/demo/cmu_131_01-fig3.svg --plot-channel LeftKnee.Xrotation \
	    tests/data/mocap/cmu_131_01.bvh $(B)/demo/cmu_131_01-fig3.bvh
	@echo "== retimed: $(B)/demo/cmu_131_01-fig3.bvh ($$(sed -n 's/^Frames: *//p' $(B)/demo/cmu_131_01-fig3.bvh | tr -d '\r')" \
	    "frames; open it in any BVH viewer, or in Blender: File > Import > Motion Capture (.bvh))"
	@echo "== the picture: $(B)/demo/cmu_131_01-fig3.svg (the left knee; doc/guide.md shows it as"
	@echo "   doc/demo-fig3.svg)"
	$(CLI) -m output -v examples/reverse-return.vel tests/data/mocap/cmu_131_01.bvh \
	    $(B)/demo/cmu_131_01-reverse.bvh
	@echo "== output mode: $(B)/demo/cmu_131_01-reverse.bvh walks 1 s, walks back, then on to the end"
	@echo "== audio: a 3 s chord, written here as numbers (awk) and read as text at 48 kHz"
	@awk 'BEGIN { for (i = 0; i < 144000; i++) { t = i / 48000; w = 6.283185307179586 * t; \
	    printf "%.7f %.7f\n", 0.3 * sin(440 * w) + 0.15 * sin(660 * w), \
	    0.3 * sin(554.365 * w) + 0.15 * sin(880 * w) } }' > $(B)/demo/chord.txt
	$(CLI) -v 1 -q linear --rate 48000 -b 16 $(B)/demo/chord.txt $(B)/demo/chord.wav
	$(CLI) --semitones 1 $(B)/demo/chord.wav $(B)/demo/chord-up.wav
	@echo "== a semitone up (sinc, 2.83 s): $(B)/demo/chord-up.wav"
	$(CLI) -m output --tape -v examples/tape-stop.vel $(B)/demo/chord.wav $(B)/demo/chord-stop.wav
	@echo "== a tape stop at 2 s, the level falling with the speed: $(B)/demo/chord-stop.wav"
	@if command -v sox > /dev/null && [ -e $(LADSPA_PLUGIN) ]; then \
	    echo "LADSPA_PATH=$(B)/plugins sox $(B)/demo/chord.wav $(B)/demo/chord-wow.wav ladspa reparam-ladspa reparam_live_stereo 1 100 0.5 0.004"; \
	    LADSPA_PATH=$(B)/plugins sox -V1 $(B)/demo/chord.wav $(B)/demo/chord-wow.wav \
	        ladspa reparam-ladspa reparam_live_stereo 1 100 0.5 0.004 && \
	    echo "== the LADSPA plugin in sox, a slow wow: $(B)/demo/chord-wow.wav"; \
	else echo "== (with sox and ladspa-sdk, as make check installs them, the LADSPA plugin in sox too)"; fi

# check_live includes the plugins' ports (their controls from any host)
$(B)/tests/check_live: plugins/live_ports.c plugins/live_ports.h

$(B)/tests/check_%: tests/check_%.c tests/testutil.h $(STATIC)
	@mkdir -p $(dir $@)
	$(CC) $(BASEFLAGS) $(LIB_INC) $(CHECK_FLAGS) $(CFLAGS) -DTEST_DATA='"tests/data"' $< -o $@ \
	    $(STATIC) $(CHECK_LIBS) $(LDFLAGS) $(LDLIBS)

$(B)/embed: tests/embed_example.sh README.md $(STATIC)
	@mkdir -p $(B)
	tests/embed_example.sh extract README.md $(B)/embed.c
	$(CC) $(BASEFLAGS) $(CFLAGS) $(B)/embed.c -o $@ $(STATIC) $(LDFLAGS) $(LDLIBS)

$(B)/embed-stream: tests/embed_example.sh doc/guide.md $(STATIC)
	@mkdir -p $(B)
	tests/embed_example.sh extract doc/guide.md $(B)/embed-stream.c embed-stream
	$(CC) $(BASEFLAGS) $(CFLAGS) $(B)/embed-stream.c -o $@ $(STATIC) $(LDFLAGS) $(LDLIBS)

# check installs what is missing first, then builds and runs in a sub-make
# so that pkg-config sees the freshly installed Check.
check: deps
	@$(MAKE) --no-print-directory check-run

$(B)/maxrss: tests/cli/maxrss.c
	@mkdir -p $(B)
	$(CC) $(WARN) $(CFLAGS) $< -o $@

# The Blender add-on as a zip that Blender's preferences install, with
# the Python module and the shared library inside (it needs nothing else).
ADDON_ZIP = $(B)/reparam_retime.zip
blender-addon: $(ADDON_ZIP)

$(ADDON_ZIP): blender/reparam_retime/__init__.py blender/reparam_retime/retime.py \
              python/reparam/__init__.py $(SHARED)
	rm -rf $(B)/addon && mkdir -p $(B)/addon/reparam_retime/reparam
	cp blender/reparam_retime/*.py $(B)/addon/reparam_retime/
	cp python/reparam/__init__.py python/reparam/py.typed $(B)/addon/reparam_retime/reparam/
	cp $(SHARED) $(B)/addon/reparam_retime/reparam/libreparam.so
	rm -f $@ && cd $(B)/addon && $(PYTHON) -m zipfile -c ../reparam_retime.zip reparam_retime

# Blender headless on the add-on (Debian's blender 3.4, its Python 3.11 and
# python3-numpy); not part of make check (Blender is a large install): CI
# runs it after installing blender.
check-blender: $(ADDON_ZIP)
	@command -v blender > /dev/null || { echo "check-blender: blender is not installed (Debian: apt-get install blender)"; exit 1; }
	@d=$$(mktemp -d) && BLENDER_USER_SCRIPTS=$$d/scripts BLENDER_USER_CONFIG=$$d/config \
	    tests/limit.sh 1800 check-blender blender -b --factory-startup --python-exit-code 1 --python tests/blender/test_addon.py \
	    -- $(ADDON_ZIP) tests/data/mocap/cmu_131_01.bvh examples/fig3.vel > $$d/log 2>&1; \
	    rc=$$?; grep -E '^(blender|FAIL|Traceback|  File|[A-Za-z]*Error)' $$d/log; rm -rf $$d; exit $$rc

$(B)/chanmap: tests/cli/chanmap.c
	@mkdir -p $(B)
	$(CC) $(WARN) $(SNDFILE_FLAGS) $(CFLAGS) $< -o $@ $(SNDFILE_LIBS)

check-run: $(TEST_BIN) $(B)/embed $(B)/embed-stream $(CLI) $(PLUGIN) $(HOST_EXAMPLE) $(B)/mkwalk $(B)/maxrss $(B)/chanmap \
           $(BAD_RUNNING_SO) $(SHARED) $(if $(LADSPA_H),$(LADSPA_PLUGIN)) \
           $(if $(LV2_H),$(LV2_BUNDLE)/reparam-live.so)
	@fail=0; for t in $(TEST_BIN); do $(LIMIT) $$t $(RUN) $$t || fail=1; done; \
	RUN="$(RUN)" B="$(B)" $(LIMIT) tests/layers.sh tests/layers.sh || fail=1; \
	for n in run bvh companion output jobs audio warp rate; do \
	    RUN="$(RUN)" B="$(B)" SANITIZED="$$SANITIZED" PYTHON="$(PYTHON)" \
	        $(LIMIT) tests/cli/$$n.sh tests/cli/$$n.sh || fail=1; done; \
	if [ -z "$(RUN)" ] && [ -z "$$SANITIZED" ]; then \
	    B="$(B)" PYTHON="$(PYTHON)" $(LIMIT) tests/cli/hosts.sh tests/cli/hosts.sh || fail=1; \
	    PYTHON="$(PYTHON)" $(LIMIT) tests/toy_kernel.sh tests/toy_kernel.sh || fail=1; \
	    REPARAM_LIB=$(B)/libreparam.so REPARAM_CLI=$(B)/reparam PYTHONPATH=python \
	        $(LIMIT) tests/python $(PYTHON) -m pytest -q -p no:cacheprovider tests/python || fail=1; fi; \
	RUN="$(RUN)" B="$(B)" SANITIZED="$$SANITIZED" $(LIMIT) tests/cli/plot.sh tests/cli/plot.sh || fail=1; \
	$(LIMIT) embed $(RUN) $(B)/embed > $(B)/embed.out 2>&1 && tests/embed_example.sh verify README.md $(B)/embed.out \
	    || { echo "embed example: FAILED"; fail=1; }; \
	$(LIMIT) embed-stream $(RUN) $(B)/embed-stream > $(B)/embed-stream.out 2>&1 && \
	    tests/embed_example.sh verify doc/guide.md $(B)/embed-stream.out embed-stream \
	    || { echo "the guide's stream example: FAILED"; fail=1; }; \
	exit $$fail

# Every test runs under a time limit (tests/limit.sh): one that hangs fails
# with a message instead of holding CI. TEST_LIMIT seconds a suite or
# script; the sanitizers' and valgrind's runs are slower and get more.
TEST_LIMIT ?= 900
LIMIT = tests/limit.sh $(TEST_LIMIT)

# the Python module's tests: Debian's python3, with python3-numpy and
# python3-pytest (make check installs them)
PYTHON ?= /usr/bin/python3

ASAN = -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all

check-asan: deps
	@SANITIZED=1 $(MAKE) --no-print-directory B=build-asan CFLAGS="$(ASAN)" \
	    LDFLAGS="-fsanitize=address,undefined" TEST_LIMIT=1800 check-run

# ThreadSanitizer on the one part that has threads: the command line's -j
# (tests/cli/jobs.sh), built with clang. The library has none.
TSAN = -O1 -g -fsanitize=thread -fno-omit-frame-pointer
check-tsan: deps
	@command -v clang >/dev/null || { echo "clang is missing: apt-get install clang"; exit 1; }
	@$(MAKE) --no-print-directory B=build-tsan CC=clang CFLAGS="$(TSAN)" \
	    LDFLAGS="-fsanitize=thread" build-tsan/reparam
	@TSAN_OPTIONS="halt_on_error=1 exitcode=66" B=build-tsan RUN="" \
	    $(LIMIT) tests/cli/jobs.sh tests/cli/jobs.sh

VALGRIND = valgrind -q --error-exitcode=99 --leak-check=full --show-leak-kinds=all \
           --errors-for-leak-kinds=all

check-valgrind: deps
	@command -v valgrind >/dev/null || { echo "valgrind is missing: apt-get install valgrind"; exit 1; }
	@CK_FORK=no REPARAM_TEST_LIGHT=1 $(MAKE) --no-print-directory B=build-valgrind \
	    CFLAGS="-O1 -g" RUN="$(VALGRIND)" TEST_LIMIT=3600 check-run

# ---- fuzzing (doc/guide.md, "Tests, sanitizers, benchmark"): libFuzzer targets for the parsers and the stream ---

FUZZ_SECONDS ?= 30
# one input slower than this is a failure (libFuzzer's -timeout): a curve
# whose outputs cost without bound is found, not waited on
FUZZ_TIMEOUT ?= 10
FUZZ_CC   ?= clang
BF         = build-fuzz
FUZZ_SAN   = -fsanitize=address,undefined -fno-sanitize-recover=all
FUZZ_FLAGS = -std=c99 -g -O1 -ffp-contract=off -fno-trapping-math -Iinclude $(LIB_INC) -Icli
# the command line but its entry (libFuzzer has the main): every reader,
# writer and the format table, with whatever a new format adds
FUZZ_CLI   = $(filter-out cli/entry.c,$(CLI_SRC))
# the library once for every target (stream.c alone takes ~30 s here)
FUZZ_LIB   = $(LIB_SRC:%.c=$(BF)/obj/%.o)

# The inner loops (the per-ISA copies, the tap sums, the sinc tables, the
# live stream's frame loop) keep their edge counters but not libFuzzer's
# comparison hooks: their compares are loop bounds, nothing a mutation can
# aim at, and the hooks took two thirds of the stream target's time (perf):
# stream 167 -> 1835 inputs a second, live 26 -> 120.
FUZZ_NOCMP = lib/stream/fast_% lib/stream/fft_% lib/stream/two_b_% lib/stream/stream_sum.c \
             lib/map/map_loops_% lib/kernel/kernel_sinc.c lib/stream/live.c
fuzz_cov   = $(if $(filter $(FUZZ_NOCMP),$(1)),-fno-sanitize-coverage=trace-cmp)

$(BF)/obj/lib/%.o: lib/%.c $(LIB_HDR)
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_FLAGS) $(FUZZ_SAN) -fsanitize=fuzzer-no-link $(call fuzz_cov,$<) \
	    $(call isa_flags,$<) -c $< -o $@

$(BF)/fuzz_velocity: tests/fuzz/fuzz_velocity.c $(FUZZ_LIB)
	$(FUZZ_CC) $(FUZZ_FLAGS) $(FUZZ_SAN) -fsanitize=fuzzer $< $(FUZZ_LIB) -o $@ -lm

$(BF)/fuzz_stream: tests/fuzz/fuzz_stream.c $(FUZZ_LIB)
	$(FUZZ_CC) $(FUZZ_FLAGS) $(FUZZ_SAN) -fsanitize=fuzzer $< $(FUZZ_LIB) -o $@ -lm

$(BF)/fuzz_live: tests/fuzz/fuzz_live.c $(FUZZ_LIB)
	$(FUZZ_CC) $(FUZZ_FLAGS) $(FUZZ_SAN) -fsanitize=fuzzer $< $(FUZZ_LIB) -o $@ -lm

# the readers of the command line: any bytes as a file or a pipe
FUZZ_READERS = $(BF)/fuzz_text $(BF)/fuzz_bvh $(BF)/fuzz_pipe $(BF)/fuzz_raw $(BF)/fuzz_labels
$(FUZZ_READERS): $(BF)/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/fuzz_file.h $(FUZZ_CLI) $(FUZZ_LIB) \
                 $(CLI_HDR)
	$(FUZZ_CC) $(FUZZ_FLAGS) $(FUZZ_SAN) -fsanitize=fuzzer -pthread $(SNDFILE_FLAGS) $< $(FUZZ_CLI) \
	    $(FUZZ_LIB) -o $@ $(SNDFILE_LIBS) -ldl -lm

# Each target runs FUZZ_SECONDS from the seeds, or FUZZ_RUNS inputs when
# that is given (a campaign by count: doc/guide.md); FUZZ_TARGETS picks
# which. New inputs stay in build-fuzz/corpus-*. A crash stops make with
# the input saved in build-fuzz.
FUZZ_RUNS    ?=
FUZZ_TARGETS ?= velocity stream live text bvh pipe raw labels
FUZZ_LIMIT    = $(if $(FUZZ_RUNS),-runs=$(FUZZ_RUNS),-max_total_time=$(FUZZ_SECONDS))
fuzz: $(BF)/fuzz_velocity $(BF)/fuzz_stream $(BF)/fuzz_live $(FUZZ_READERS)
	@cd $(BF) && for t in velocity:4096:"../tests/data/good ../tests/data/bad ../tests/fuzz/seeds/velocity" \
	        stream:512:../tests/fuzz/seeds/stream live:512:../tests/fuzz/seeds/live \
	        text:4096:../tests/fuzz/seeds/text \
	        bvh:4096:"../tests/data/mocap/good ../tests/data/mocap/bad ../tests/fuzz/seeds/bvh" \
	        pipe:4096:../tests/fuzz/seeds/pipe raw:1024:../tests/fuzz/seeds/raw \
	        labels:2048:../tests/fuzz/seeds/labels; do \
	    name=$${t%%:*}; rest=$${t#*:}; len=$${rest%%:*}; seeds=$${rest#*:}; \
	    case " $(FUZZ_TARGETS) " in *" $$name "*) ;; *) continue ;; esac; \
	    mkdir -p corpus-$$name; \
	    echo "== fuzz_$$name, $(if $(FUZZ_RUNS),$(FUZZ_RUNS) runs,$(FUZZ_SECONDS) s)"; \
	    ./fuzz_$$name $(FUZZ_LIMIT) -timeout=$(FUZZ_TIMEOUT) -max_len=$$len \
	        -print_final_stats=1 \
	        $$( [ $$name != velocity ] && [ $$name != stream ] && [ $$name != live ] && echo -close_fd_mask=2 ) \
	        corpus-$$name $$seeds \
	        > fuzz_$$name.log 2>&1; st=$$?; \
	    grep -E '^(Done|stat::(number_of_executed_units|new_units_added|slowest_unit_time_sec|peak_rss_mb))' \
	        fuzz_$$name.log; \
	    if [ $$st -ne 0 ]; then tail -40 fuzz_$$name.log; exit $$st; fi; \
	done

# ---- benchmark --------------------------------------------------------------

$(B)/bench: bench/bench.c bench/inputs.h $(STATIC)
	@mkdir -p $(B)
	$(CC) $(BASEFLAGS) -O3 -g $(shell pkg-config --cflags samplerate 2>/dev/null) $< -o $@ \
	    $(STATIC) $(shell pkg-config --libs samplerate 2>/dev/null) $(LDLIBS)

$(B)/bench-sinc: bench/sinc.c bench/inputs.h $(STATIC)
	@mkdir -p $(B)
	$(CC) $(BASEFLAGS) -O3 -g $(shell pkg-config --cflags samplerate soxr 2>/dev/null) $< -o $@ \
	    $(STATIC) $(shell pkg-config --libs samplerate soxr 2>/dev/null) $(LDLIBS)

$(B)/bench-speeds: bench/speeds.c bench/inputs.h $(STATIC)
	@mkdir -p $(B)
	$(CC) $(BASEFLAGS) -O3 -g $(shell pkg-config --cflags samplerate soxr 2>/dev/null) $< -o $@ \
	    $(STATIC) $(shell pkg-config --libs samplerate soxr 2>/dev/null) $(LDLIBS)

bench:
	@tools/deps.sh libsamplerate0-dev libsoxr-dev
	@$(MAKE) --no-print-directory $(B)/bench $(B)/bench-sinc $(B)/bench-speeds
	$(B)/bench bench/ramp.vel
	$(B)/bench-sinc bench/ramp.vel $(B)/bench-sinc.csv
	$(B)/bench-speeds
	B=$(B) bench/jobs.sh
	B=$(B) bench/peers.sh
	$(PYTHON) bench/rotations.py $(CLI) tests/data/mocap/cmu_131_01.bvh tests/data/mocap/cmu_12_01.bvh

# ---- install ------------------------------------------------------------

# reparam.pc is written by each install from its own PREFIX, LIBDIR and
# INCLUDEDIR (a file kept in $(B) had the first install's)
install: lib cli plugin
	install -d $(DESTDIR)$(LIBDIR)/pkgconfig $(DESTDIR)$(INCLUDEDIR) $(DESTDIR)$(BINDIR) \
	    $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(PLUGINDIR)
	install -m 644 include/reparam_plugin.h $(DESTDIR)$(INCLUDEDIR)/
	install -m 755 $(PLUGIN) $(DESTDIR)$(PLUGINDIR)/
	$(if $(LADSPA_H),install -d $(DESTDIR)$(LADSPADIR) && \
	    install -m 755 $(LADSPA_PLUGIN) $(DESTDIR)$(LADSPADIR)/)
	$(if $(LV2_H),install -d $(DESTDIR)$(LV2DIR)/reparam-live.lv2 && \
	    install -m 644 $(LV2_BUNDLE)/manifest.ttl $(LV2_BUNDLE)/reparam-live.ttl \
	        $(DESTDIR)$(LV2DIR)/reparam-live.lv2/ && \
	    install -m 755 $(LV2_BUNDLE)/reparam-live.so $(DESTDIR)$(LV2DIR)/reparam-live.lv2/)
	install -m 755 $(CLI) $(DESTDIR)$(BINDIR)/
	install -m 644 doc/reparam.1 $(DESTDIR)$(MANDIR)/man1/
	install -m 644 include/reparam.h $(DESTDIR)$(INCLUDEDIR)/
	install -m 644 $(STATIC) $(DESTDIR)$(LIBDIR)/
	install -m 755 $(SHARED) $(DESTDIR)$(LIBDIR)/
	ln -sf libreparam.so.$(VERSION) $(DESTDIR)$(LIBDIR)/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(LIBDIR)/libreparam.so
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@LIBDIR@|$(LIBDIR)|' \
	    -e 's|@INCLUDEDIR@|$(INCLUDEDIR)|' -e 's|@VERSION@|$(VERSION)|' reparam.pc.in \
	    > $(DESTDIR)$(LIBDIR)/pkgconfig/reparam.pc
	chmod 644 $(DESTDIR)$(LIBDIR)/pkgconfig/reparam.pc

uninstall:
	rm -f $(DESTDIR)$(BINDIR)/reparam $(DESTDIR)$(MANDIR)/man1/reparam.1
	rm -f $(DESTDIR)$(INCLUDEDIR)/reparam.h $(DESTDIR)$(INCLUDEDIR)/reparam_plugin.h \
	      $(DESTDIR)$(PLUGINDIR)/reparam.so $(DESTDIR)$(LIBDIR)/libreparam.* \
	      $(DESTDIR)$(LIBDIR)/pkgconfig/reparam.pc $(DESTDIR)$(LADSPADIR)/reparam-ladspa.so
	rm -rf $(DESTDIR)$(LV2DIR)/reparam-live.lv2

clean:
	rm -rf build build-asan build-valgrind build-fuzz build-ci build-tsan

-include $(wildcard $(B)/obj/lib/*.d $(B)/obj/lib/*/*.d $(B)/obj/cli/*.d)
