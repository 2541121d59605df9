# SPDX-License-Identifier: MIT
# examples/hello without CMake or an installation: the library's sources, one include path.
#   make [QSHADE=../..] [CC=cc]     ->  ./hello [OUT.ppm]
QSHADE ?= ../..
CC ?= cc
CFLAGS ?= -O2
QSHADE_SRC := $(shell find $(QSHADE)/firmware/src -name '*.c')
hello: main.c $(QSHADE_SRC)
	$(CC) -std=c11 $(CFLAGS) -I$(QSHADE)/firmware/include -o $@ main.c $(QSHADE_SRC)
.PHONY: clean
clean:
	rm -f hello hello.ppm
