"""Compiler flags of the generated-C tests: the default build (AVX2/FMA kernels chosen at run
time) and the portable one (``-DCMSGEN_PORTABLE``)."""

FLAGS = {"simd": ("-O2", "-fPIC"), "portable": ("-O2", "-fPIC", "-DCMSGEN_PORTABLE")}
