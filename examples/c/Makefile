# The C examples, built against Mesa's headers and libOSMesa (Debian: libosmesa6-dev), run on
# Mesa's library (`make run`) or on Tessera's drop-in (`make run-tessera`, after
# `cargo build --release -p tessera-osmesa` at the repository root).
CC ?= cc
CFLAGS ?= -O2 -Wall -Wextra
ROOT := ../..
TESSERA_LIB := $(ROOT)/target/release/libOSMesa.so
LIBDIR := $(ROOT)/target/examples-osmesa

tutorial_setup: tutorial_setup.c
	$(CC) $(CFLAGS) $< -o $@ -lOSMesa -lm

run: tutorial_setup
	./tutorial_setup $(ROOT)/shaders/tutorial toon-mesa.ppm

# The loader looks for the SONAME, libOSMesa.so.8: a directory holding that name, pointing at
# Tessera's library, goes first on LD_LIBRARY_PATH.
run-tessera: tutorial_setup $(TESSERA_LIB)
	mkdir -p $(LIBDIR)
	ln -sf $(abspath $(TESSERA_LIB)) $(LIBDIR)/libOSMesa.so.8
	LD_LIBRARY_PATH=$(abspath $(LIBDIR)) ./tutorial_setup $(ROOT)/shaders/tutorial toon-tessera.ppm

$(TESSERA_LIB):
	@echo "$@ is missing: run cargo build --release -p tessera-osmesa at the repository root" >&2
	@false

clean:
	rm -f tutorial_setup toon-mesa.ppm toon-tessera.ppm

.PHONY: run run-tessera clean
