# reparam - top-level Makefile.
#
#   make                 the library (static and shared), in build/
#   make check           install missing dependencies (as root), run the tests
#   make check-asan      the tests under AddressSanitizer + UBSan
#   make check-valgrind  the tests under valgrind (errors and leaks fail)
#   make bench           throughput and memory against libsamplerate
#   make install         PREFIX (/usr/local) and DESTDIR honoured
#   make clean

VERSION    = 0.1.0
SOVERSION  = 0
PREFIX    ?= /usr/local
LIBDIR    ?= $(PREFIX)/lib
INCLUDEDIR?= $(PREFIX)/include
DESTDIR   ?=

CC        ?= cc
CFLAGS    ?= -O3 -g
WARN       = -std=c99 -Wall -Wextra -pedantic -Werror
# Contraction into FMA would make the same sum round differently in
# different places; the stream's bit-exactness relies on one rounding.
BASEFLAGS  = $(WARN) -ffp-contract=off -Iinclude
LDLIBS     = -lm
B         ?= build

LIB_SRC = src/error.c src/velocity.c src/curve.c src/map.c src/kernel.c \
          src/stream.c src/batch.c
LIB_OBJ = $(LIB_SRC:src/%.c=$(B)/obj/%.o)
LIB_HDR = include/reparam.h src/internal.h src/kernel.h src/sum.h

STATIC  = $(B)/libreparam.a
SHARED  = $(B)/libreparam.so.$(VERSION)
SONAME  = libreparam.so.$(SOVERSION)

TESTS   = velocity map kernel stream batch
TEST_BIN= $(TESTS:%=$(B)/tests/check_%)

CHECK_FLAGS = $(shell pkg-config --cflags check 2>/dev/null)
CHECK_LIBS  = $(shell pkg-config --libs check 2>/dev/null)

.PHONY: all lib check check-run check-asan check-valgrind bench install \
        uninstall clean deps embed-example

all: lib

lib: $(STATIC) $(SHARED)

$(B)/obj/%.o: src/%.c $(LIB_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(BASEFLAGS) -fPIC $(CFLAGS) -c $< -o $@

$(STATIC): $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(SHARED): $(LIB_OBJ) src/libreparam.map
	$(CC) -shared -Wl,-soname,$(SONAME) -Wl,--version-script=src/libreparam.map $(CFLAGS) $(LDFLAGS) -o $@ $(LIB_OBJ) $(LDLIBS)
	ln -sf libreparam.so.$(VERSION) $(B)/$(SONAME)
	ln -sf $(SONAME) $(B)/libreparam.so

# ---- tests -------------------------------------------------------------

deps:
	@tools/deps.sh

$(B)/tests/check_%: tests/check_%.c tests/testutil.h $(STATIC)
	@mkdir -p $(dir $@)
	$(CC) $(BASEFLAGS) -Isrc $(CHECK_FLAGS) $(CFLAGS) -DTEST_DATA='"tests/data"' $< -o $@ \
	    $(STATIC) $(CHECK_LIBS) $(LDFLAGS) $(LDLIBS)

$(B)/embed: tests/embed_example.sh README.md $(STATIC)
	@mkdir -p $(B)
	tests/embed_example.sh extract README.md $(B)/embed.c
	$(CC) $(BASEFLAGS) $(CFLAGS) $(B)/embed.c -o $@ $(STATIC) $(LDFLAGS) $(LDLIBS)

# check installs what is missing first, then builds and runs in a sub-make
# so that pkg-config sees the freshly installed Check.
check: deps
	@$(MAKE) --no-print-directory check-run

check-run: $(TEST_BIN) $(B)/embed
	@fail=0; for t in $(TEST_BIN); do $(RUN) $$t || fail=1; done; \
	$(RUN) $(B)/embed > $(B)/embed.out 2>&1 && tests/embed_example.sh verify README.md $(B)/embed.out \
	    || { echo "embed example: FAILED"; fail=1; }; \
	exit $$fail

ASAN = -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all

check-asan: deps
	@$(MAKE) --no-print-directory B=build-asan CFLAGS="$(ASAN)" LDFLAGS="-fsanitize=address,undefined" \
	    check-run

VALGRIND = valgrind -q --error-exitcode=99 --leak-check=full --show-leak-kinds=all \
           --errors-for-leak-kinds=all

check-valgrind: deps
	@command -v valgrind >/dev/null || { echo "valgrind is missing: apt-get install valgrind"; exit 1; }
	@CK_FORK=no $(MAKE) --no-print-directory B=build-valgrind CFLAGS="-O1 -g" \
	    RUN="$(VALGRIND)" check-run

# ---- benchmark --------------------------------------------------------------

$(B)/bench: bench/bench.c $(STATIC)
	@mkdir -p $(B)
	$(CC) $(BASEFLAGS) -O3 -g $(shell pkg-config --cflags samplerate 2>/dev/null) $< -o $@ \
	    $(STATIC) $(shell pkg-config --libs samplerate 2>/dev/null) $(LDLIBS)

bench:
	@tools/deps.sh libsamplerate0-dev
	@$(MAKE) --no-print-directory $(B)/bench
	$(B)/bench bench/ramp.vel

# ---- install ------------------------------------------------------------

$(B)/reparam.pc: reparam.pc.in
	@mkdir -p $(B)
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@LIBDIR@|$(LIBDIR)|' \
	    -e 's|@INCLUDEDIR@|$(INCLUDEDIR)|' -e 's|@VERSION@|$(VERSION)|' $< > $@

install: lib $(B)/reparam.pc
	install -d $(DESTDIR)$(LIBDIR)/pkgconfig $(DESTDIR)$(INCLUDEDIR)
	install -m 644 include/reparam.h $(DESTDIR)$(INCLUDEDIR)/
	install -m 644 $(STATIC) $(DESTDIR)$(LIBDIR)/
	install -m 755 $(SHARED) $(DESTDIR)$(LIBDIR)/
	ln -sf libreparam.so.$(VERSION) $(DESTDIR)$(LIBDIR)/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(LIBDIR)/libreparam.so
	install -m 644 $(B)/reparam.pc $(DESTDIR)$(LIBDIR)/pkgconfig/

uninstall:
	rm -f $(DESTDIR)$(INCLUDEDIR)/reparam.h $(DESTDIR)$(LIBDIR)/libreparam.* \
	      $(DESTDIR)$(LIBDIR)/pkgconfig/reparam.pc

clean:
	rm -rf build build-asan build-valgrind
